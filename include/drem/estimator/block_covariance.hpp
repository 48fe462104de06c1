// drem/estimator/block_covariance.hpp: error bars for the least-squares estimate of an
// accumulated regression whose residuals the filters correlate in time: the sandwich covariance
// of least squares with the score's long-run variance ([NeweyWest1987]) estimated by
// non-overlapping batch means.
//
// The extension accumulates M = int Phi^T Phi, N = int Phi^T Y (forgotten at rate a, carried
// along the generator theta' = G theta when there is one), and the least-squares estimate is
// theta = M^-1 N. With Y = Phi theta + e, e a zero-mean disturbance correlated over a time tau_c
// (the residuals of filtered signals are: the slowest filter's time constant), the score
// s = int Phi^T e has a variance B and Cov(theta) = M^-1 B M^-1. Where the regressors vary slowly
// against tau_c, B = kappa M with kappa = S_e(0), the residual's two-sided spectral density at
// zero frequency [unit^2 s]; white noise of variance sigma^2 sampled every h has kappa =
// sigma^2 h. A naive sigma^2 h M^-1 with sigma^2 the residuals' variance misses every
// correlation the filters put into them (an order of magnitude at drive rates).
//
// B by batch means: the record is cut into blocks of length T (of the order of tau_c), each
// block's equations accumulated on their own in square-root form, R_b theta = zeta_b
// (regression/square_root_kreisselmeier.hpp; differences of the whole record's sums would lose
// the poorly determined directions to cancellation). A block's score at the estimate theta_e at
// its end, g_b = R_b^T (zeta_b - R_b theta_e) = dN_b - dM_b theta_e, has E[g_b g_b^T] = B_b, the
// block's share of B. The sums are carried to each block's end along the generator (F^T . F,
// F = exp(-G T)) and forgotten by e^(-2 a T) (the squares of the extension's weights). Over the
// blocks during which the estimate was certified (the finite-time estimator converged),
// B_c = sum g_b g_b^T estimates their share of B; the rest of the record (before certification,
// and the open block), of information K_r, enters as kappa K_r with
//     kappa = mean over the excited unknowns i of (B_c)_ii / (K_c)_ii,
// K_c the certified blocks' information. So B = B_c + kappa K_r and Cov(theta) = M^-1 B M^-1.
// A scalar kappa M^-1 alone misses the spread by up to 3.7 times (docs/timevarying.md) where the
// unknowns are nearly collinear (a polynomial generator's states) and the residuals high-passed
// (Y = p/(p + l) y): B is then not proportional to M in the poorly determined directions.
// The figure describes spread, not bias: an error in a regressor (errors in variables), a wrong
// model or a miscalibrated sensor shift the estimate by what no residual shows.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "drem/assert.hpp"
#include "drem/common.hpp"
#include "drem/regression/square_root_kreisselmeier.hpp"

namespace dremlib {

/// The score's long-run variance B from the blocks' scores (the part of BlockCovariance that
/// does not depend on how a block's equations are kept; DremStage's blocks are plain sums): each
/// block adds its score g_b and information dM_b; certified blocks give B_c = sum g_b g_b^T (with
/// Bartlett-weighted lags) and K_c, the others K_r; B = B_c + kappa K_r.
template <Real S, int Q, int MaxQ = Q>
class ScoreVariance {
 public:
  using Square = Matrix<S, Q, Q, MaxQ, MaxQ>;
  using Vec = Vector<S, Q, MaxQ>;
  static constexpr int max_lags = 8;

  ScoreVariance() = default;
  /// u unknowns; `lags` earlier blocks' scores enter with Bartlett weights 1 - j / (lags + 1)
  /// (0 <= lags <= max_lags).
  ScoreVariance(int u, int lags) : u_(u), lags_(lags) {
    DREM_ASSERT(u >= 0 && lags >= 0 && lags <= max_lags);
    for (auto& g : past_) g.setZero(u);
    b_.setZero(u, u);
    k_post_.setZero(u, u);
    k_rest_.setZero(u, u);
    tmp_.setZero(u, u);
    g_.setZero(u);
    reset();
  }

  void reset() {
    b_.setZero();
    k_post_.setZero();
    k_rest_.setZero();
    blocks_ = 0;
    start_certified_ = false;
    valid_past_ = 0;
  }

  /// The sums so far carried to the newest block's end along the generator: A <- F^T A F,
  /// g <- F^T g, F = exp(-G T) (before add(); not needed for a constant generator).
  /// (Products of runtime sizes here are coefficient-based, lazyProduct: Eigen's general kernels
  /// reference the heap for a workspace, which the embedded link refuses.)
  void carry(const Square& f) {
    carry(b_, f);
    carry(k_post_, f);
    carry(k_rest_, f);
    for (int j = 0; j < valid_past_; ++j) {
      g_.noalias() = f.transpose().lazyProduct(past_[j]);
      past_[j] = g_;
    }
  }

  /// Adds a block of score `score` and information `dm`; d = e^(-a T), the extension's weight
  /// over the block; `certified`: whether the estimate is certified at the block's end. The score
  /// counts only when it was certified over the whole block; its information enters the rest
  /// otherwise.
  /// Returns whether the block's score entered.
  bool add(const Vec& score, const Square& dm, S d, bool certified) {
    const S d2 = d * d;
    b_ *= d2;
    k_post_ *= d2;
    k_rest_ *= d2;
    for (int j = 0; j < valid_past_; ++j) past_[j] *= d;
    const bool counted = certified && start_certified_ && score.allFinite() && dm.allFinite();
    if (counted) {
      b_.noalias() += score * score.transpose();
      for (int j = 0; j < std::min(valid_past_, lags_); ++j) {
        const S w = S(1) - S(j + 1) / S(lags_ + 1);
        b_.noalias() += w * (score * past_[j].transpose() + past_[j] * score.transpose());
      }
      k_post_ += dm;
      ++blocks_;
      for (int j = std::min(valid_past_, max_lags - 1); j > 0; --j) past_[j] = past_[j - 1];
      past_[0] = score;
      valid_past_ = std::min(valid_past_ + 1, max_lags);
    } else {
      if (dm.allFinite()) k_rest_ += dm;
      valid_past_ = 0;
    }
    start_certified_ = certified;
    return counted;
  }

  /// Blocks whose score entered the estimate.
  int blocks() const { return blocks_; }
  /// kappa [unit of Y^2 s]: NaN before `min_blocks` certified blocks.
  S kappa(int min_blocks = 2) const {
    if (blocks_ < min_blocks) return std::numeric_limits<S>::quiet_NaN();
    S sum = S(0);
    int count = 0;
    for (int i = 0; i < u_; ++i) {
      if (k_post_(i, i) > S(0)) {
        sum += b_(i, i) / k_post_(i, i);
        ++count;
      }
    }
    return count > 0 ? sum / S(count) : std::numeric_limits<S>::quiet_NaN();
  }
  /// B = B_c + kappa (K_r + open) into `out`, `open` the information not yet in a block; false
  /// (and `out` untouched) before `min_blocks` certified blocks.
  template <typename DO, typename DM>
  bool score_variance(Eigen::MatrixBase<DO>& out, const Eigen::MatrixBase<DM>& open,
                      int min_blocks = 2) const {
    const S k = kappa(min_blocks);
    if (!std::isfinite(k)) return false;
    out = b_ + k * k_rest_;
    out.noalias() += k * open;
    return true;
  }

 private:
  void carry(Square& a, const Square& f) {
    tmp_.noalias() = a.lazyProduct(f);
    a.noalias() = f.transpose().lazyProduct(tmp_);
  }

  int u_ = 0, lags_ = 0;
  Vec past_[max_lags];  // the last certified blocks' scores, newest first
  int valid_past_ = 0;
  Square b_, k_post_, k_rest_, tmp_;
  Vec g_;
  int blocks_ = 0;
  bool start_certified_ = false;
};

/// Error bars of the least-squares solution of the square-root extension along a generator: the
/// blocks' equations kept as R_b theta = zeta_b, their scores into a ScoreVariance.
template <Real S, int Q, int MaxQ = Q>
class BlockCovariance {
 public:
  using Square = Matrix<S, Q, Q, MaxQ, MaxQ>;
  using Vec = Vector<S, Q, MaxQ>;
  static constexpr int max_lags = ScoreVariance<S, Q, MaxQ>::max_lags;

  BlockCovariance() = default;
  /// u unknowns, blocks of `block_time` [s] (> 0), the extension's forgetting rate a >= 0.
  /// `lags` earlier blocks' scores enter with Bartlett weights 1 - j / (lags + 1) (0 <= lags <=
  /// max_lags).
  BlockCovariance(int u, S block_time, S forgetting, int lags = 0)
      : block_time_(block_time), forgetting_(forgetting), scores_(u, lags), block_(u, forgetting) {
    DREM_ASSERT(u >= 0 && block_time > S(0) && forgetting >= S(0));
    f_.setIdentity(u, u);
    dm_.setZero(u, u);
    g_.setZero(u);
    reset();
  }

  void reset() {
    block_.reset();
    scores_.reset();
    elapsed_ = S(0);
  }

  /// Folds the sample's stacked regression into the open block (the extension's step, the same
  /// generator, rows and h); true when the block is complete with it (close() is then due).
  template <typename Gen, typename DP, typename DY>
  bool step(const Gen& gen, const Eigen::MatrixBase<DP>& phi, const Eigen::MatrixBase<DY>& y, S h) {
    block_.step(gen, phi, y, h);
    elapsed_ += h;
    return elapsed_ >= block_time_;
  }

  /// Closes the open block at the estimate theta of this sample (the least-squares solution);
  /// `certified`: whether that estimate is certified now.
  template <typename Gen, typename DT>
  void close(const Gen& gen, const Eigen::MatrixBase<DT>& theta, bool certified) {
    const S d = forgetting_ > S(0) ? std::exp(-forgetting_ * elapsed_) : S(1);
    if (!gen.is_constant()) {  // the sums so far carried to the block's end
      gen.transition(-elapsed_, f_);
      scores_.carry(f_);
    }
    const auto& r = block_.r();
    g_ = block_.zeta();
    g_.noalias() -= r * theta;
    const Vec score = r.transpose().lazyProduct(g_);  // dN - dM theta, without forming dM
    dm_.noalias() = r.transpose().lazyProduct(r);     // dM
    scores_.add(score, dm_, d, certified);
    block_.reset();
    elapsed_ = S(0);
  }

  /// Blocks whose score entered the estimate.
  int blocks() const { return scores_.blocks(); }
  /// kappa [unit of Y^2 s]: NaN before `min_blocks` certified blocks.
  S kappa(int min_blocks = 2) const { return scores_.kappa(min_blocks); }
  /// The score's variance B = B_c + kappa K_r of the whole record into `out` (K_r: the
  /// information of the blocks not certified throughout and of the open block, with squared
  /// weights); false (and `out` untouched) before `min_blocks` certified blocks.
  template <typename DO>
  bool score_variance(Eigen::MatrixBase<DO>& out, int min_blocks = 2) const {
    return scores_.score_variance(out, block_.r().transpose().lazyProduct(block_.r()), min_blocks);
  }
  S block_time() const { return block_time_; }

 private:
  S block_time_ = S(1), forgetting_ = S(0);
  ScoreVariance<S, Q, MaxQ> scores_;
  SquareRootKreisselmeier<S, Q, MaxQ> block_;  // the open block's equations
  Square f_, dm_;
  Vec g_;
  S elapsed_ = S(0);
};

}  // namespace dremlib
