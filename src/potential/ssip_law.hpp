#pragma once
// One interface for every section-section interaction potential (SSIP) law
// pi_bar(R21, Psi21) in the material relative coordinates (paper eq. 28, 37):
//   R21 = Lambda1^T (r2 - r1),  Psi21 = rv(Lambda1^T Lambda2).
// A law returns its value and its additive gradient and Hessian with respect to the
// six coordinates q = (R21, Psi21); forces and moments (eq. 53) and their
// linearization are built from these in potential/section_pair.hpp.
#include <Eigen/Core>
#include <memory>
#include <string>

namespace sectio::potential {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// How much of a law a caller needs: the value, the value and the gradient, or all three.
// Energy-only evaluations (line searches, energy records) ask for Order::value and get no
// derivative work; the residual asks for Order::gradient, the tangent for Order::hessian.
enum class Order { value, gradient, hessian };

struct LawValue {
  double pi = 0;
  Vec6 gradient = Vec6::Zero();  // (d pi/d R21, d pi/d Psi21), additive; Order >= gradient
  Mat6 hessian = Mat6::Zero();   // only filled when requested (Order::hessian)
};

class SsipLaw {
 public:
  virtual ~SsipLaw() = default;
  virtual std::string name() const = 0;
  virtual LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const = 0;
  // The order-based entry point. The default forwards to evaluate(R21, Psi21, order ==
  // Order::hessian) (so a law that implements only the bool form keeps working; its value
  // path then still computes the gradient). Laws with dedicated kernels override both, with
  // evaluate(bool) == evaluate(order) for order = bool ? hessian : gradient. A derived class
  // that overrides one overload writes `using SsipLaw::evaluate;` to keep the other visible.
  virtual LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const;
  // Centroid distance beyond which the law is (treated as) zero; infinity if none.
  virtual double cutoff() const;
};

}  // namespace sectio::potential
