// Unit tests of the key tables (src/cli/key_table.hpp): defaults shown from the library's
// Config{}, the library's field names reported under the keys, old key names accepted with a
// deprecation warning (ConfigReader::accept_old_name), and the tables of the models.
#include <gtest/gtest.h>

#include <drem/common.hpp>
#include <drem/sim/chirp.hpp>
#include <drem/sim/nomoto.hpp>
#include <drem/sim/pmsm_drive.hpp>
#include <functional>
#include <string>
#include <vector>

#include "config.hpp"
#include "key_table.hpp"
#include "models/chirp.hpp"
#include "models/pmsm.hpp"
#include "registry.hpp"
#include "run_drem.hpp"
#include "text.hpp"

namespace {

using dremcli::ConfigError;
using dremcli::ConfigReader;
using dremcli::Key;
using dremcli::KeyTable;

std::string table_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// A test-only configuration with one renamed key: "speed" was called "velocity".
struct Toy {
  double speed = 2.5;
  int count = 3;
  dremlib::Problems validate() const {
    dremlib::Problems p;
    p.check(!(speed > 0), "speed", "must be > 0");
    p.check(count < 1, "count", "must be >= 1", "inner");
    return p;
  }
};

const KeyTable<Toy>& toy_table() {
  namespace io = dremcli::key_io;
  static const KeyTable<Toy> t({{"motion.speed", "number", "how fast", "speed", "",
                                 io::value<Toy, double>([](Toy& c) -> double& { return c.speed; })},
                                {"motion.count", "integer", "how many", "inner.count", "n",
                                 io::value<Toy, int>([](Toy& c) -> int& { return c.count; })}},
                               Toy{}, {{"fast", Toy{9.0, 3}}},
                               {{"motion.velocity", "motion.speed"}});
  return t;
}

TEST(CliKeyTable, defaults_are_the_configs_own_with_the_presets_beside) {
  const auto docs = toy_table().docs();
  ASSERT_EQ(docs.size(), 2u);
  EXPECT_EQ(docs[0].key, "motion.speed");
  EXPECT_EQ(docs[0].default_value, "2.5 (fast: 9)");
  EXPECT_EQ(docs[1].default_value, "3");
  std::vector<std::string> storage;
  EXPECT_EQ(toy_table().docs("estimator.", storage)[1].key, "estimator.motion.count");
}

TEST(CliKeyTable, problems_are_reported_under_the_key_of_their_field_with_the_prefix) {
  ConfigReader r(toml::parse("[sim.motion]\nspeed = -1\ncount = 0\n"));
  Toy c;
  toy_table().read(r, "sim.", c);
  EXPECT_EQ(c.speed, -1.0);
  EXPECT_EQ(c.count, 0);
  try {
    toy_table().report(r, "sim.", c.validate());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "sim.motion.speed");
    EXPECT_EQ(std::string(e.what()),
              "config key 'sim.motion.speed': must be > 0\n"
              "drem: config key 'sim.motion.count': must be >= 1");
    ASSERT_EQ(e.problems().size(), 2u);
    EXPECT_EQ(e.problems()[1].key, "sim.motion.count");
    EXPECT_EQ(e.problems()[1].message, "must be >= 1");
  }
}

TEST(CliKeyTable, an_old_key_name_is_read_as_the_new_one_with_a_deprecation_warning) {
  dremtest::TempDir d;
  const std::string path = d.write("c.toml", "[motion]\nvelocity = 4.0\n");
  ConfigReader r(dremcli::load_config_file(path));
  Toy c;
  toy_table().read(r, "", c);
  EXPECT_EQ(c.speed, 4.0);
  EXPECT_NO_THROW(r.finish());  // the old key counts as read
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_EQ(r.warnings()[0],
            "config key 'motion.velocity' is deprecated: it is now "
            "'motion.speed' (" +
                path + ":2)");
  // An error about its value names the new key, at the old one's line.
  ConfigReader bad(toml::parse("[motion]\nvelocity = \"x\"\n"));
  EXPECT_EQ(table_error_of([&] { toy_table().read(bad, "", c); }),
            "config key 'motion.speed': expected a number, got string");
}

TEST(CliKeyTable, the_old_and_the_new_name_together_are_an_error) {
  ConfigReader r(toml::parse("[motion]\nvelocity = 4.0\nspeed = 5.0\n"));
  Toy c;
  EXPECT_EQ(table_error_of([&] { toy_table().read(r, "", c); }),
            "config key 'motion.velocity': is the deprecated name of 'motion.speed', which is "
            "given too");
}

TEST(CliKeyTable, without_the_old_name_nothing_is_said) {
  ConfigReader r(toml::parse("[motion]\nspeed = 5.0\n"));
  Toy c;
  toy_table().read(r, "", c);
  EXPECT_EQ(c.speed, 5.0);
  EXPECT_TRUE(r.warnings().empty());
}

// The models' tables: every key with its default from the library's Config{}, the library's names
// of the fields reported under the CLI's keys.
TEST(CliKeyTable, pmsm_defaults_come_from_the_library_config_and_its_paper_preset) {
  const auto& t = dremcli::pmsm_keys::table();
  const auto default_of = [&](const std::string& key) {
    for (std::size_t i = 0; i < t.keys().size(); ++i) {
      if (t.keys()[i].key == key) return t.default_text(i);
    }
    return std::string("(no such key)");
  };
  EXPECT_EQ(default_of("motor.pole_pairs"), "");  // required
  EXPECT_EQ(default_of("stage1.mu"), "1 (paper: 2000)");
  EXPECT_EQ(default_of("stage1.start"), "auto (paper: 0.2)");
  EXPECT_EQ(default_of("stage1.alphas"), "[50, 100]");
  EXPECT_EQ(default_of("stage2.betas"), "[50, 75, 100]");
  EXPECT_EQ(default_of("stage2.prior"), "[0, 0, 0]");
  EXPECT_EQ(default_of("stage2.torque"), "\"per_unit_flux\" (paper: \"estimated_flux\")");
}

TEST(CliKeyTable, pmsm_library_problems_are_named_by_the_cli_keys) {
  ConfigReader s(
      toml::parse("[estimator.motor]\npole_pairs = 4\n[estimator.stage2]\n"
                  "prior = [1e-4, 0.01, 0]\ngamma = -1\n"));
  try {
    dremcli::pmsm_keys::read(s, "estimator.");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "config key 'estimator.stage2.gamma': must be finite and > 0\n"
              "drem: config key 'estimator.stage2.prior': a nonzero stage-2 prior with the "
              "per-unit-flux torque needs a positive stage-1 lambda_m prior");
  }
}

TEST(CliKeyTable, chirp_keys_have_python_aliases_and_library_field_names) {
  const auto& t = dremcli::chirp_cli::table();
  for (const auto& k : t.keys()) {
    EXPECT_EQ(k.alias, k.key.substr(k.key.find('.') + 1)) << k.key;
    EXPECT_EQ(k.field, k.alias) << k.key;
  }
}

// The scenarios' tables: the defaults --help lists are the simulators' own.
TEST(CliKeyTable, scenario_defaults_are_the_simulators_own) {
  const auto default_of = [](std::string_view scenario, std::string_view key) {
    for (const auto& k : dremcli::find_scenario(scenario)->keys) {
      if (k.key == key) return std::string(k.default_value);
    }
    return std::string("(no such key)");
  };
  using dremcli::format_number;
  const dremlib::sim::DriveConfig drive = dremlib::sim::DriveConfig::paper();
  EXPECT_EQ(default_of("pmsm", "motor.R"), format_number(drive.motor.R));
  EXPECT_EQ(default_of("pmsm", "motor.j"), format_number(drive.motor.j));
  EXPECT_EQ(default_of("pmsm", "rate"), format_number(drive.control_rate));
  EXPECT_EQ(default_of("pmsm", "noise.voltage_scale"), format_number(drive.noise.voltage_scale));
  EXPECT_EQ(default_of("pmsm", "control.speed_ki"), format_number(drive.foc.speed.ki));
  EXPECT_EQ(default_of("pmsm", "control.speed_reference"),
            format_number(drive.foc.speed_reference(0.0)));
  EXPECT_EQ(default_of("pmsm", "load.torque"), format_number(drive.load_torque(1.0)));
  EXPECT_EQ(default_of("chirp", "signal.omega0"),
            format_number(dremlib::sim::PowerLawChirp{}.omega0));
  const dremlib::sim::NomotoRun run;
  EXPECT_EQ(default_of("nomoto", "rate"), format_number(run.rate));
  EXPECT_EQ(default_of("nomoto", "plant.a"), "[0, -0.5]");
  EXPECT_EQ(run.plant.a(2.0), -1.0);  // the same a(t) = -0.5 t
  EXPECT_EQ(default_of("nomoto", "plant.u"), format_number(run.plant.u(0.0)));
  EXPECT_EQ(default_of("nomoto", "estimator.prior"), "zeros");
}

}  // namespace
