#pragma once
// Section-beam interaction potential (SBIP) for short-range power laws between homogeneous
// circular fibres: a cross-section (disk, radius R1, molecule density rho1) of beam 1
// interacts with beam 2 treated near its closest point as a straight infinite cylinder
// (radius R2, density rho2), integrated in closed form over beam 2, so that only the
// integral along beam 1 is numerical (Grill, Meier & Wall 2021, J. Adhesion 97(8) 730-759,
// "single length specific, small separation" reduction; derivation and validity in
// docs/sbip.md).
//
// For Phi = k r^-m (m > 4.5), the Derjaguin half-space energy per area is
//   e(h) = C_n h^-n,  n = m - 4,  C_n = 2 pi k rho1 rho2 / ((m-2)(m-3)(m-4)),
// and the disk of section 1 faces the cylinder with the local gap h = g + w^2/(2 R*) along
// the slab line w (perpendicular to t1 in the tangent plane),
//   1/R* = 1/R1 + cos^2(alpha)/R2,   cos(alpha) = t1.t2,
// so that the energy per unit length of beam 1 is
//   pi = sqrt(2 R*) sum_n C_n B(1/2, n - 1/2) g^(1/2 - n),  B(1/2, n-1/2) = sqrt(pi) G(n-1/2)/G(n).
// g is the gap between the DISK of section 1 and the cylinder: the distance from the axis of
// cylinder 2 of the disk point c1 + R1 u*, u* the unit projection of -n onto the disk plane
// (n the unit normal from the axis to c1), minus R2.
//
// Regularization near contact (GapRegularization, as small_gap): below g_reg the gap function
// sum C_n B g^(1/2-n) is continued by its Taylor polynomial of degree 1 (constant force) or 2
// (linear force); then pi is finite for every g, also for g <= 0 (penetration). Without it,
// g <= 0 throws std::domain_error. Norms are smoothed as sqrt(|x|^2 + eps^2),
// eps = 1e-6 (R1 + R2), so that no configuration (a disk point on the axis, an axis of beam 1
// along the normal) gives NaN; the change of pi is below 1e-10 relative for g > 1e-3 R.
#include <Eigen/Core>
#include <vector>

#include "potential/disk_closed_form_law.hpp"
#include "potential/ssip_factory.hpp"

namespace sectio::potential {

class SectionBeamLaw {
 public:
  using Vec12 = Eigen::Matrix<double, 12, 1>;
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  using Term = DiskSmallGapLaw::Term;  // k r^-m
  // Throws std::invalid_argument for m <= 4.5, radii or densities <= 0, or a regularization
  // without a finite g_reg > 0.
  SectionBeamLaw(const std::vector<Term>& terms, double rho1, double radius1, double rho2,
                 double radius2, const GapRegularization& regularization = {});
  // The power terms of a molecule potential (Lennard-Jones as m = 12 and m = 6); throws
  // std::invalid_argument naming why for anything else or m <= 4.5.
  static std::vector<Term> power_terms(const MoleculePotential& phi);
  // C_n B(1/2, n - 1/2) of one term (the coefficient of sqrt(2 R*) g^(1/2-n)).
  static double prefactor(double k, double m, double rho1, double rho2);

  // sum C_n B g^(1/2-n) and its g-derivatives (regularized)
  GapPowerSum::Value of_gap(double g) const;

  // Energy per unit length of beam 1 and its derivatives in z = (c1, t1, p2, d2): section
  // centroid, section axis (g1 = Lambda1 e1; treated as a free vector, the caller maps spins),
  // a point on the axis of cylinder 2 and its direction (any length > 0).
  struct Value {
    double pi = 0, gap = 0, inv_R_star = 0;
    Vec12 gradient = Vec12::Zero();
    Mat12 hessian = Mat12::Zero();
  };
  Value evaluate(const Eigen::Vector3d& c1, const Eigen::Vector3d& t1, const Eigen::Vector3d& p2,
                 const Eigen::Vector3d& d2, bool want_hessian) const;
  // Own paths: Order::value the geometry in doubles (no AD, gradient and Hessian zero),
  // Order::gradient first-order AD, Order::hessian nested AD; the bool form forwards here
  // (bool ? hessian : gradient).
  Value evaluate(const Eigen::Vector3d& c1, const Eigen::Vector3d& t1, const Eigen::Vector3d& p2,
                 const Eigen::Vector3d& d2, Order order) const;
  // The gap alone (cheap; for cutoffs and output).
  double gap(const Eigen::Vector3d& c1, const Eigen::Vector3d& t1, const Eigen::Vector3d& p2,
             const Eigen::Vector3d& d2) const;

  double radius1() const { return R1_; }
  double radius2() const { return R2_; }
  const GapRegularization& regularization() const { return sum_.reg; }

 private:
  GapPowerSum sum_;  // C_n B g^(1/2-n) per term, regularization
  double R1_, R2_, eps_;
};

}  // namespace sectio::potential
