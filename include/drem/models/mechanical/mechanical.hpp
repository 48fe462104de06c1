// drem/models/mechanical/mechanical.hpp: the mechanical model ([Pyrkin2023]'s stage 2): j, f, tau_L
// from an angle and a torque.
#pragma once

#include "drem/models/mechanical/config.hpp"
#include "drem/models/mechanical/estimator.hpp"
#include "drem/models/mechanical/sample_status.hpp"
