// The chirp model's estimator, compiled once for the project's own targets (the explicit
// instantiation declarations at the end of drem/models/chirp/estimator.hpp, under
// DREM_PREBUILT_INSTANCES). A user of the header-only library needs none of this.
#include "drem/models/chirp/estimator.hpp"

namespace dremlib::chirp {

template class Estimator<double, double>;
template class Estimator<float, double>;
template class Estimator<float, float>;

}  // namespace dremlib::chirp
