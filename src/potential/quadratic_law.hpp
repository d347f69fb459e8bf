#pragma once
// Quadratic SSIP laws with a reference configuration (paper sections 5.1, 5.3, 5.4):
//   quadratic (eq. 63):  pi = 1/2 R^.C_R R^ + 1/2 Psi^.C_Psi Psi^
//   penalty   (eq. 66):  C_R = eps_r I, C_Psi = eps_psi I
//   Lagrange  (eq. 68):  pi = lambda_R.R^ + lambda_Psi.Psi^
// with R^ = R21 - R21^0 and Psi^ = Psi21 - Psi21^0. The paper (section 5.1) defines the
// rotational offset *additively* on the rotation vector, Psi^ = Psi21 - Psi21^0, not as
// rv(exp(-Psi^0) exp(Psi21)); we implement what it states. Consequence (section 5.3): the
// moment M2 = T^T(Psi21) C_Psi Psi^ is nonlinear in Psi^, and for Psi^0 = 0 and isotropic
// C_Psi = eps I it reduces to eps Psi21 by (A.4).
#include "potential/section_pair.hpp"
#include "potential/ssip_law.hpp"

namespace sectio::potential {

class QuadraticLaw : public SsipLaw {
 public:
  // C_R, C_Psi: constant material tensors (coordinates of c_r, c_psi in the frame g_1,
  // eq. 64), symmetric positive definite; throws std::invalid_argument otherwise.
  QuadraticLaw(const Mat3& C_R, const Mat3& C_Psi, const Vec3& R0 = Vec3::Zero(),
               const Vec3& Psi0 = Vec3::Zero());
  std::string name() const override { return "quadratic"; }
  // Own paths: Order::value fills no gradient, Order::gradient no Hessian.
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override;
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const override;

  const Mat3& C_R() const { return C_R_; }
  const Mat3& C_Psi() const { return C_Psi_; }
  const Vec3& R0() const { return R0_; }
  const Vec3& Psi0() const { return Psi0_; }

 private:
  Mat3 C_R_, C_Psi_;
  Vec3 R0_, Psi0_;
};

// Penalty potential, eq. (66): the quadratic law with C_R = eps_r I, C_Psi = eps_psi I.
class PenaltyLaw : public QuadraticLaw {
 public:
  PenaltyLaw(double eps_r, double eps_psi, const Vec3& R0 = Vec3::Zero(),
             const Vec3& Psi0 = Vec3::Zero());
  std::string name() const override { return "penalty"; }
  double eps_r() const { return C_R()(0, 0); }
  double eps_psi() const { return C_Psi()(0, 0); }
};

// Lagrange-multiplier potential, eq. (68), for given material multipliers
// (lambda_R, lambda_Psi): the coupling force is F2 = lambda_R, the moment
// M2 = T^T(Psi21) lambda_Psi (eq. 70). Its Hessian w.r.t. (R21, Psi21) is zero; all the
// second-order terms of the saddle-point system come from the kinematics.
class LagrangeLaw : public SsipLaw {
 public:
  LagrangeLaw(const Vec3& lambda_R, const Vec3& lambda_Psi, const Vec3& R0 = Vec3::Zero(),
              const Vec3& Psi0 = Vec3::Zero());
  std::string name() const override { return "lagrange"; }
  // Linear: value and gradient cost the same on every order, the Hessian is zero.
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override;
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const override;

  // Constraint values g = (R21 - R21^0, Psi21 - Psi21^0), eq. (65).
  Vec6 constraint(const Vec3& R21, const Vec3& Psi21) const;
  void set_multipliers(const Vec3& lambda_R, const Vec3& lambda_Psi);
  Vec6 multipliers() const;

 private:
  Vec3 lambda_R_, lambda_Psi_, R0_, Psi0_;
};

// Everything a coupling element needs for the saddle-point system of eq. (70) at one
// pair of sections, with u = (r1, theta1, r2, theta2) (left multiplicative rotations):
//   residual_u      = B^T lambda = (f1, m1, f2, m2)      (virtual work of the multipliers)
//   residual_lambda = constraint g
//   [ stiffness  jacobian^T ] [du     ]
//   [ jacobian   0          ] [dlambda]
// where jacobian = dg/du = B (eq. 33) and stiffness = d(B^T lambda)/du at fixed lambda.
struct LagrangeCoupling {
  RelativeCoordinates q;
  Vec6 constraint = Vec6::Zero();
  Mat6x12 jacobian = Mat6x12::Zero();
  Vec12 residual = Vec12::Zero();
  Mat12 stiffness = Mat12::Zero();
};

LagrangeCoupling evaluate_lagrange_coupling(const LagrangeLaw& law, const Vec3& r1,
                                            const Mat3& Lambda1, const Vec3& r2,
                                            const Mat3& Lambda2);

}  // namespace sectio::potential
