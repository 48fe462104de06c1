// The friction models' per-sample update (FrictionEstimator::update), compiled once for the
// project's own targets (the explicit instantiation declarations at the end of
// drem/models/mechanical/estimator.hpp, under DREM_PREBUILT_INSTANCES). A user of the header-only
// library needs none of this.
#include "drem/models/mechanical/estimator.hpp"

namespace dremlib::mechanical {

template auto FrictionEstimator<double, 4, Friction::viscous, double>::update(const Sample&, double)
    -> const Estimate&;
template auto FrictionEstimator<double, 4, Friction::coulomb, double>::update(const Sample&, double)
    -> const Estimate&;
template auto FrictionEstimator<double, 4, Friction::asymmetric, double>::update(const Sample&,
                                                                                 double)
    -> const Estimate&;
template auto FrictionEstimator<float, 4, Friction::viscous, double>::update(const Sample&, float)
    -> const Estimate&;
template auto FrictionEstimator<float, 4, Friction::coulomb, double>::update(const Sample&, float)
    -> const Estimate&;
template auto FrictionEstimator<float, 4, Friction::asymmetric, double>::update(const Sample&,
                                                                                float)
    -> const Estimate&;

}  // namespace dremlib::mechanical
