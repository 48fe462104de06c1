// drem/estimator/extension.hpp: the ways a model makes its stacked regression Y = Phi theta
// (r x q, r >= q rows at each sample) square before mixing, M theta = N with M q x q. Every model
// names its extension with this enum; each model's validate() says which values it offers:
//   timevarying (models/timevarying): none, normal_equations, kreisselmeier;
//   mechanical, pmsm (estimator/drem_stage.hpp): normal_equations, kreisselmeier;
//   chirp: its one regression row is always accumulated (Kreisselmeier, [Korotina2020] eq. 13)
//     and has no choice.
#pragma once

namespace dremlib {

/// How the stacked regression is made square (the one list of the extensions).
enum class Extension {
  /// No extension, the sample's stack as it is: mixed directly when square (r = q, Cramer's rule
  /// on Phi, [Dang2021]), through its normal equations Phi^T Phi, Phi^T Y when r > q.
  none,
  /// M = Phi^T Phi, N = Phi^T Y of this sample alone, also when Phi is square ([Pyrkin2023] eq. 7).
  normal_equations,
  /// The equations of all samples so far, accumulated with forgetting rate a
  /// (M' = -a M + Phi^T Phi, N' = -a N + Phi^T Y, [Korotina2020] eq. 13); with time-varying
  /// parameters carried along their generator (models/timevarying/config.hpp).
  kreisselmeier,
};

}  // namespace dremlib
