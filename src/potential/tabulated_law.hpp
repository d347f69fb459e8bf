#pragma once
// Tabulated SSIP law (paper section 4.3, last paragraph): pi sampled from the quadrature law
// (eq. 23) at grid points and interpolated by tensor-product cubic B-splines (C2), with the
// exact gradient and Hessian of the interpolant in q = (R21, Psi21).
//
// Invariant coordinates for two circular homogeneous sections. The pair is invariant under
// a common rigid rotation (that is why pi depends on (R21, Psi21) only) and, in addition,
// under the spin of each disk about its own normal (n1 = e1, n2 = Lambda21 e1). What is left
// is the geometry of a centre line R21 and two unit normals n1, n2: four numbers,
//   d = |R21|,  theta1 = acos(n1.R/d),  theta2 = acos(n2.R/d)   (polar angles of the normals
//   about the centre line),  w = (n1.n2 - a b) / sqrt((1 - a^2)(1 - b^2)), a = cos theta1,
//   b = cos theta2 (cosine of the dihedral angle between the planes (R, n1) and (R, n2)).
// (theta1, theta2, w) fill the box [0, pi]^2 x [-1, 1] exactly (every box point is a
// configuration, unlike (a, b, n1.n2)), so the table has no empty cells. pi is smooth in
// them (its polar expansion has terms theta^k T_k(w)) but NOT in a = cos theta near
// a = +-1 (a term theta cos(phi) = sqrt(2(1 - a)) w), hence angles rather than cosines.
// The coordinate map is singular where a normal is parallel to R (sin theta = 0): there pi
// does not depend on w, but the derivatives of theta and w blow up; the table is not meant
// for configurations with a disk axis within a grid cell of the centre line.
// The distance axis is t = ln d and the table stores g = pi d^p (p = the far-field power of
// a single power law, else 0) so that the spline sees a slowly varying function; beyond
// d_max the law is zero (cutoff), below d_min the boundary cell is extrapolated.
// The samples come from the quadrature law, whose discrete polar rule breaks the spin
// symmetry slightly (relative defect 4e-3 at order 4, 8e-6 at 8, 7e-10 at 16, tested):
// build tables with order >= 6.
#include <array>
#include <string>
#include <vector>

#include "potential/molecule_potential.hpp"
#include "potential/ssip_law.hpp"
#include "section/cross_section.hpp"

namespace sectio::potential {

struct TableOptions {
  double d_min = 0, d_max = 0;  // 0: chosen from the radii (d_min = 1.2 (R1 + R2), d_max = 8 (R1 + R2))
  int n_d = 16, n_a = 9, n_b = 9, n_w = 9;  // grid nodes per axis (>= 4): d, theta1, theta2, w
  int order = 6;                            // quadrature order for the samples
};

class TabulatedLaw : public SsipLaw {
 public:
  // Throws std::invalid_argument unless both sections are homogeneous circles (or annuli).
  static TabulatedLaw build(const section::CrossSection& s1, const section::CrossSection& s2,
                            const MoleculePotential& phi, const TableOptions& options);
  static TabulatedLaw load(const std::string& path);  // JSON text of to_json_text
  // The table file's text (JSON, one line). This layer writes no files: the caller saves
  // it with io::write_file_atomically (io/safe_file.hpp), as `sectio section --table` does.
  std::string to_json_text() const;

  std::string name() const override { return "tabulated"; }
  // Own paths: value in doubles (no derivatives of the coordinates or the spline), gradient
  // by first-order jets, Hessian by second-order jets; evaluate(bool) forwards to them.
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override;
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const override;
  // Second-order jets on every path (the code before the order paths), for tests/benchmarks.
  LawValue evaluate_reference(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const;
  double cutoff() const override;

  std::size_t sample_count() const { return values_.size(); }
  // Reduced coordinates (t, theta1, theta2, w) of a configuration.
  static std::array<double, 4> coordinates(const Vec3& R21, const Vec3& Psi21);
  // Interpolant and its derivatives in the reduced coordinates y = (t, theta1, theta2, w).
  double spline(const std::array<double, 4>& y, double* grad, double* hess) const;

 private:
  std::array<double, 4> lo_{}, hi_{};
  std::array<int, 4> n_{};
  double power_ = 0;
  std::vector<double> values_;  // node values g, row-major (t, a, b, w)
  std::vector<double> coef_;    // B-spline coefficients, (n+2) per axis
  template <class J>
  LawValue evaluate_as(const Vec3& R21, const Vec3& Psi21) const;  // J = Jet1 or Jet
};

}  // namespace sectio::potential
