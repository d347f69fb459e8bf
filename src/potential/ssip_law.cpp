#include "potential/ssip_law.hpp"

#include <limits>

namespace sectio::potential {
LawValue SsipLaw::evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const {
  return evaluate(R21, Psi21, order == Order::hessian);
}
double SsipLaw::cutoff() const { return std::numeric_limits<double>::infinity(); }
}  // namespace sectio::potential
