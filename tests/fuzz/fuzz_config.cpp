// libFuzzer target: the config reader (src/cli/config.cpp) through every model's real factory.
//
// Input layout: the first line names the model (as in drem estimate NAME; an input naming none is
// skipped); the rest is split at NUL bytes: the first piece is a TOML file (read by
// load_config_file), each further piece one --set assignment (apply_set), at most 8. Then, as `drem
// estimate` does: the factory (adapter.make), finish() for unknown keys and, when a model was
// built, 64 rows of finite inputs at strictly increasing times taken from the input bytes. Allowed
// outcome for a bad config: UsageError/ConfigError (exit 2 in drem). Anything else escaping, a
// crash, or a sanitizer report is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "config.hpp"
#include "errors.hpp"
#include "estimate.hpp"
#include "fuzz_input.hpp"
#include "model.hpp"
#include "registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = all.find('\n');
  if (nl == std::string_view::npos) return 0;
  const dremcli::ModelAdapter* const found = dremcli::find_model(all.substr(0, nl));
  if (found == nullptr) return 0;
  const dremcli::ModelAdapter& adapter = *found;
  const std::string_view rest = all.substr(nl + 1);

  std::vector<std::string_view> pieces;
  for (std::size_t b = 0;;) {
    const std::size_t e = rest.find('\0', b);
    pieces.push_back(rest.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos || pieces.size() > 8) break;
    b = e + 1;
  }

  try {
    const dremfuzz::MemoryFile file(reinterpret_cast<const std::uint8_t*>(pieces[0].data()),
                                    pieces[0].size());
    toml::table root = dremcli::load_config_file(file.path());
    for (std::size_t i = 1; i < pieces.size(); ++i) dremcli::apply_set(root, pieces[i]);
    dremcli::ConfigReader config(std::move(root));
    config.add_hints(adapter.keys);
    const auto model = adapter.make(config);
    config.finish();

    // Rows as the framework hands them over: t strictly increasing, every value finite.
    const std::size_t n_in = model->inputs().size();
    std::vector<double> in(n_in);
    std::vector<double> out(model->outputs().size());
    std::size_t k = 0;
    const auto byte = [&] { return static_cast<int>(static_cast<std::int8_t>(data[k++ % size])); };
    double t = 0.0;
    for (int row = 0; row < 64; ++row) {
      t += 1e-3 * (1 + (byte() & 3));
      for (double& v : in) v = byte() / 16.0;
      (void)model->update(t, in, out);  // a rejected row leaves the model as it was
    }
  } catch (const dremcli::UsageError&) {
  }
  return 0;
}
