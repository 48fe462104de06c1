// The PMSM model's per-sample update() and stage 1's first() and step(), compiled once for the
// project's own targets (the explicit instantiation declarations at the end of
// drem/models/pmsm/estimator.hpp, under DREM_PREBUILT_INSTANCES). A user of the header-only library
// needs none of this.
#include "drem/models/pmsm/estimator.hpp"

namespace dremlib::pmsm {

template void Stage1<double, 4, false>::first(const Two&, const Two&, const Two&, double);
template bool Stage1<double, 4, false>::step(const Two&, const Two&, const Two&, double, double);
template void Stage1<double, 4, true>::first(const Two&, const Two&, const Two&, double);
template bool Stage1<double, 4, true>::step(const Two&, const Two&, const Two&, double, double);
template void Stage1<float, 4, false>::first(const Two&, const Two&, const Two&, float);
template bool Stage1<float, 4, false>::step(const Two&, const Two&, const Two&, float, float);
template void Stage1<float, 4, true>::first(const Two&, const Two&, const Two&, float);
template bool Stage1<float, 4, true>::step(const Two&, const Two&, const Two&, float, float);
template auto Estimator<double, 4, 4, double>::update(const Sample&) -> const Estimate&;
template auto Estimator<float, 4, 4, double>::update(const Sample&) -> const Estimate&;

}  // namespace dremlib::pmsm
