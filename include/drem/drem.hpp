// drem/drem.hpp: the whole header-only core of drem.
#pragma once

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/estimator/exact_step.hpp"
#include "drem/estimator/finite_time.hpp"
#include "drem/estimator/generator.hpp"
#include "drem/estimator/gradient.hpp"
#include "drem/regression/kreisselmeier.hpp"
#include "drem/regression/mixing.hpp"
#include "drem/regression/regression.hpp"
#include "drem/signal/discretization.hpp"
#include "drem/signal/elementwise_lag.hpp"
#include "drem/signal/hold.hpp"
#include "drem/signal/lag_chain.hpp"
#include "drem/signal/phi_functions.hpp"
#include "drem/signal/state_space_filter.hpp"
