// drem/estimator/generator.hpp: known linear generators of time-varying parameters ([Dang2021]).
//
// A parameter a(t) follows theta' = G theta with a = theta_1, and theta = (a, a', ..., ) holds the
// parameter and its derivatives in every kind, so estimates of derivatives come out alike:
// - polynomial of degree d ([Dang2021]):     dim d + 1, G the upper shift matrix,
//     exp(G h)_{ij} = h^(j-i) / (j-i)!;
// - sinusoid of known omega plus an offset:  a = c0 + c1 sin(omega t) + c2 cos(omega t),
//     theta = (a, a', a''), a''' = -omega^2 a'   (without offset: (a, a'), a'' = -omega^2 a);
// - exponential of known rate plus offset:   a = c0 + c1 e^{rate t}, theta = (a, a'),
//     a'' = rate a'                           (without offset: (a), a' = rate a).
// (the paper's Corollary; constant parameters are polynomials of degree 0). A Generator is a
// block-diagonal mix of such blocks, one per parameter, and exp(G h) is formed block by block in
// closed form (no series, no matrix exponential).
#pragma once

#include <cmath>

#include "drem/common.hpp"
#include "drem/signal/phi_functions.hpp"

namespace dremlib {

enum class GeneratorKind { polynomial, sinusoid, exponential };

template <Real S>
struct GeneratorBlock {
  GeneratorKind kind = GeneratorKind::polynomial;
  int offset = 0;  ///< first index of the block in theta
  int dim = 1;     ///< size of the block
  S rate = S(0);   ///< omega (sinusoid) or rate (exponential)
  bool with_offset = true;
};

template <Real S, int Q, int MaxQ = Q>
class Generator {
 public:
  using Square = Matrix<S, Q, Q, MaxQ, MaxQ>;
  static constexpr int max_blocks = MaxQ;

  Generator() = default;

  /// q constant parameters (G = 0).
  static Generator constant(int q) {
    Generator g;
    for (int i = 0; i < q; ++i) g.add_polynomial(0);
    return g;
  }

  /// Appends a block; a bad argument or a full generator is remembered and reported by validate().
  Generator& add_polynomial(int degree) { return add({GeneratorKind::polynomial, 0, degree + 1}); }
  Generator& add_sinusoid(S omega, bool with_offset = true) {
    return add({GeneratorKind::sinusoid, 0, with_offset ? 3 : 2, omega, with_offset});
  }
  Generator& add_exponential(S rate, bool with_offset = true) {
    return add({GeneratorKind::exponential, 0, with_offset ? 2 : 1, rate, with_offset});
  }

  Problems validate() const {
    Problems p;
    p.check(too_many_, "generator", "more generator states than the estimator was built for");
    p.check(bad_degree_, "degree", "a polynomial degree must be 0 or more");
    p.check(bad_omega_, "omega", "a sinusoid's omega must be finite and > 0");
    p.check(bad_rate_, "rate", "an exponential's rate must be finite");
    p.check(dim_ == 0, "generator", "no parameter");
    return p;
  }

  int dim() const { return dim_; }
  int blocks() const { return nblocks_; }
  const GeneratorBlock<S>& block(int i) const { return blocks_[i]; }
  /// True when every block is a constant: exp(G h) = I.
  bool is_constant() const { return constant_; }

  /// The generator matrix G (dim x dim).
  Square matrix() const {
    Square g = Square::Zero(dim_, dim_);
    for (int k = 0; k < nblocks_; ++k) {
      const auto& b = blocks_[k];
      const int o = b.offset;
      for (int i = 0; i + 1 < b.dim; ++i) g(o + i, o + i + 1) = S(1);
      if (b.kind == GeneratorKind::sinusoid) {
        const S w2 = b.rate * b.rate;
        if (b.with_offset) {
          g(o + 2, o + 1) = -w2;
        } else {
          g(o + 1, o) = -w2;
        }
      } else if (b.kind == GeneratorKind::exponential) {
        g(o + b.dim - 1, o + b.dim - 1) = b.rate;
      }
    }
    return g;
  }

  /// exp(G h) in closed form, written into e (dim x dim).
  void transition(S h, Square& e) const {
    e.setZero(dim_, dim_);
    for (int k = 0; k < nblocks_; ++k) {
      const auto& b = blocks_[k];
      const int o = b.offset;
      switch (b.kind) {
        case GeneratorKind::polynomial:
          for (int i = 0; i < b.dim; ++i) {
            S term = S(1);
            for (int j = i; j < b.dim; ++j) {
              e(o + i, o + j) = term;
              term = term * h / S(j - i + 1);
            }
          }
          break;
        case GeneratorKind::sinusoid: {
          const S w = b.rate, c = std::cos(w * h), s = std::sin(w * h);
          const S half = std::sin(S(0.5) * w * h) / w;
          const int r = b.with_offset ? 1 : 0;  // the oscillating pair starts at o + r
          if (b.with_offset) {
            e(o, o) = S(1);
            e(o, o + 1) = s / w;
            e(o, o + 2) = S(2) * half * half;  // (1 - cos(w h)) / w^2
            e(o + 1, o + 2) = s / w;
            e(o + 1, o + 1) = c;
            e(o + 2, o + 1) = -w * s;
            e(o + 2, o + 2) = c;
          } else {
            e(o + r, o + r) = c;
            e(o + r, o + r + 1) = s / w;
            e(o + r + 1, o + r) = -w * s;
            e(o + r + 1, o + r + 1) = c;
          }
          break;
        }
        case GeneratorKind::exponential: {
          const S grow = std::exp(b.rate * h);
          if (b.with_offset) {
            e(o, o) = S(1);
            e(o, o + 1) = h * phi1(b.rate * h);  // expm1(rate h) / rate, finite at rate = 0
            e(o + 1, o + 1) = grow;
          } else {
            e(o, o) = grow;
          }
          break;
        }
      }
    }
  }

 private:
  Generator& add(GeneratorBlock<S> b) {
    if (b.kind == GeneratorKind::polynomial && b.dim < 1) {
      bad_degree_ = true;
      return *this;
    }
    if (b.kind == GeneratorKind::sinusoid && !(std::isfinite(b.rate) && b.rate > S(0))) {
      bad_omega_ = true;
      return *this;
    }
    if (b.kind == GeneratorKind::exponential && !std::isfinite(b.rate)) {
      bad_rate_ = true;
      return *this;
    }
    if (nblocks_ >= max_blocks || dim_ + b.dim > MaxQ ||
        (Q != Eigen::Dynamic && dim_ + b.dim > Q)) {
      too_many_ = true;
      return *this;
    }
    b.offset = dim_;
    blocks_[nblocks_++] = b;
    dim_ += b.dim;
    if (!(b.kind == GeneratorKind::polynomial && b.dim == 1)) constant_ = false;
    return *this;
  }

  GeneratorBlock<S> blocks_[max_blocks]{};
  int nblocks_ = 0;
  int dim_ = 0;
  bool constant_ = true;
  bool too_many_ = false, bad_degree_ = false, bad_omega_ = false, bad_rate_ = false;
};

}  // namespace dremlib
