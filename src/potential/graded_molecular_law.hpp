#pragma once
// Molecular SSIP law (paper eq. 23) with section rules graded toward the closest points of the
// two sections in their actual relative position (issue 15, point 2): accurate at small gaps
// for any shape and density, at O((R/g)^(1/2)) points per section instead of the
// O((R/g)^2) of the uniform rule of MolecularLaw.
//
// At every evaluation the two rules are built for the given (R21, Psi21)
// (section/graded_quadrature.hpp: section 1 refined toward section 2 placed at R21 +
// Lambda21 xi2, and section 2 toward section 1). The Gauss order per cell starts from a
// calibrated guess for the tolerance and is raised until the orders p - 1 and p agree to
// 10 x tolerance in pi and in |gradient| (a posteriori; the error falls x11..x40 per order).
// Then the quadrature sum and its exact gradient and Hessian are those of MolecularLaw with
// the rules frozen: the gradient is the derivative of the returned value for the rule of this
// configuration, and the Hessian that of the gradient. The rule changes with q only by steps
// (a cell split or an order that appears or disappears), each below the tolerance, so the
// Newton tangent is the derivative of the residual, and the residual that of the energy, to
// the tolerance (tests/molecular/test_graded_molecular_law.cpp).
#include <memory>

#include "potential/molecular_law.hpp"
#include "section/graded_quadrature.hpp"

namespace sectio::potential {

struct GradedQuadratureOptions {
  // Requested relative accuracy of pi and its gradient, [1e-8, 0.1]: sets the starting
  // order (calibrated for van der Waals, m = 6) and the a-posteriori acceptance.
  double tolerance = 1e-3;
  double grading = 0;  // cell diameter / distance to the partner section; 0: from tolerance
  int order = 0;       // Gauss points per cell and direction, fixed; 0: from tolerance
  std::size_t max_cells = 2000;  // per section (see section::GradedRuleOptions)
};

class GradedMolecularLaw : public SsipLaw {
 public:
  GradedMolecularLaw(section::CrossSection s1, section::CrossSection s2, MoleculePotential phi,
                     GradedQuadratureOptions options = {});

  std::string name() const override { return "molecular_graded"; }
  using SsipLaw::evaluate;
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override;
  // Order::value still selects the order a posteriori (that needs the gradients of two
  // orders) unless the order is fixed; then only the value is computed.
  LawValue evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const override;

  // The molecular law with both rules built (and frozen) for this configuration.
  MolecularLaw frozen(const Vec3& R21, const Vec3& Psi21) const;
  // The two rules for this configuration (section 1, section 2).
  std::pair<section::Quadrature, section::Quadrature> rules(const Vec3& R21,
                                                            const Vec3& Psi21) const;

  // The rules and the order chosen at a configuration, and the law they make.
  struct Selection {
    section::Quadrature q1, q2;
    std::unique_ptr<MolecularLaw> law;
    int order = 0;
    std::pair<std::size_t, std::size_t> cells;
    bool capped = false;     // a section reached max_cells: no order check, no tolerance
    bool estimated = false;  // value holds pi and gradient (Hessian if asked) at `order`
    LawValue value;
  };
  Selection select(const Vec3& R21, const Vec3& Psi21, bool want_hessian = false) const;

  // grading and the starting (or fixed) order
  const section::GradedRuleOptions& rule_options() const { return rule_; }
  const GradedQuadratureOptions& options() const { return options_; }
  const MoleculePotential& potential() const { return phi_; }

 private:
  section::CrossSection s1_, s2_;
  section::ShapeDistance d1_, d2_;
  MoleculePotential phi_;
  GradedQuadratureOptions options_;
  section::GradedRuleOptions rule_;
};

// The (grading, order) the tolerance selects.
section::GradedRuleOptions graded_rule_for(const GradedQuadratureOptions& options);

}  // namespace sectio::potential
