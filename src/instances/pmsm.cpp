// The PMSM model's stage 1 and per-sample update, compiled once for the project's own targets (the
// explicit instantiation declarations at the end of drem/models/pmsm/estimator.hpp, under
// DREM_PREBUILT_INSTANCES). A user of the header-only library needs none of this.
#include "drem/models/pmsm/estimator.hpp"

namespace dremlib::pmsm {

template class Stage1<double, 4, false>;
template class Stage1<double, 4, true>;
template class Stage1<float, 4, false>;
template class Stage1<float, 4, true>;
template class Estimator<double, 4, 4, double>;
template class Estimator<float, 4, 4, double>;

}  // namespace dremlib::pmsm
