#pragma once
// Closed-form SSIP laws for two homogeneous circular sections (disks, or annuli for the
// large-separation law) and a power-law molecule potential Phi = k x^-m; cf. Grill, Wall &
// Meier 2020 (IJNME), who reduce the disk-disk integral for the same two regimes.
//
// Large separation (d = |R21| >> radii). With rho_i, A_i, beta_i = (1/A_i) integral xi^2 dA/2
// (disk R^2/4, annulus (R^2 + Ri^2)/4), expanding Phi(|R + y - x|) to second order in the
// section coordinates and averaging over both sections (first moments vanish about the
// centroids):
//   pi = C [ d^-m + (m^2/2)(beta1 + beta2) d^-m-2
//            - (m(m+2)/2) d^-m-4 (beta1 (n1.R)^2 + beta2 (n2.R)^2) ] + O(d^-m-4),
//   C = k rho1 rho2 A1 A2,  n1 = e1,  n2 = Lambda21 e1.
// Terms = 0 keeps only the point-pair limit C d^-m (monopole), terms = 2 adds the rest.
//
// Small separation, van der Waals (m = 6), two coplanar parallel disks (Psi21 ~ 0,
// R21 in the section plane) at surface gap g = d - R1 - R2 << R_i. Our derivation: with local
// parabolic boundaries, integrating x^-6 first along the normal direction u, then along the
// tangential offset w, then along the rim coordinate z gives
//   pi = k rho1 rho2 (3 pi^2 / 256) sqrt(2 R_eff) g^-5/2,   R_eff = R1 R2 / (R1 + R2).
// Published law: Grill, Wall & Meier, IJNME 121(10) (2020) 2285-2330 (arXiv:1907.12997), the
// disk-disk SSIP for small separations and any m > 3.5, as coded by the authors in 4C
// (src/beaminteraction/4C_beaminteraction_beam_to_beam_potential_pair.cpp,
// "DoubleLengthSpecific_SmallSepApprox"):
//   pi = k rho1 rho2 2 pi/(m-2)^2 sqrt(2 R1 R2/(R1+R2)) C_m g^(3.5-m),
//   C_m = Gamma(m-3.5) Gamma((m-1)/2) / (Gamma(m-2) Gamma(m/2-1))   (C_6 = 3 pi/32).
// For m = 6: 2 pi/16 * 3 pi/32 = 3 pi^2/256, identical to ours (prefactor and exponent -5/2);
// tests/molecular/test_section_command.cpp checks the two against each other, and
// tests/molecular/test_disk_closed_form.cpp (m = 6) and tests/potential/test_disk_closed_form.cpp
// (m = 4.5, 6, 9, 12: error first order in g/R) against independent resolved disk integrals.
// Integrating the same local kernel also over the axial offset s reproduces the
// Derjaguin cylinder-cylinder law V/L = k rho1 rho2 pi^2/(12 sqrt 2) sqrt(R_eff) g^-3/2
// (Hamaker A = -pi^2 k rho1 rho2), which checks the chain of integrals.
// DiskSmallGapLaw codes the published law for any m > 3.5 and for sums of such terms, the
// law being linear in Phi: Lennard-Jones 4 eps ((sigma/x)^12 - (sigma/x)^6) is the two terms
// (k, m) = (4 eps sigma^12, 12) and (-4 eps sigma^6, 6).
//
// Regularization near contact (GapRegularization, optional). pi ~ g^(3.5-m) is singular at
// contact; a Newton step that overshoots into g <= 0 would leave the law's domain. Below g_reg
// (Grill, Wall & Meier 2020; 4C's REGULARIZATION_TYPE linear_extrapolation /
// constant_extrapolation below REGULARIZATION_SEPARATION) pi is continued from
// g_reg by its Taylor polynomial in g:
//   constant force:  pi = p + p' (g - g_reg)                        (C1 at g_reg)
//   linear force:    pi = p + p' (g - g_reg) + p''/2 (g - g_reg)^2    (C2 at g_reg)
// with p, p', p'' the law and its g-derivatives at g_reg. Defined for every g, also g <= 0.
// The law depends on d = |R21| through g = d - R1 - R2; pi(d) has a cone point at R21 = 0
// (its d-slope is not zero there), where the force direction R21/d is undefined. So that
// every value, force and Hessian stays finite and smooth, pi is continued below the core
// distance d_core = 0.01 (R1 + R2) (centroids almost coincident: the sections overlap
// nearly fully) as a quadratic polynomial in s = d^2 matching pi, dpi/ds and d2pi/ds2 at
// d_core, as x_reg does for molecules (molecule_potential.hpp): C2 in R21, zero force at
// R21 = 0. Without a regularization g <= 0 throws std::domain_error.
#include <vector>

#include "potential/molecular_law.hpp"
#include "potential/ssip_factory.hpp"
#include "potential/ssip_law.hpp"

namespace sectio::potential {

class DiskLargeSeparationLaw : public SsipLaw {
 public:
  // beta_i = integral of |xi|^2 dA / (2 A_i); area_i, rho_i as in eq. (23).
  DiskLargeSeparationLaw(double k, double m, double rho1, double area1, double beta1, double rho2,
                         double area2, double beta2, int terms = 2);
  static DiskLargeSeparationLaw from_sections(const section::CrossSection& s1,
                                              const section::CrossSection& s2,
                                              const MoleculePotential& phi, int terms = 2);
  std::string name() const override { return "disk_large_separation"; }
  // Own paths: value in plain doubles, gradient by first-order jets, Hessian by second-order
  // jets (one formula, pi_as); evaluate(bool) == evaluate(bool ? hessian : gradient).
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override;
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const override;
  // Second-order jets on every path (the code before the order paths), for tests/benchmarks.
  LawValue evaluate_reference(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const;

 private:
  template <class J>
  J pi_as(const Vec3& R21, const Vec3& Psi21) const;
  double C_, m_, b1_, b2_;
  int terms_;
};

// A sum of powers sum c_i g^e_i of the gap with its value and first two g-derivatives,
// continued below g_reg by its Taylor polynomial (GapRegularization: degree 1 for constant
// force, 2 for linear force). Shared by DiskSmallGapLaw and SectionBeamLaw.
struct GapPowerSum {
  struct Power {
    double c, e;  // c g^e
  };
  struct Value {
    double pi = 0, d1 = 0, d2 = 0;
  };
  std::vector<Power> powers;
  GapRegularization reg;
  Value at_reg;  // at g_reg
  // Sets reg (and at_reg); throws std::invalid_argument without a finite g_reg > 0.
  void regularize(const GapRegularization& r);
  // order = value: pi only (d1 = d2 = 0), gradient: pi and d1 (d2 = 0), hessian: all three
  // (pi the same sum on every order; the Taylor continuation always fills all three).
  Value unregularized(double g, Order order = Order::hessian) const;
  // Throws std::domain_error "<overlap>: ... (gap g <= 0) ..." for g <= 0 without a
  // regularization.
  Value of_gap(double g, const char* overlap, Order order = Order::hessian) const;
};

class DiskSmallGapLaw : public SsipLaw {
 public:
  struct Term {  // molecule potential k x^-m
    double k = 0, m = 0;
  };
  // The power terms of phi, Lennard-Jones split into m = 12 and m = 6; throws
  // std::invalid_argument for a Debye or soft exponential term or a power m <= 3.5.
  static std::vector<Term> power_terms(const MoleculePotential& phi);
  // Throws std::invalid_argument for m <= 3.5, radii <= 0, or a regularization without
  // a finite g_reg > 0.
  DiskSmallGapLaw(const std::vector<Term>& terms, double rho1, double radius1, double rho2,
                  double radius2, const GapRegularization& regularization = {});
  // c in pi = c g^(3.5-m) for one term (m = 6: k rho1 rho2 (3 pi^2/256) sqrt(2 R_eff)).
  static double prefactor(double k, double m, double rho1, double radius1, double rho2,
                          double radius2);
  static double gamma_factor(double m);  // C_m above
  std::string name() const override { return "disk_small_gap"; }
  // Depends on d = |R21| only (orientation effects are outside its range of validity).
  // Own paths: the value path sums the powers only, the gradient path adds d1 (no d2).
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override;
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const override;

  using GapValue = GapPowerSum::Value;  // pi and its first two derivatives in g (or in d)
  // pi(g) with the gap regularization (no core); throws std::domain_error for g <= 0
  // without a regularization.
  GapValue of_gap(double g) const;
  // pi(d) as evaluate uses it, core included; d >= 0.
  GapValue of_distance(double d) const;
  const GapRegularization& regularization() const { return sum_.reg; }
  double core_distance() const { return d_core_; }
  double radius_sum() const { return Rsum_; }

 private:
  GapPowerSum sum_;                  // c g^(3.5-m) per term, regularization
  double Rsum_;
  double d_core_ = 0;                // with a regularization
  double P0_ = 0, P1_ = 0, P2_ = 0;  // core polynomial in s = d^2
};

// The m = 6 (van der Waals) case under its historical name.
class DiskSmallGapVdwLaw : public DiskSmallGapLaw {
 public:
  DiskSmallGapVdwLaw(double k, double rho1, double radius1, double rho2, double radius2,
                     const GapRegularization& regularization = {});
  static double prefactor(double k, double rho1, double radius1, double rho2, double radius2);
  std::string name() const override { return "disk_small_gap_vdw"; }
};

}  // namespace sectio::potential
