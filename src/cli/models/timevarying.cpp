// `drem estimate timevarying`: parameters a_k(t) of y' = sum_k a_k(t) f_k from known generators
// ([Dang2021]; the library model dremlib::timevarying, include/drem/models/timevarying/).
//
//   [model]       output = "y" (the column holding y); held = ["u", ...] (columns held between
//                 samples: a regressor of held columns only is taken with zero-order hold)
//   [[parameter]] name, regressor (a column, or an expression of columns, parsed by muparser),
//                 generator = polynomial (degree) | sinusoid (omega, offset) |
//                 exponential (rate, offset)
//   [estimator]   models/timevarying.hpp
//
// Input columns: t, the output, then every column the regressors name (in order of first use);
// a regressor may also use t itself.
// Output columns: t, then for each parameter NAME, NAME_d1, ..., NAME_d(dim-1) (the parameter
// and the derivatives its generator carries), then w, delta, converged, refined (1 or 0), then
// NAME_sd for each of those and noise_sd (docs/outputs.md).
#include "models/timevarying.hpp"

#include <muParser.h>

#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "drem/models/timevarying/estimator.hpp"
#include "model.hpp"
#include "text.hpp"

namespace dremcli {

namespace timevarying_cli {

namespace {

std::vector<Key<Settings>> estimator_rows() {
  namespace io = key_io;
  namespace tv = dremlib::timevarying;
  KeyIo<Settings> lambdas{
      [](ConfigReader& config, const std::string& key, Settings& s) {
        const auto ls = config.find<std::vector<double>>(key);
        if (!ls) return;
        if (ls->empty()) config.fail(key, "must name at least one filter constant");
        if (ls->size() > static_cast<std::size_t>(tv::max_banks)) {
          config.fail(key, "at most " + std::to_string(tv::max_banks) + " filter constants, got " +
                               std::to_string(ls->size()));
        }
        s.lambda_count = static_cast<int>(ls->size());
        for (std::size_t i = 0; i < ls->size(); ++i) s.lambdas[i] = (*ls)[i];
      },
      [](const Settings& s) {
        return s.lambda_count == 0
                   ? std::string("1, 2, ..., unknowns")
                   : io::show_numbers(s.lambdas.data(), static_cast<std::size_t>(s.lambda_count));
      },
      ""};
  KeyIo<Settings> prior{[](ConfigReader& config, const std::string& key, Settings& s) {
                          const auto th = config.find<std::vector<double>>(key);
                          if (!th) return;
                          if (th->size() > static_cast<std::size_t>(tv::max_states)) {
                            config.fail(key, "at most " + std::to_string(tv::max_states) +
                                                 " values, got " + std::to_string(th->size()));
                          }
                          s.prior_count = static_cast<int>(th->size());
                          for (std::size_t i = 0; i < th->size(); ++i) s.prior[i] = (*th)[i];
                        },
                        [](const Settings& s) {
                          return s.prior_count == 0
                                     ? std::string("zeros")
                                     : io::show_numbers(s.prior.data(),
                                                        static_cast<std::size_t>(s.prior_count));
                        },
                        ""};
  std::vector<Key<Settings>> rows = {
      {"estimator.preset", "string",
       "default (scale-free, measured) or paper (the paper's settings); other keys override it", "",
       "", io::read_by_model<Settings>("\"default\"")},
      {"estimator.lambdas", "array of numbers",
       "filter constants, distinct, > 0, at least one per unknown", "estimator.lambdas", "",
       lambdas},
      {"estimator.gamma", "number", "gain of the finite-time estimator", "estimator.gamma", "",
       io::value<Settings, double>([](Settings& s) -> double& { return s.gamma; })},
      {"estimator.rho", "number", "exact once w < rho, in (0, 1]", "estimator.rho", "",
       io::value<Settings, double>([](Settings& s) -> double& { return s.rho; })},
      {"estimator.normalized", "boolean",
       "scale-free gain (see normalization) instead of gamma Delta^2", "", "",
       io::value<Settings, bool>([](Settings& s) -> bool& { return s.normalized; })},
      {"estimator.normalization", "string",
       "energy (gamma Delta^2 / int Delta^2) or peak (gamma (Delta / max |Delta|)^2)",
       "estimator.normalization", "",
       io::choice<Settings, tv::Normalization>(
           [](Settings& s) -> tv::Normalization& { return s.normalization; },
           {{"energy", tv::Normalization::energy}, {"peak", tv::Normalization::peak}}, "must be")},
      {"estimator.peak_decay", "number", "peak normalisation: forgetting rate [1/s]",
       "estimator.peak_decay", "",
       io::value<Settings, double>([](Settings& s) -> double& { return s.peak_decay; })},
      {"estimator.extension", "string",
       "kreisselmeier (all samples, carried along the generator), none (per sample: the stack "
       "itself when square) or normal_equations (per sample: Phi^T Phi)",
       "estimator.extension", "",
       io::choice<Settings, tv::Extension>(
           [](Settings& s) -> tv::Extension& { return s.extension; },
           {{"kreisselmeier", tv::Extension::kreisselmeier},
            {"none", tv::Extension::none},
            {"normal_equations", tv::Extension::normal_equations}},
           "must be")},
      {"estimator.forgetting", "number", "forgetting rate of the extension [1/s]",
       "estimator.forgetting", "",
       io::value<Settings, double>([](Settings& s) -> double& { return s.forgetting; })},
      {"estimator.refine", "string",
       "rls (once converged, the least squares of the kreisselmeier extension) or none (the "
       "finite-time estimate throughout)",
       "estimator.refine", "",
       io::choice<Settings, dremlib::Refine>(
           [](Settings& s) -> dremlib::Refine& { return s.refine; },
           {{"rls", dremlib::Refine::rls}, {"none", dremlib::Refine::none}}, "must be")},
      {"estimator.sd_block", "number",
       "length of the error bars' batch-means blocks [s] (0: one time constant of the slowest "
       "filter)",
       "estimator.sd_block", "",
       io::value<Settings, double>([](Settings& s) -> double& { return s.sd_block; })},
      {"estimator.initial_error", "boolean",
       "estimate the error of the first sample of the output (the paper's Remark 2)", "", "",
       io::value<Settings, bool>([](Settings& s) -> bool& { return s.initial_error; })},
      {"estimator.prior", "array of numbers",
       "prior of every parameter and its derivatives, in parameter order", "estimator.prior", "",
       prior},
  };
  // Python keywords (drem.timevarying): each key's last part.
  for (auto& k : rows) k.alias = k.key.substr(k.key.rfind('.') + 1);
  return rows;
}

}  // namespace

const KeyTable<Settings>& estimator_table() {
  static const KeyTable<Settings> t(estimator_rows(), Settings{}, {{"paper", Settings::paper()}},
                                    {{"estimator.theta0", "estimator.prior"}});
  return t;
}

void read_settings(ConfigReader& config, Settings& s) {
  const std::string preset = config.get("estimator.preset", "default");
  if (preset == "paper") {
    s = Settings::paper();
  } else if (preset == "default") {
    s = Settings{};
  } else {
    config.fail("estimator.preset", "must be \"default\" or \"paper\", got \"" + preset + "\"");
  }
  estimator_table().read(config, "", s);
}

}  // namespace timevarying_cli

namespace {

namespace tv = dremlib::timevarying;

// The generators by name, as parameter.N.generator names them.
constexpr std::pair<const char*, dremlib::GeneratorKind> generator_names[] = {
    {"polynomial", dremlib::GeneratorKind::polynomial},
    {"sinusoid", dremlib::GeneratorKind::sinusoid},
    {"exponential", dremlib::GeneratorKind::exponential}};

std::string generator_name(dremlib::GeneratorKind g) {
  for (const auto& [name, kind] : generator_names) {
    if (kind == g) return name;
  }
  return "?";
}

// The [model] keys and the keys of one [[parameter]] table, with their defaults: the model's
// (output "y", no held column) and the library's tv::Parameter<double>{}.
struct ModelSettings {
  std::string output = "y";
  std::vector<std::string> held{};
  tv::Parameter<double> parameter{};
};

// The [model] and [[parameter]] keys, one table (key_table.hpp) of their documentation and
// defaults; make_timevarying reads them (which keys a parameter has depends on its generator).
const KeyTable<ModelSettings>& model_table() {
  using M = ModelSettings;
  const auto shown = [](std::function<std::string(const M&)> show) {
    return KeyIo<M>{nullptr, std::move(show), ""};
  };
  const auto number_or_required = [](double v) {
    return std::isnan(v) ? std::string() : key_io::show_number(v);
  };
  static const KeyTable<M> t(
      {
          {"model.output", "string", "input column holding the output y", "", "",
           shown([](const M& m) { return m.output; })},
          {"model.held", "array of strings",
           "input columns held between samples (a regressor of these only: zero-order hold)", "",
           "", shown([](const M& m) {
             std::string s;
             for (const auto& h : m.held) s += (s.empty() ? "\"" : ", \"") + h + "\"";
             return "[" + s + "]";
           })},
          {"parameter.N.name", "string", "name of parameter N (its output columns)", "", "",
           key_io::read_by_model<M>("")},
          {"parameter.N.regressor", "string",
           "its regressor f_N: an input column, or an expression of input columns and t "
           "(muparser; constants pi and deg = pi/180, e.g. delta*deg for a rudder logged in "
           "degrees)",
           "", "", key_io::read_by_model<M>("")},
          {"parameter.N.generator", "string", "polynomial, sinusoid or exponential", "", "",
           shown([](const M& m) { return generator_name(m.parameter.generator); })},
          {"parameter.N.degree", "integer", "polynomial: the degree (>= 0)", "", "",
           shown([](const M& m) { return std::to_string(m.parameter.degree); })},
          {"parameter.N.omega", "number", "sinusoid: the known frequency [rad/s]", "", "",
           shown(
               [number_or_required](const M& m) { return number_or_required(m.parameter.omega); })},
          {"parameter.N.rate", "number", "exponential: the known rate [1/s]", "", "",
           shown(
               [number_or_required](const M& m) { return number_or_required(m.parameter.rate); })},
          {"parameter.N.offset", "boolean", "sinusoid, exponential: plus an unknown constant", "",
           "", shown([](const M& m) {
             return std::string(m.parameter.with_offset ? "true" : "false");
           })},
      },
      M{});
  return t;
}

// The [model] and [[parameter]] keys (read by make_timevarying), then the [estimator] keys.
const std::vector<ConfigKey>& timevarying_keys() {
  static const std::vector<ConfigKey> keys =
      joined(model_table().docs(), timevarying_cli::estimator_table().docs());
  return keys;
}

// Input values by column index; the regressors' variables point into it. Fixed capacity, so the
// addresses handed to muparser never move.
constexpr std::size_t max_columns = 64;

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// Constants an expression may use besides muparser's (_pi, _e): pi, and deg = pi / 180 for a
// signal logged in degrees (regressor = "delta*deg", or "delta*pi/180"). They hide input columns
// of the same names.
void define_constants(mu::Parser& p) {
  p.DefineConst("pi", std::numbers::pi);
  p.DefineConst("deg", std::numbers::pi / 180.0);
}

// The names an expression uses besides muparser's functions and constants (_pi, _e) and
// define_constants(): muparser's variable factory is called once for each.
std::vector<std::string> names_in(const std::string& expr) {
  struct Found {
    std::vector<std::string> names;
    std::vector<std::unique_ptr<double>> storage;
  } found;
  mu::Parser p;
  define_constants(p);
  p.SetVarFactory(
      [](const char* name, void* user) -> double* {
        auto* f = static_cast<Found*>(user);
        f->names.emplace_back(name);
        f->storage.push_back(std::make_unique<double>(0.0));
        return f->storage.back().get();
      },
      &found);
  p.SetExpr(expr);
  p.Eval();  // throws mu::ParserError for a malformed expression
  return found.names;
}

// The regressors of a configuration: the input columns (the output first, then every column the
// regressors name) and, per row, the estimator's sample.
class RegressorSet final : public timevarying_cli::Regressors {
 public:
  // Parses the regressors (ConfigError naming parameter.N.regressor for a bad one) and takes a
  // regressor whose every column is held with zero-order hold.
  RegressorSet(ConfigReader& config, tv::Config<double> cfg, std::vector<std::string> names,
               const std::vector<std::string>& regressors, std::string output,
               const std::vector<std::string>& held)
      : cfg_(cfg), names_(std::move(names)) {
    columns_.push_back(std::move(output));
    const auto is_held = [&held](const std::string& c) {
      for (const auto& h : held) {
        if (h == c) return true;
      }
      return false;
    };
    parsers_.resize(regressors.size());
    direct_.assign(regressors.size(), -1);
    for (std::size_t k = 0; k < regressors.size(); ++k) {
      const std::string key = "parameter." + std::to_string(k) + ".regressor";
      const std::string& r = regressors[k];
      std::vector<std::string> used;
      if (r == "t") {
        direct_[k] = time_index;
      } else if (is_identifier(r)) {  // a column by its name
        direct_[k] = column(config, key, r);
        used.push_back(r);
      } else {
        try {
          used = names_in(r);
          if (used.empty()) {
            config.fail(key, "'" + r +
                                 "' names no input column: a regressor is a function of measured "
                                 "signals (for a term a(t) alone, add a column of ones)");
          }
          auto p = std::make_unique<mu::Parser>();
          define_constants(*p);
          for (const auto& name : used) {
            double* v =
                name == "t" ? &t_ : &values_[static_cast<std::size_t>(column(config, key, name))];
            p->DefineVar(name, v);
          }
          p->SetExpr(r);
          p->Eval();  // compiles to bytecode now: later evaluations do not allocate
          parsers_[k] = std::move(p);
        } catch (const mu::ParserError& e) {
          config.fail(key, "cannot parse '" + r + "': " + e.GetMsg());
        }
      }
      bool all_held = !held.empty();
      for (const auto& c : used) all_held = all_held && is_held(c);
      if (all_held) cfg_.parameter[k].hold = dremlib::Hold::zero_order;
    }
    for (int k = 0; k < cfg_.parameters; ++k) {
      const int dim = cfg_.parameter[static_cast<std::size_t>(k)].dim();
      estimated_.push_back(names_[static_cast<std::size_t>(k)]);
      for (int j = 1; j < dim; ++j) {
        estimated_.push_back(names_[static_cast<std::size_t>(k)] + "_d" + std::to_string(j));
      }
    }
  }

  const tv::Config<double>& config() const override { return cfg_; }
  const std::vector<std::string>& inputs() const override { return columns_; }
  const std::vector<std::string>& estimated() const override { return estimated_; }

  RowError sample(double t, std::span<const double> in, tv::Sample<double>& s) override {
    for (std::size_t i = 0; i < in.size(); ++i) values_[i] = in[i];
    t_ = t;
    s = {t, values_[0], {}};
    for (std::size_t k = 0; k < parsers_.size(); ++k) {
      const double f = direct_[k] == time_index ? t
                       : direct_[k] >= 0        ? values_[static_cast<std::size_t>(direct_[k])]
                                                : parsers_[k]->Eval();
      if (!std::isfinite(f)) {
        return "regressor of parameter '" + names_[k] + "' is " + format_number(f) +
               " at t = " + format_number(t);
      }
      s.f[k] = f;
    }
    return std::nullopt;
  }

 private:
  // Index of a column among the inputs, adding it when new.
  int column(ConfigReader& config, const std::string& key, const std::string& name) {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (columns_[i] == name) return static_cast<int>(i);
    }
    if (columns_.size() >= max_columns) config.fail(key, "too many input columns");
    columns_.push_back(name);
    return static_cast<int>(columns_.size() - 1);
  }

  tv::Config<double> cfg_;
  std::vector<std::string> names_;
  std::vector<std::string> columns_;    // inputs: the output first, then the regressors' columns
  std::vector<std::string> estimated_;  // NAME, NAME_d1, ... for every parameter
  std::vector<std::unique_ptr<mu::Parser>> parsers_;
  static constexpr int time_index = -2;
  std::vector<int> direct_;  // column of a regressor given by name; -1 an expression; -2 t
  std::array<double, max_columns> values_{};
  double t_ = 0.0;  // the variable t of the expressions
};

class TimeVarying final : public Model {
 public:
  explicit TimeVarying(std::unique_ptr<RegressorSet> regressors)
      : regressors_(std::move(regressors)),
        est_(std::make_unique<tv::Estimator<double>>(regressors_->config())) {
    outputs_ = regressors_->estimated();
    for (const char* c : {"w", "delta", "converged", "refined"}) outputs_.emplace_back(c);
    const std::size_t parameters = outputs_.size() - 4;
    for (std::size_t i = 0; i < parameters; ++i) outputs_.push_back(outputs_[i] + "_sd");
    outputs_.emplace_back("noise_sd");
  }

  std::vector<std::string> inputs() const override { return regressors_->inputs(); }
  std::vector<std::string> outputs() const override { return outputs_; }

  RowError update(double t, std::span<const double> in, std::span<double> out) override {
    tv::Sample<double> s;
    if (auto bad = regressors_->sample(t, in, s)) return bad;
    if (!est_->update(s).accepted) {
      return "sample rejected by the estimator at t = " + format_number(t);
    }
    const auto& e = est_->error_bars();
    std::size_t o = 0;
    for (int k = 0; k < e.parameters; ++k) {
      for (int j = 0; j < e.dim[static_cast<std::size_t>(k)]; ++j) out[o++] = e.value(k, j);
    }
    out[o++] = e.w;
    out[o++] = e.delta;
    out[o++] = e.converged ? 1.0 : 0.0;
    out[o++] = e.refined ? 1.0 : 0.0;
    for (int k = 0; k < e.parameters; ++k) {
      for (int j = 0; j < e.dim[static_cast<std::size_t>(k)]; ++j) out[o++] = e.sd(k, j);
    }
    out[o++] = e.noise_sd;
    return std::nullopt;
  }

 private:
  std::unique_ptr<RegressorSet> regressors_;
  std::vector<std::string> outputs_;
  std::unique_ptr<tv::Estimator<double>> est_;  // ~120 kB: on the heap, built once
};

// The [model], [[parameter]] and [estimator] keys, checked (before any data is read).
std::unique_ptr<RegressorSet> read_set(ConfigReader& config) {
  const ModelSettings defaults;
  const std::string output = config.get("model.output", defaults.output);
  if (output.empty() || output == "t") {
    config.fail("model.output", "must name the input column holding y (not 't')");
  }
  const auto held = config.get("model.held", defaults.held);
  for (const auto& h : held) {
    if (h == output) config.fail("model.held", "the output '" + output + "' cannot be held");
  }
  const std::size_t n = config.array_size("parameter");
  if (n == 0) config.fail("parameter", "at least one [[parameter]] table is needed");
  if (n > static_cast<std::size_t>(tv::max_parameters)) {
    config.fail("parameter", "at most " + std::to_string(tv::max_parameters) + " parameters, got " +
                                 std::to_string(n));
  }
  tv::Config<double> cfg;
  std::vector<std::string> names, regressors;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string base = "parameter." + std::to_string(k) + ".";
    const std::string name = config.require<std::string>(base + "name");
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      config.fail(base + "name", "must be a non-empty column name without commas or quotes");
    }
    names.push_back(name);
    regressors.push_back(config.require<std::string>(base + "regressor"));
    tv::Parameter<double> p = defaults.parameter;
    const std::string gen = config.get(base + "generator", generator_name(p.generator));
    if (gen == "polynomial") {
      p.generator = dremlib::GeneratorKind::polynomial;
      p.degree = config.get(base + "degree", p.degree);
    } else if (gen == "sinusoid") {
      p.generator = dremlib::GeneratorKind::sinusoid;
      p.omega = config.get(base + "omega", p.omega);  // absent: validate() names the key
      p.with_offset = config.get(base + "offset", p.with_offset);
    } else if (gen == "exponential") {
      p.generator = dremlib::GeneratorKind::exponential;
      p.rate = config.get(base + "rate", p.rate);
      p.with_offset = config.get(base + "offset", p.with_offset);
    } else {
      config.fail(base + "generator",
                  "must be \"polynomial\", \"sinusoid\" or \"exponential\", got \"" + gen + "\"");
    }
    cfg.add(p);
  }
  timevarying_cli::read_settings(config, cfg.estimator);
  config.check(cfg.validate());
  // Output column names: unique (each with its _sd), and none of the other columns.
  std::vector<std::string> out{"t", "w", "delta", "converged", "refined", "noise_sd"};
  for (std::size_t k = 0; k < n; ++k) {
    const int dim = cfg.parameter[k].dim();
    for (int j = 0; j < dim; ++j) {
      const std::string c = names[k] + (j ? "_d" + std::to_string(j) : std::string());
      for (const std::string& column : {c, c + "_sd"}) {
        for (const auto& o : out) {
          if (o == column) {
            config.fail("parameter." + std::to_string(k) + ".name",
                        "output column '" + column + "' would appear twice");
          }
        }
        out.push_back(column);
      }
    }
  }
  return std::make_unique<RegressorSet>(config, cfg, names, regressors, output, held);
}

std::unique_ptr<Model> make_timevarying(ConfigReader& config) {
  return std::make_unique<TimeVarying>(read_set(config));
}

}  // namespace

std::unique_ptr<timevarying_cli::Regressors> timevarying_cli::read_regressors(
    ConfigReader& config) {
  return read_set(config);
}

const ModelAdapter& timevarying_model() {
  static const ModelAdapter adapter{
      .name = "timevarying",
      .summary = "a_k(t) of y' = sum_k a_k(t) f_k from known generators ([Dang2021])",
      .keys = timevarying_keys(),
      .make = make_timevarying,
  };
  return adapter;
}

}  // namespace dremcli
