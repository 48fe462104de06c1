// drem/estimator/refine.hpp: what a model reports once its finite-time estimate is certified.
// Every model names its refinement with this enum; each model's validate() says which values it
// offers and with which extension.
//
// The finite-time estimate is exact from the moment it is certified when the regression is; on
// noisy data it is a weighted mean of the regression's solutions over time, the early, poorly
// excited ones included. The accumulated (Kreisselmeier) extension already holds the equations
// of every sample, M theta = N: in information form, recursive least squares along the
// generator, with M = P^-1 and forgetting a as the forgetting factor e^(-a h). Its solution is
// the mixing's Z / Delta, at no cost, and exact whenever the finite-time estimate is.
#pragma once

namespace dremlib {

enum class Refine {
  /// The finite-time estimate throughout ([Pyrkin2023] eq. 10, [Dang2021] Statement 2).
  none,
  /// Once the finite-time estimate is certified: the least-squares solution M^-1 N of the
  /// accumulated extension (recursive least squares in information form); the finite-time
  /// estimate before. Needs the accumulated extension. The chirp, whose regression is not its
  /// signal model, refines by recursive least squares on the signal model linearised at its
  /// estimate (recursive Gauss-Newton, models/chirp/refinement.hpp).
  rls,
};

}  // namespace dremlib
