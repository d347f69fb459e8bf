#include "potential/quadratic_law.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace sectio::potential {

namespace {
void require_spd(const Mat3& C, const char* what) {
  if (!C.allFinite() || (C - C.transpose()).cwiseAbs().maxCoeff() > 1e-12 * C.cwiseAbs().maxCoeff())
    throw std::invalid_argument(std::string(what) + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> es(C, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues().minCoeff() > 0.0))
    throw std::invalid_argument(std::string(what) + " must be positive definite");
}
}  // namespace

QuadraticLaw::QuadraticLaw(const Mat3& C_R, const Mat3& C_Psi, const Vec3& R0, const Vec3& Psi0)
    : C_R_(C_R), C_Psi_(C_Psi), R0_(R0), Psi0_(Psi0) {
  require_spd(C_R_, "QuadraticLaw: C_R");
  require_spd(C_Psi_, "QuadraticLaw: C_Psi");
}

LawValue QuadraticLaw::evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const {
  return evaluate(R21, Psi21, want_hessian ? Order::hessian : Order::gradient);
}

LawValue QuadraticLaw::evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const {
  const bool want_hessian = order == Order::hessian;
  const Vec3 Rh = R21 - R0_;       // section 5.1
  const Vec3 Ph = Psi21 - Psi0_;   // additive offset, as the paper states
  const Vec3 gR = C_R_ * Rh, gP = C_Psi_ * Ph;
  LawValue v;
  v.pi = 0.5 * Rh.dot(gR) + 0.5 * Ph.dot(gP);  // eq. (63)
  if (order == Order::value) return v;
  v.gradient << gR, gP;
  if (want_hessian) {
    v.hessian.setZero();
    v.hessian.block<3, 3>(0, 0) = C_R_;
    v.hessian.block<3, 3>(3, 3) = C_Psi_;
  }
  return v;
}

PenaltyLaw::PenaltyLaw(double eps_r, double eps_psi, const Vec3& R0, const Vec3& Psi0)
    : QuadraticLaw(eps_r * Mat3::Identity(), eps_psi * Mat3::Identity(), R0, Psi0) {}

LagrangeLaw::LagrangeLaw(const Vec3& lambda_R, const Vec3& lambda_Psi, const Vec3& R0,
                         const Vec3& Psi0)
    : lambda_R_(lambda_R), lambda_Psi_(lambda_Psi), R0_(R0), Psi0_(Psi0) {}

Vec6 LagrangeLaw::constraint(const Vec3& R21, const Vec3& Psi21) const {
  Vec6 g;
  g << R21 - R0_, Psi21 - Psi0_;
  return g;
}

void LagrangeLaw::set_multipliers(const Vec3& lambda_R, const Vec3& lambda_Psi) {
  lambda_R_ = lambda_R;
  lambda_Psi_ = lambda_Psi;
}

Vec6 LagrangeLaw::multipliers() const {
  Vec6 l;
  l << lambda_R_, lambda_Psi_;
  return l;
}

LawValue LagrangeLaw::evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const {
  return evaluate(R21, Psi21, want_hessian ? Order::hessian : Order::gradient);
}

LawValue LagrangeLaw::evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const {
  LawValue v;  // the Hessian is zero (LawValue's default) on every order
  v.pi = multipliers().dot(constraint(R21, Psi21));  // eq. (68)
  if (order != Order::value) v.gradient = multipliers();
  return v;
}

LagrangeCoupling evaluate_lagrange_coupling(const LagrangeLaw& law, const Vec3& r1,
                                            const Mat3& Lambda1, const Vec3& r2,
                                            const Mat3& Lambda2) {
  const PairResult pr = evaluate_pair(law, r1, Lambda1, r2, Lambda2, true);
  LagrangeCoupling c;
  c.q = pr.q;
  c.constraint = law.constraint(pr.q.R21, pr.q.Psi21);
  c.jacobian = variation_matrix(pr.q, Lambda1);  // dg/du = d(R21, Psi21)/du
  c.residual = pr.residual;
  c.stiffness = pr.tangent;
  return c;
}

}  // namespace sectio::potential
