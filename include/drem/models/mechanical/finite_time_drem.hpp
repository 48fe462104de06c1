// drem/models/mechanical/finite_time_drem.hpp: forwards to drem/estimator/drem_stage.hpp.
#pragma once

#include "drem/estimator/drem_stage.hpp"

namespace dremlib::mechanical {
using dremlib::DremSettings;
using dremlib::Extension;
template <Real S, int MaxRows>
using FiniteTimeDrem = DremStage<S, MaxRows>;
}  // namespace dremlib::mechanical
