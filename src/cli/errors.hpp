// The three kinds of failure the drem command reports, and the exit code of each.
//
//   UsageError (and ConfigError)  exit 2  bad arguments or config; raised before any data is read
//   DataError                     exit 3  bad input data; every complete row before it is written
//   IoError                       exit 1  the system refused (write failed, disk full, ...)
//
// Every message is printed as "drem: " + what().
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace dremcli {

inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;
inline constexpr int exit_usage = 2;
inline constexpr int exit_data = 3;

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A config error: what() reads "config key 'signal.n': expected a number, got string" or
// "unknown key 'stage1.gama'"; key() is the dotted key it is about. problems() are the same one
// per key, each its key and its bare message ("expected a number, got string"), for a caller that
// words them its own way (the Python module); empty when the error is not about given keys.
class ConfigError : public UsageError {
 public:
  struct Problem {
    std::string key;
    std::string message;
  };
  ConfigError(std::string key, const std::string& message, std::vector<Problem> problems = {})
      : UsageError(message), key_(std::move(key)), problems_(std::move(problems)) {}
  const std::string& key() const { return key_; }
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::string key_;
  std::vector<Problem> problems_;
};

// A bad input row or file: what() reads "data.csv:1234: column 'i_alpha': 'abc' is not a number".
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dremcli
