#include "registry.hpp"

namespace dremcli {

#define DREM_CLI_MODEL(name) const ModelAdapter& name##_model();
#define DREM_CLI_SCENARIO(name)
#include "adapters.inc"
#undef DREM_CLI_MODEL
#undef DREM_CLI_SCENARIO

#define DREM_CLI_MODEL(name)
#define DREM_CLI_SCENARIO(name) const ScenarioAdapter& name##_scenario();
#include "adapters.inc"
#undef DREM_CLI_MODEL
#undef DREM_CLI_SCENARIO

std::span<const ModelAdapter* const> models() {
#define DREM_CLI_MODEL(name) &name##_model(),
#define DREM_CLI_SCENARIO(name)
  static const ModelAdapter* const list[] = {
#include "adapters.inc"
  };
#undef DREM_CLI_MODEL
#undef DREM_CLI_SCENARIO
  return list;
}

std::span<const ScenarioAdapter* const> scenarios() {
#define DREM_CLI_MODEL(name)
#define DREM_CLI_SCENARIO(name) &name##_scenario(),
  static const ScenarioAdapter* const list[] = {
#include "adapters.inc"
  };
#undef DREM_CLI_MODEL
#undef DREM_CLI_SCENARIO
  return list;
}

const ModelAdapter* find_model(std::string_view name) {
  for (const auto* m : models()) {
    if (m->name == name) return m;
  }
  return nullptr;
}

const ScenarioAdapter* find_scenario(std::string_view name) {
  for (const auto* s : scenarios()) {
    if (s->name == name) return s;
  }
  return nullptr;
}

}  // namespace dremcli
