// The models and scenarios compiled into drem (listed in adapters.inc).
#pragma once

#include <span>
#include <string_view>

#include "model.hpp"
#include "scenario.hpp"

namespace dremcli {

std::span<const ModelAdapter* const> models();
std::span<const ScenarioAdapter* const> scenarios();

// nullptr when there is none of that name.
const ModelAdapter* find_model(std::string_view name);
const ScenarioAdapter* find_scenario(std::string_view name);

}  // namespace dremcli
