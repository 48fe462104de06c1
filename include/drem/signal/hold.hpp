// drem/signal/hold.hpp: how a sampled input is taken between two samples (docs/core.md).
#pragma once

namespace dremlib {

/// The input hold a filter is discretised for. Each filter step from t_k to t_{k+1} = t_k + h is
/// the exact solution of the continuous filter for the declared input path:
/// - zero_order: v(t) = v_k on [t_k, t_{k+1}) (an inverter's voltage; a value held by a DAC);
/// - first_order: v(t) = v_k + (t - t_k) (v_{k+1} - v_k) / h (smooth signals: currents, angles,
///   outputs), which leaves an error of order h^2 against the true smooth signal.
enum class Hold { zero_order, first_order };

}  // namespace dremlib
