#include "potential/graded_molecular_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "so3/so3.hpp"

namespace sectio::potential {

section::GradedRuleOptions graded_rule_for(const GradedQuadratureOptions& o) {
  if (!(o.tolerance >= 1e-8 && o.tolerance <= 0.1))
    throw std::invalid_argument("graded quadrature: tolerance must be in [1e-8, 0.1]");
  section::GradedRuleOptions r;
  // Calibrated on two coplanar disks (R = 0.1, vdW m = 6) against the exact series
  // (potential/disk_series.hpp) at g/R = 0.1, 0.01, 0.001 with grading 2: relative error of
  // the force (the larger one; the energy's is 2-3x smaller) 3e-2 .. 8e-2 at order 2,
  // 1.5e-3 .. 6e-3 at 3, 6e-5 .. 3e-4 at 4, then about x25 smaller per order. The order is
  // the smallest whose error at g/R = 1e-3 is below the tolerance with a margin:
  // p = 2 + ceil(log10(0.1 / tol) / log10(12)) (tol 1e-2 -> 3, 1e-3 -> 4, 1e-4 -> 5).
  r.grading = 2.0;
  r.order = std::min(16, 2 + std::max(0, int(std::ceil(std::log10(0.1 / o.tolerance) /
                                                       std::log10(12.0) - 1e-9))));
  if (o.grading > 0) r.grading = o.grading;
  if (o.order > 0) r.order = o.order;
  r.max_cells = o.max_cells;
  return r;
}

GradedMolecularLaw::GradedMolecularLaw(section::CrossSection s1, section::CrossSection s2,
                                       MoleculePotential phi, GradedQuadratureOptions options)
    : s1_(std::move(s1)),
      s2_(std::move(s2)),
      d1_(s1_.shape),
      d2_(s2_.shape),
      phi_(std::move(phi)),
      options_(options),
      rule_(graded_rule_for(options)) {
  rule_.min_distance = phi_.regularization();
  if (options_.order == 0) rule_.order = std::max(rule_.order, 2);
}

GradedMolecularLaw::Selection GradedMolecularLaw::select(const Vec3& R21, const Vec3& Psi21,
                                                         bool want_hessian) const {
  const Mat3 L = so3::exp<double>(Psi21);
  // section 1 point (0, xi): distance to section 2 at R21 + L (0, eta)
  auto to2 = [&](const section::Vec2& xi) {
    const Vec3 y = L.transpose() * (Vec3(0.0, xi.x(), xi.y()) - R21);
    return std::hypot(y.x(), d2_(section::Vec2(y.y(), y.z())));
  };
  auto to1 = [&](const section::Vec2& eta) {
    const Vec3 x = R21 + L * Vec3(0.0, eta.x(), eta.y());
    return std::hypot(x.x(), d1_(section::Vec2(x.y(), x.z())));
  };
  const section::GradedCells c1 = section::graded_cells(s1_, to2, rule_);
  const section::GradedCells c2 = section::graded_cells(s2_, to1, rule_);
  Selection sel;
  sel.cells = {c1.cells.size(), c2.cells.size()};
  sel.order = rule_.order;
  auto at = [&](int p) {
    sel.q1 = section::cell_quadrature(c1, p);
    sel.q2 = section::cell_quadrature(c2, p);
    return std::make_unique<MolecularLaw>(sel.q1, sel.q2, phi_);
  };
  sel.capped = c1.capped || c2.capped;
  // fixed order, or touching/overlapping sections (the refinement was capped and a higher
  // order would not converge either): no estimate
  if (options_.order > 0 || sel.capped) {
    if (sel.capped && options_.order == 0) sel.order = 2;  // bounded cost, no accuracy claim
    sel.law = at(sel.order);
    return sel;
  }
  // A posteriori: accept order p when p - 1 differs from it by at most 10 tol in the value and
  // in the gradient (the error falls by x11 .. x40 per order, so p is then within tol;
  // measured worst case 0.6 tol: disks at g/R = 1e-3, tolerance 1e-2).
  const double C = 10.0 * options_.tolerance;
  LawValue lo = at(sel.order - 1)->evaluate(R21, Psi21, false);
  for (;;) {
    auto law = at(sel.order);
    const LawValue hi = law->evaluate(R21, Psi21, want_hessian);
    const bool ok = std::abs(hi.pi - lo.pi) <= C * std::abs(hi.pi) &&
                    (hi.gradient - lo.gradient).norm() <= C * hi.gradient.norm();
    if (ok || sel.order == std::min(16, rule_.order + 3)) {
      sel.law = std::move(law);
      sel.value = hi;
      sel.estimated = true;
      return sel;
    }
    lo = hi;
    ++sel.order;
  }
}

std::pair<section::Quadrature, section::Quadrature> GradedMolecularLaw::rules(
    const Vec3& R21, const Vec3& Psi21) const {
  Selection s = select(R21, Psi21);
  return {std::move(s.q1), std::move(s.q2)};
}

MolecularLaw GradedMolecularLaw::frozen(const Vec3& R21, const Vec3& Psi21) const {
  return *select(R21, Psi21).law;
}

LawValue GradedMolecularLaw::evaluate(const Vec3& R21, const Vec3& Psi21,
                                      bool want_hessian) const {
  return evaluate(R21, Psi21, want_hessian ? Order::hessian : Order::gradient);
}

LawValue GradedMolecularLaw::evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const {
  const Selection s = select(R21, Psi21, order == Order::hessian);
  if (s.estimated) {
    if (order != Order::value) return s.value;
    LawValue v;
    v.pi = s.value.pi;
    return v;
  }
  return s.law->evaluate(R21, Psi21, order);
}

}  // namespace sectio::potential
