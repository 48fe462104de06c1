// drem/common.hpp: types shared by every part of the core.
//
// Scalar is float or double. Sizes follow Eigen: a compile-time size N, or Eigen::Dynamic with a
// compile-time upper bound MaxN, in which case storage is still fixed (no heap) and the size is
// chosen at construction. The core never allocates after construction and needs neither
// exceptions nor RTTI.
//
// The C++ namespace is `dremlib`, not `drem`: glibc and newlib declare a legacy math function
// ::drem(double, double) in <math.h> (visible under _GNU_SOURCE, which g++ always sets), and a
// namespace cannot share a name with a global function. Headers stay under <drem/...>.
#pragma once

#include <Eigen/Core>
#include <concepts>
#include <cstddef>

namespace dremlib {

/// The scalar types the core is written for.
template <typename S>
concept Real = std::same_as<S, float> || std::same_as<S, double>;

/// Column vector of size N (or Dynamic with upper bound MaxN), heap-free.
template <Real S, int N, int MaxN = N>
using Vector = Eigen::Matrix<S, N, 1, Eigen::ColMajor, MaxN, 1>;

/// Matrix R x C (either may be Dynamic with an upper bound), heap-free.
template <Real S, int R, int C, int MaxR = R, int MaxC = C>
using Matrix = Eigen::Matrix<S, R, C,
                             (C == 1 && R != 1)   ? Eigen::ColMajor
                             : (R == 1 && C != 1) ? Eigen::RowMajor
                                                  : Eigen::ColMajor,
                             MaxR, MaxC>;

/// Size N + K at compile time, Dynamic if either is.
constexpr int add_sizes(int a, int b) {
  return (a == Eigen::Dynamic || b == Eigen::Dynamic) ? Eigen::Dynamic : a + b;
}

/// One configuration problem: the field it concerns and what is wrong, all static strings. The
/// field is named relative to the Config whose validate() found it: `key` is the field's name in
/// the part of the Config named by `scope` (a member such as "stage1"), or in the Config itself
/// when `scope` is null.
struct Problem {
  const char* key = nullptr;
  const char* message = nullptr;
  const char* scope = nullptr;
};

/// The problems a configuration has, as found by its validate(). Fixed capacity, no heap; a
/// configuration with more problems than fit still reports that it is invalid (overflowed).
class Problems {
 public:
  static constexpr std::size_t capacity = 16;

  void add(const char* key, const char* message, const char* scope = nullptr) {
    if (count_ < capacity) {
      items_[count_++] = Problem{key, message, scope};
    } else {
      overflowed_ = true;
    }
  }
  /// Adds a problem when `bad` holds; returns `bad`.
  bool check(bool bad, const char* key, const char* message, const char* scope = nullptr) {
    if (bad) add(key, message, scope);
    return bad;
  }
  /// Appends the problems of a part of the Config: those without a scope get `scope` (the
  /// part's member name).
  void append(const Problems& other, const char* scope = nullptr) {
    for (std::size_t i = 0; i < other.size(); ++i) {
      add(other[i].key, other[i].message, other[i].scope ? other[i].scope : scope);
    }
    overflowed_ = overflowed_ || other.overflowed_;
  }
  [[nodiscard]] bool ok() const { return count_ == 0 && !overflowed_; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool overflowed() const { return overflowed_; }
  const Problem& operator[](std::size_t i) const { return items_[i]; }
  const Problem* begin() const { return items_; }
  const Problem* end() const { return items_ + count_; }

 private:
  Problem items_[capacity]{};
  std::size_t count_ = 0;
  bool overflowed_ = false;
};

}  // namespace dremlib
