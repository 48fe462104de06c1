// drem/models/mechanical/sample_status.hpp: the core's SampleStatus (estimator/sample_status.hpp)
// under the mechanical and PMSM models' names, with the angle unwrapping they share
// (signal/angle_increment.hpp).
#pragma once

#include "drem/common.hpp"
#include "drem/estimator/sample_status.hpp"
#include "drem/signal/angle_increment.hpp"

namespace dremlib::mechanical {

using dremlib::AngleIncrement;
using dremlib::SampleStatus;
using dremlib::taken;
using dremlib::to_string;

}  // namespace dremlib::mechanical
