// Law kernels (issue 16.1): the molecular law's block kernel (structure of arrays, moments
// contracted with hand-derived rotation derivatives once per section pair) against the
// previous per-point implementation with AD rotation derivatives (evaluate_reference), for
// every molecule potential (closed-form power laws of even and odd exponent, Lennard-Jones,
// regularized ones with points inside x_reg, Debye, soft exponential, several terms, a
// non-integer exponent, a formula, a spline), shapes with non-uniform densities, and
// rotations from 0 through pi and beyond; the value and gradient paths against the full one;
// central differences; objectivity; the graded law; the order-based default of SsipLaw.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "potential/formula_potential.hpp"
#include "potential/graded_molecular_law.hpp"
#include "potential/law_checks.hpp"
#include "potential/molecular_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/sampled_potential.hpp"
#include "smooth_test_law.hpp"
#include "so3/so3.hpp"

using namespace sectio;
using namespace sectio::potential;
using section::CrossSection;
using section::Vec2;

namespace {

// Shapes with every kind of density: linear, Shepard samples, uniform.
CrossSection annulus_with_gradient() {
  CrossSection s{section::annulus(0.5, 0.2), {}};
  s.density.value = 0.9;
  s.density.gradient = Vec2(-0.5, 0.6);
  return s;
}
CrossSection rectangle_with_samples() {
  CrossSection s{section::rectangle(0.7, 0.35), {}};
  s.density.sample_points = {{-0.3, -0.1}, {0.3, 0.15}, {0.0, 0.0}};
  s.density.sample_values = {0.5, 1.8, 1.1};
  return s;
}
CrossSection triangle_section() {
  return {section::polygon({{0, 0}, {0.8, 0.1}, {0.2, 0.6}}), {}};
}
CrossSection disk(double r) { return {section::circle(r), {}}; }

MoleculePotential formula(const std::string& text, std::map<std::string, double> p,
                          double x_reg = 0) {
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Formula;
  t.custom = std::make_shared<FormulaPotential>(text, std::move(p));
  return MoleculePotential({t}, x_reg);
}
MoleculePotential spline(double x_reg) {
  std::vector<double> x, y;
  for (int i = 0; i < 60; ++i) {
    x.push_back(0.05 + 3.0 * i / 59.0);
    y.push_back(-1e-3 / std::pow(x.back(), 6) + 1e-6 / std::pow(x.back(), 12));
  }
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Table;
  t.custom = std::make_shared<SampledPotential>(x, y);
  return MoleculePotential({t}, x_reg);
}
MoleculePotential two_terms(double x_reg) {
  std::vector<PotentialTerm> t(2);
  t[0].k = -1.0;
  t[0].m = 6;
  t[1].k = 1e-3;
  t[1].m = 12;
  return MoleculePotential(t, x_reg);
}

struct NamedPotential {
  std::string name;
  MoleculePotential phi;
};
std::vector<NamedPotential> potentials() {
  return {{"vdW x^-6", MoleculePotential::power(-1.0, 6)},
          {"steric x^-12", MoleculePotential::steric_power(1e-4)},
          {"coulomb x^-1", MoleculePotential::coulomb(0.7)},
          {"power x^-3 (odd)", MoleculePotential::power(0.5, 3)},
          {"power x^-5.5 (non-integer: general path)", MoleculePotential::power(-0.3, 5.5)},
          {"vdW regularized", MoleculePotential::power(-1.0, 6, 0.35)},
          {"coulomb regularized", MoleculePotential::coulomb(1.0, 0.3)},
          {"lennard_jones", MoleculePotential::lennard_jones(0.2, 0.3)},
          {"lennard_jones regularized", MoleculePotential::lennard_jones(0.2, 0.3, 0.28)},
          {"debye", MoleculePotential::debye(1.0, 0.8)},
          {"debye regularized", MoleculePotential::debye(1.0, 0.8, 0.3)},
          {"soft exponential", MoleculePotential::soft_exponential(2.0, 0.4)},
          {"vdW + steric regularized", two_terms(0.05)},
          {"formula", formula("-C/x^6 + k*exp(-x/l)", {{"C", 1.0}, {"k", 0.3}, {"l", 0.5}})},
          {"formula regularized", formula("4*e*((s/x)^12 - (s/x)^6)", {{"e", 0.2}, {"s", 0.3}}, 0.3)},
          {"spline", spline(0.1)}};
}

struct Configuration {
  Vec3 R, Psi;
};
std::vector<Configuration> configurations() {
  return {{Vec3(0.15, 1.2, -0.4), Vec3(0.3, -0.2, 0.5)},
          {Vec3(0.9, -0.3, 0.2), Vec3(1e-9, -2e-9, 3e-9)},   // series branch near 0
          {Vec3(-0.4, 0.1, 1.1), Vec3::Zero()},
          {Vec3(0.2, 0.3, 0.9), Vec3(0.0, 3.1, 0.05)},         // near pi
          {Vec3(0.5, -0.8, 0.6), Vec3(2.0, 1.5, -1.2)},         // |Psi| = 2.8
          {Vec3(0.3, 0.9, 0.3), Vec3(-2.5, 2.0, 1.2)},          // |Psi| > pi (offset laws)
          {Vec3(0.1, 0.05, 0.1), Vec3(0.2, 0.1, -0.3)}};        // overlapping sections
}

// max |a - b| over max |b| (whole vector/matrix), or over |b| for the value.
double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

struct Agreement {
  double value = 0, gradient = 0, hessian = 0;
};
Agreement agreement(const LawValue& a, const LawValue& b) {
  return {rel(a.pi, b.pi), compare(a.gradient, b.gradient).relative_error,
          compare(a.hessian, b.hessian).relative_error};
}

}  // namespace

TEST(LawKernels, MolecularKernelEqualsReferenceForEveryPotential) {
  const std::vector<std::pair<CrossSection, CrossSection>> sections = {
      {annulus_with_gradient(), rectangle_with_samples()},
      {triangle_section(), annulus_with_gradient()},
      {disk(0.3), disk(0.25)}};
  double worst = 0;
  for (const auto& [s1, s2] : sections)
    for (const NamedPotential& p : potentials()) {
      const MolecularLaw law(s1, s2, p.phi, 3);
      for (const Configuration& c : configurations()) {
        const LawValue ref = law.evaluate_reference(c.R, c.Psi, true);
        const LawValue k = law.evaluate(c.R, c.Psi, Order::hessian);
        ASSERT_TRUE(std::isfinite(ref.pi)) << p.name;
        const Agreement a = agreement(k, ref);
        EXPECT_LE(a.value, 1e-12) << p.name << " at R " << c.R.transpose();
        EXPECT_LE(a.gradient, 1e-12) << p.name << " at R " << c.R.transpose();
        EXPECT_LE(a.hessian, 1e-12) << p.name << " at R " << c.R.transpose();
        worst = std::max({worst, a.value, a.gradient, a.hessian});

        // The gradient and value paths give the same numbers as the full one.
        const LawValue g = law.evaluate(c.R, c.Psi, Order::gradient);
        const LawValue v = law.evaluate(c.R, c.Psi, Order::value);
        EXPECT_EQ(g.pi, k.pi) << p.name;
        EXPECT_EQ(v.pi, k.pi) << p.name;
        EXPECT_TRUE(g.gradient == k.gradient) << p.name;
        EXPECT_TRUE(g.hessian.isZero(0.0) && v.gradient.isZero(0.0)) << p.name;
        // evaluate(bool) is the kernel
        EXPECT_TRUE(law.evaluate(c.R, c.Psi, true).hessian == k.hessian) << p.name;
        EXPECT_TRUE(law.evaluate(c.R, c.Psi, false).gradient == g.gradient) << p.name;
        // and the reference's gradient path its own Hessian-free path
        EXPECT_LE(compare(law.evaluate_reference(c.R, c.Psi, false).gradient, ref.gradient)
                      .relative_error,
                  1e-14);
      }
    }
  std::printf("worst relative difference kernel vs reference: %.2e\n", worst);
}

TEST(LawKernels, MolecularKernelMatchesCentralDifferences) {
  for (const NamedPotential& p : potentials()) {
    const MolecularLaw law(rectangle_with_samples(), annulus_with_gradient(), p.phi, 3);
    for (const Configuration& c :
         {Configuration{Vec3(0.15, 1.2, -0.4), Vec3(0.3, -0.2, 0.5)},
          Configuration{Vec3(0.5, -0.8, 0.6), Vec3(2.0, 1.5, -1.2)},
          Configuration{Vec3(0.3, 0.9, 0.3), Vec3(-2.5, 2.0, 1.2)}}) {
      EXPECT_LT(check_law_gradient(law, c.R, c.Psi).relative_error, 1e-6) << p.name;
      EXPECT_LT(check_law_hessian(law, c.R, c.Psi).relative_error, 1e-5) << p.name;
      EXPECT_LT(law_hessian_asymmetry(law, c.R, c.Psi), 1e-14) << p.name;
    }
  }
}

TEST(LawKernels, MolecularKernelIsObjective) {
  DeterministicRandom rng(16);
  for (const NamedPotential& p : potentials()) {
    const MolecularLaw law(annulus_with_gradient(), triangle_section(), p.phi, 3);
    for (int k = 0; k < 3; ++k) {
      const PairConfiguration c = random_pair_configuration(rng, 1.5, 3.0);
      const ObjectivityReport r = check_objectivity(law, c, rng.rotation());
      EXPECT_TRUE(r.passes(1e-11)) << p.name << ": " << r.pi_error << " " << r.material_error
                                   << " " << r.spatial_error << " " << r.tangent_error;
    }
  }
}

TEST(LawKernels, GradedLawUsesTheKernelWithTheSameSelection) {
  for (const NamedPotential& p :
       {NamedPotential{"vdW", MoleculePotential::power(-1.0, 6, 0.01)},
        NamedPotential{"formula", formula("-C/x^6", {{"C", 1.0}}, 0.01)}}) {
    const GradedMolecularLaw law(disk(0.5), disk(0.5), p.phi, {});
    const Vec3 R(0.02, 1.05, 0.01), Psi(0.1, -0.05, 0.2);
    const LawValue k = law.evaluate(R, Psi, Order::hessian);
    const LawValue ref = law.frozen(R, Psi).evaluate_reference(R, Psi, true);
    const Agreement a = agreement(k, ref);
    EXPECT_LE(a.value, 1e-12) << p.name;
    EXPECT_LE(a.gradient, 1e-12) << p.name;
    EXPECT_LE(a.hessian, 1e-12) << p.name;
    EXPECT_EQ(law.evaluate(R, Psi, Order::value).pi, k.pi) << p.name;
    EXPECT_TRUE(law.evaluate(R, Psi, Order::gradient).gradient == k.gradient) << p.name;
    EXPECT_TRUE(law.evaluate(R, Psi, true).hessian == k.hessian) << p.name;
  }
}

TEST(LawKernels, OrderDefaultForwardsToTheBoolForm) {
  // A law that implements only evaluate(bool) answers every order through it.
  const potential::testing::SmoothTestLaw law;
  const SsipLaw& base = law;
  const Vec3 R(0.1, 0.2, -0.3), Psi(0.2, 0.1, 0.4);
  const LawValue full = law.evaluate(R, Psi, true);
  EXPECT_TRUE(base.evaluate(R, Psi, Order::hessian).hessian == full.hessian);
  EXPECT_TRUE(base.evaluate(R, Psi, Order::gradient).gradient == full.gradient);
  EXPECT_EQ(base.evaluate(R, Psi, Order::value).pi, full.pi);
}
