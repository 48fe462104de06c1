// drem/models/mechanical/filter_constants.hpp: forwards to drem/signal/filter_constants.hpp.
#pragma once

#include "drem/signal/filter_constants.hpp"

namespace dremlib::mechanical {
using dremlib::FilterConstants;
}  // namespace dremlib::mechanical
