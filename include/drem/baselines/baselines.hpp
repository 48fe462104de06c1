// drem/baselines/baselines.hpp: the estimators drem compares DREM with, on the same regression
// Y = Phi theta that a DREM model forms (the models expose it: timevarying filters().y()/phi(),
// pmsm stage1().psi()/phi() and stage2().psi()/phi(), mechanical psi()/phi()):
//   Rls       recursive least squares with forgetting (MATLAB recursiveLS convention)   rls.hpp
//   Kalman    Kalman filter on theta, random walk or a known generator as transition     kalman.hpp
//   Gradient  plain gradient on Y = Phi theta, exact step (no extension, no mixing) gradient.hpp
// Each has a Config (validate() returns Problems), update(y, phi, h) returning an Estimate with
// theta, and reset(). `drem compare` runs them beside the DREM model (docs/comparison.md).
#pragma once

#include "drem/baselines/estimate.hpp"
#include "drem/baselines/gradient.hpp"
#include "drem/baselines/kalman.hpp"
#include "drem/baselines/rls.hpp"
