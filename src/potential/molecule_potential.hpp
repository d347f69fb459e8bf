#pragma once
// Molecule-to-molecule interaction potentials Phi(x), x = |x21| (paper eq. 23, 39).
//
// A potential is a sum of terms (power law k x^-m, Lennard-Jones, Coulomb, Debye-Hueckel,
// steric repulsion). Every evaluation returns, besides Phi, Phi', Phi'', the two scalars that
// build the vector derivatives without dividing by x at the call site:
//   d Phi / d X      = g X,                 g = Phi'(x) / x
//   d^2 Phi / dX dX  = g I + h X X^T,        h = (Phi'' - Phi'/x) / x^2
// Regularization (optional, x_reg > 0): below x_reg, Phi is continued as a quadratic
// polynomial in s = x^2 that matches Phi, dPhi/ds and d^2Phi/ds^2 at s_reg = x_reg^2:
//   Phi(x) = P0 + P1 (s - s_reg) + P2/2 (s - s_reg)^2.
// This is C2 in x, a polynomial of X (so g, h stay finite and smooth at X = 0: no NaN,
// no direction singularity), and equal to the raw Phi for x >= x_reg.
#include <memory>
#include <string>
#include <vector>

namespace sectio::potential {

struct PhiValue {
  double phi = 0, d1 = 0, d2 = 0;  // Phi, Phi', Phi''
  double g = 0, h = 0;             // see above
};

class CustomPotential;  // potential/custom_potential.hpp: formula and table laws

struct PotentialTerm {
  enum class Kind { Power, LennardJones, Debye, SoftExponential, Formula, Table };
  Kind kind = Kind::Power;
  // Power: k x^-m (Coulomb: m = 1; van der Waals: k < 0, m = 6; steric: k > 0, m = 12).
  // LennardJones: 4 epsilon ((sigma/x)^12 - (sigma/x)^6).
  // Debye: k exp(-x/lambda) / x (screened electrostatics, Debye-Hueckel).
  // SoftExponential: k exp(-x/lambda) (soft steric repulsion, finite at contact).
  double k = 0, m = 0;
  double epsilon = 0, sigma = 0;
  double lambda = 0;
  // Formula, Table: a user's Phi(x) (a compiled formula or a spline through samples),
  // shared and immutable.
  std::shared_ptr<const CustomPotential> custom;
};

class MoleculePotential {
 public:
  MoleculePotential() = default;
  explicit MoleculePotential(std::vector<PotentialTerm> terms, double x_reg = 0.0);

  static MoleculePotential power(double k, double m, double x_reg = 0.0);
  static MoleculePotential lennard_jones(double epsilon, double sigma, double x_reg = 0.0);
  static MoleculePotential coulomb(double k, double x_reg = 0.0);
  static MoleculePotential debye(double k, double debye_length, double x_reg = 0.0);
  static MoleculePotential steric_power(double k, double x_reg = 0.0);  // k x^-12
  static MoleculePotential soft_exponential(double k, double length);

  PhiValue evaluate(double x) const;  // with regularization
  PhiValue raw(double x) const;       // sum of the terms, no regularization
  // From s = x^2 (avoids a sqrt where only x^2 is known).
  PhiValue evaluate_squared(double s) const;

  const std::vector<PotentialTerm>& terms() const { return terms_; }
  double regularization() const { return x_reg_; }
  void set_regularization(double x_reg);
  // Smallest x at which the raw terms are defined (a table's first sample; 0 otherwise).
  double domain_start() const;
  // Sum of pure power terms only: true with (k, m) when the potential is a single power law.
  bool single_power(double& k, double& m) const;
  std::string describe() const;

 private:
  std::vector<PotentialTerm> terms_;
  double x_reg_ = 0;
  double P0_ = 0, P1_ = 0, P2_ = 0;  // regularization polynomial in s
};

}  // namespace sectio::potential
