// libFuzzer target: the CSV reader (src/cli/csv.cpp) on arbitrary bytes.
//
// The input is a whole file, read through a small buffer. The reader takes its header, selects
// columns (the first one or two header names, or a name that is absent), and reads every row.
// Allowed outcomes: DataError (bad header, missing or repeated column) and per-row Row::bad.
// Checked: a row reported ok holds finite values only, line numbers never go back, and the reader
// reaches Row::end.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "csv.hpp"
#include "errors.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const dremfuzz::MemoryFile file(data, size);
  try {
    // The last byte also sets the read buffer's initial size, 1 to 64 bytes, so that records
    // cross refills and grow the buffer (the same code as the 1 MiB default, reached sooner).
    const std::size_t buffer = size > 0 ? 1 + (data[size - 1] >> 2) : 1;
    dremcli::CsvReader reader(file.path(), buffer);
    const auto& header = reader.read_header();
    if (header.empty()) std::abort();  // a header row has at least one field
    std::vector<std::string> columns;
    // The last byte chooses the selection, so the fuzzer can reach every branch of select().
    const unsigned mode = size > 0 ? data[size - 1] % 4u : 0u;
    if (mode == 0) columns = {header[0]};
    if (mode == 1 && header.size() > 1) columns = {header[1], header[0]};
    if (mode == 2) columns = {"t", "y"};
    if (mode == 3) columns = header;  // every column (a repeated name is an error)
    reader.select(columns);
    std::vector<double> values(columns.size());
    std::uint64_t last_line = reader.line();
    for (std::uint64_t rows = 0;; ++rows) {
      const auto r = reader.next(values);
      if (r == dremcli::CsvReader::Row::end) break;
      if (reader.line() <= last_line) std::abort();  // lines strictly increase
      last_line = reader.line();
      if (r == dremcli::CsvReader::Row::ok) {
        for (double v : values) {
          if (!std::isfinite(v)) std::abort();
        }
      } else if (reader.error().empty()) {
        std::abort();  // a bad row always says why
      }
      if (rows > size + 1) std::abort();  // more rows than bytes: the reader does not advance
    }
  } catch (const dremcli::DataError&) {
  }
  return 0;
}
