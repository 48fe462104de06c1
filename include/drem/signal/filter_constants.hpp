// drem/signal/filter_constants.hpp: a short list of filter constants l_1..l_k of a filter bank
// (alpha_1..alpha_k of [Pyrkin2023]'s stage 1, beta_1..beta_k of its stage 2), fixed capacity, no
// heap.
//
//   FilterConstants<double, 4> betas{50, 75, 100};
//
// A list longer than the capacity is remembered as overflowed and reported by validate(), never
// cut silently.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>

#include "drem/common.hpp"

namespace dremlib {

template <Real S, int Max>
class FilterConstants {
 public:
  static constexpr int capacity = Max;

  FilterConstants() = default;
  FilterConstants(std::initializer_list<S> values) { assign(values); }

  FilterConstants& operator=(std::initializer_list<S> values) {
    assign(values);
    return *this;
  }

  /// Appends one constant (an append beyond the capacity marks the list overflowed).
  void push_back(S v) {
    if (size_ < Max) {
      values_[static_cast<std::size_t>(size_++)] = v;
    } else {
      overflowed_ = true;
    }
  }
  void clear() {
    size_ = 0;
    overflowed_ = false;
  }

  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] bool overflowed() const { return overflowed_; }
  S operator[](int i) const { return values_[static_cast<std::size_t>(i)]; }
  const S* begin() const { return values_.data(); }
  const S* end() const { return values_.data() + size_; }

  /// The smallest constant (the slowest pole); 0 for an empty list.
  S smallest() const {
    S m = size_ > 0 ? values_[0] : S(0);
    for (int i = 1; i < size_; ++i) m = values_[static_cast<std::size_t>(i)] < m ? (*this)[i] : m;
    return m;
  }

  /// Problems under `key`: between min_count and Max entries, each finite and > 0, all distinct
  /// (equal constants give equal rows and a singular extended regression).
  Problems validate(const char* key, int min_count) const {
    Problems p;
    p.check(overflowed_, key, "more filter constants than the estimator was built for");
    p.check(size_ < min_count, key, "too few filter constants for the number of unknowns");
    bool positive = true, distinct = true;
    for (int i = 0; i < size_; ++i) {
      const S v = (*this)[i];
      positive = positive && std::isfinite(v) && v > S(0);
      for (int j = 0; j < i; ++j) distinct = distinct && (*this)[j] != v;
    }
    p.check(!positive, key, "every filter constant must be finite and > 0 [rad/s]");
    p.check(!distinct, key, "filter constants must be distinct");
    return p;
  }

 private:
  void assign(std::initializer_list<S> values) {
    clear();
    for (S v : values) push_back(v);
  }
  std::array<S, static_cast<std::size_t>(Max)> values_{};
  int size_ = 0;
  bool overflowed_ = false;
};

}  // namespace dremlib
