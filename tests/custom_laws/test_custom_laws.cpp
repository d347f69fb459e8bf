// Laws of one's own (issue 19.5): Phi(x) as a formula (potential/formula_potential) and as a
// spline through samples (potential/sampled_potential), as terms of MoleculePotential.
//  - the formula reproduces the built-in terms to 1e-13 (Phi, Phi', Phi''), also regularized;
//  - its jets are exact: central differences of a formula with every function;
//  - the molecular SSIP of a formula law and of a spline law: gradient and Hessian against
//    central differences (potential/law_checks), the pair tangent too;
//  - the formula law gives the built-in law's SSIP (uniform, graded, tabulated);
//  - the spline converges at O(h^4) (error ratio 16 when the spacing halves);
//  - a whole model with a formula law gives the built-in law's result;
//  - bad input: FILE:LINE:COL, the key path and a caret under the bad character.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "app/run_command.hpp"
#include "app/section_command.hpp"
#include "io/model_reader.hpp"
#include "potential/custom_potential.hpp"
#include "potential/formula_potential.hpp"
#include "potential/graded_molecular_law.hpp"
#include "potential/law_checks.hpp"
#include "potential/molecular_law.hpp"
#include "potential/molecule_potential.hpp"
#include "potential/sampled_potential.hpp"
#include "potential/tabulated_law.hpp"

using namespace sectio;
using namespace sectio::potential;
namespace fs = std::filesystem;

namespace {

PotentialTerm formula_term(const std::string& text, std::map<std::string, double> p) {
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Formula;
  t.custom = std::make_shared<FormulaPotential>(text, std::move(p));
  return t;
}
MoleculePotential formula_law(const std::string& text, std::map<std::string, double> p,
                              double x_reg = 0) {
  return MoleculePotential({formula_term(text, std::move(p))}, x_reg);
}
PotentialTerm spline_term(const std::function<double(double)>& f, double x0, double x1, int n) {
  std::vector<double> x, y;
  for (int i = 0; i < n; ++i) {
    x.push_back(x0 + (x1 - x0) * i / (n - 1));
    y.push_back(f(x.back()));
  }
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Table;
  t.custom = std::make_shared<SampledPotential>(x, y);
  return t;
}

// |a - b| <= tol * scale, per component
void expect_same(const PhiValue& a, const PhiValue& b, const PhiValue& scale, double tol,
                 const std::string& what) {
  EXPECT_LE(std::abs(a.phi - b.phi), tol * std::abs(scale.phi)) << what << " phi";
  EXPECT_LE(std::abs(a.d1 - b.d1), tol * std::abs(scale.d1)) << what << " d1";
  EXPECT_LE(std::abs(a.d2 - b.d2), tol * std::abs(scale.d2)) << what << " d2";
  EXPECT_LE(std::abs(a.g - b.g), tol * std::abs(scale.g)) << what << " g";
  EXPECT_LE(std::abs(a.h - b.h), 1e3 * tol * (std::abs(scale.h) + std::abs(scale.g)))
      << what << " h";
}

section::CrossSection circle(double r, double rho = 1.0) {
  section::CrossSection s{section::circle(r), {}};
  s.density.value = rho;
  return s;
}
section::CrossSection ellipse() {
  section::CrossSection s{section::ellipse(0.5, 0.3), {}};
  s.density.value = 1.2;
  s.density.gradient = section::Vec2(0.3, -0.2);
  return s;
}

}  // namespace

// ---- the formula against the built-in terms ------------------------------------------------

TEST(FormulaLaw, ReproducesTheBuiltInTermsTo1e13) {
  const double eps = 0.7, sigma = 0.3, k = 2.5, lambda = 0.4;
  struct Case {
    std::string name;
    MoleculePotential builtin, formula, scale;  // scale: the parts in absolute value
  };
  std::vector<PotentialTerm> lj_parts(2);
  lj_parts[0].k = 4 * eps * std::pow(sigma, 12);
  lj_parts[0].m = 12;
  lj_parts[1].k = 4 * eps * std::pow(sigma, 6);
  lj_parts[1].m = 6;
  std::vector<Case> cases = {
      {"lennard_jones", MoleculePotential::lennard_jones(eps, sigma),
       formula_law("4*eps*((sigma/x)^12 - (sigma/x)^6)", {{"eps", eps}, {"sigma", sigma}}),
       MoleculePotential(lj_parts)},
      {"vdW power", MoleculePotential::power(-k, 6), formula_law("-C/x^6", {{"C", k}}),
       MoleculePotential::power(k, 6)},
      {"steric", MoleculePotential::steric_power(k), formula_law("k*x^-12", {{"k", k}}),
       MoleculePotential::power(k, 12)},
      {"coulomb", MoleculePotential::coulomb(k), formula_law("k/x", {{"k", k}}),
       MoleculePotential::power(k, 1)},
      {"debye", MoleculePotential::debye(k, lambda),
       formula_law("k*exp(-x/lambda)/x", {{"k", k}, {"lambda", lambda}}),
       MoleculePotential::debye(k, lambda)},
      {"soft_exponential", MoleculePotential::soft_exponential(k, lambda),
       formula_law("k*exp(-x/l)", {{"k", k}, {"l", lambda}}),
       MoleculePotential::soft_exponential(k, lambda)}};
  int points = 0;
  for (const Case& c : cases) {
    for (double x = 0.2; x < 6.0; x *= 1.07, ++points) {
      PhiValue s = c.scale.evaluate(x);
      s.d1 = std::abs(s.d1), s.g = std::abs(s.g);
      expect_same(c.formula.evaluate(x), c.builtin.evaluate(x), s, 1e-13, c.name);
    }
  }
  EXPECT_GT(points, 200);
  // (sigma/x) is one shared subexpression, the powers are multiplications: 5 operations
  const auto& f = static_cast<const FormulaPotential&>(*cases[0].formula.terms()[0].custom);
  EXPECT_EQ(f.operation_count(), 5u);
}

TEST(FormulaLaw, RegularizedAndSummedLikeTheBuiltInLaw) {
  // the formula as one term of a sum with a built-in term, regularized below x_reg
  PotentialTerm steric;
  steric.k = 1e-4;
  steric.m = 12;
  PotentialTerm vdw = steric;
  vdw.k = -1.0;
  vdw.m = 6;
  const MoleculePotential builtin({vdw, steric}, 0.15);
  const MoleculePotential mixed({formula_term("-1/x^6", {}), steric}, 0.15);
  for (double x : {0.0, 1e-8, 0.05, 0.1499, 0.15, 0.2, 0.7, 3.0}) {
    const PhiValue b = builtin.evaluate(x);
    PhiValue s = b;
    s.phi = std::abs(b.phi) + 1e-300, s.d1 = std::abs(b.d1) + 1e-300,
    s.d2 = std::abs(b.d2) + 1e-300, s.g = std::abs(b.g) + 1e-300, s.h = std::abs(b.h);
    expect_same(mixed.evaluate(x), b, s, 1e-13, "x = " + std::to_string(x));
  }
}

TEST(FormulaLaw, JetsMatchCentralDifferences) {
  // every function and operator once
  const MoleculePotential p = formula_law(
      "a*exp(-x)*sin(2*x) + cos(x)^2/x - log(1+x)*sqrt(x) + tanh(x - 1) + sinh(x/3)/cosh(x/4)"
      " + erf(x) - erfc(x/2) + pow(x, 2.5) + 2^x - x**1.5/(x^2 + b) + pi*(-x)^3",
      {{"a", 1.3}, {"b", 0.5}});
  for (double x : {0.3, 0.8, 1.7, 3.1}) {
    const double h = 1e-5 * x;
    const PhiValue v = p.evaluate(x), vp = p.evaluate(x + h), vm = p.evaluate(x - h);
    EXPECT_NEAR(v.d1, (vp.phi - vm.phi) / (2 * h), 1e-8 * (std::abs(v.d1) + std::abs(v.phi))) << x;
    EXPECT_NEAR(v.d2, (vp.d1 - vm.d1) / (2 * h), 1e-8 * (std::abs(v.d2) + std::abs(v.d1))) << x;
    // second differences of Phi itself
    EXPECT_NEAR(v.d2, (vp.phi - 2 * v.phi + vm.phi) / (h * h),
                1e-3 * (std::abs(v.d2) + std::abs(v.phi)))
        << x;
  }
  // the value itself, against the same expression in C++
  const double x = 1.1;
  const double ref = 1.3 * std::exp(-x) * std::sin(2 * x) + std::pow(std::cos(x), 2) / x -
                     std::log(1 + x) * std::sqrt(x) + std::tanh(x - 1) +
                     std::sinh(x / 3) / std::cosh(x / 4) + std::erf(x) - std::erfc(x / 2) +
                     std::pow(x, 2.5) + std::pow(2.0, x) - std::pow(x, 1.5) / (x * x + 0.5) +
                     M_PI * std::pow(-x, 3);
  EXPECT_NEAR(p.evaluate(x).phi, ref, 1e-13 * std::abs(ref));
}

// ---- the SSIP of a custom law -----------------------------------------------------------------

TEST(CustomLaws, MolecularSsipGradientAndHessianMatchCentralDifferences) {
  const MoleculePotential formula =
      formula_law("-C/x^6 + D*exp(-x/l)/x", {{"C", 1.0}, {"D", 0.5}, {"l", 0.4}}, 0.05);
  const auto debye = [](double x) { return -1.0 / std::pow(x, 6) + 0.5 * std::exp(-x / 0.4) / x; };
  const MoleculePotential spline({spline_term(debye, 0.1, 12.0, 400)}, 0.1);
  PotentialTerm smoothed = spline_term(debye, 0.1, 12.0, 400);
  {
    const auto& sp = static_cast<const SampledPotential&>(*smoothed.custom);
    smoothed.custom = std::make_shared<SampledPotential>(sp.x(), sp.phi(), 1e-6);
  }
  const MoleculePotential smoothing({smoothed}, 0.1);
  const section::CrossSection s1 = ellipse(), s2 = circle(0.3, 0.8);
  DeterministicRandom rng(19);
  for (const MoleculePotential* phi : {&formula, &spline, &smoothing}) {
    const MolecularLaw law(s1, s2, *phi, 3);
    for (int trial = 0; trial < 3; ++trial) {
      const Vec3 R = Vec3(1.2, 0.3, -0.4) + 0.2 * rng.vector_in_ball(1.0);
      const Vec3 Psi = rng.vector_in_ball(0.8);
      const Comparison g = check_law_gradient(law, R, Psi);
      const Comparison H = check_law_hessian(law, R, Psi);
      EXPECT_LT(g.relative_error, 1e-7) << phi->describe();
      EXPECT_LT(H.relative_error, 1e-6) << phi->describe();
      EXPECT_LT(law_hessian_asymmetry(law, R, Psi), 1e-12);
    }
    PairConfiguration cfg = random_pair_configuration(rng, 1.5, 1.0);
    cfg.r2 = cfg.r1 + Vec3(0.2, 1.1, 0.3);
    EXPECT_LT(check_pair_tangent(law, cfg).relative_error, 1e-6) << phi->describe();
  }
}

TEST(CustomLaws, FormulaSsipEqualsTheBuiltInSsip) {
  const MoleculePotential builtin = MoleculePotential::lennard_jones(0.4, 0.2, 0.1);
  const MoleculePotential formula =
      formula_law("4*e*((s/x)^12 - (s/x)^6)", {{"e", 0.4}, {"s", 0.2}}, 0.1);
  const section::CrossSection s1 = ellipse(), s2 = circle(0.25);
  const Vec3 R(0.5, 0.45, 0.1), Psi(0.2, -0.3, 0.4);
  auto same = [&](const SsipLaw& a, const SsipLaw& b, double tol, const std::string& what) {
    const LawValue va = a.evaluate(R, Psi, true), vb = b.evaluate(R, Psi, true);
    EXPECT_NEAR(va.pi, vb.pi, tol * std::abs(vb.pi)) << what;
    EXPECT_LE((va.gradient - vb.gradient).norm(), tol * vb.gradient.norm()) << what;
    EXPECT_LE((va.hessian - vb.hessian).norm(), tol * vb.hessian.norm()) << what;
  };
  same(MolecularLaw(s1, s2, formula, 4), MolecularLaw(s1, s2, builtin, 4), 1e-12, "uniform");
  GradedQuadratureOptions go;
  go.tolerance = 1e-4;
  same(GradedMolecularLaw(s1, s2, formula, go), GradedMolecularLaw(s1, s2, builtin, go), 1e-12,
       "graded");
  // a precomputed SSIP table (sectio section --table, ssip: {type: table}) of each law
  TableOptions to;
  to.n_d = 5, to.n_a = 4, to.n_b = 4, to.n_w = 4, to.order = 3;
  const TabulatedLaw tf = TabulatedLaw::build(circle(0.3), circle(0.2), formula, to);
  const TabulatedLaw tb = TabulatedLaw::build(circle(0.3), circle(0.2), builtin, to);
  const Vec3 Rt(0.2, 0.75, 0.1);
  EXPECT_NEAR(tf.evaluate(Rt, Psi, false).pi, tb.evaluate(Rt, Psi, false).pi,
              1e-12 * std::abs(tb.evaluate(Rt, Psi, false).pi));
}

// ---- the spline --------------------------------------------------------------------------------

TEST(SplineLaw, ConvergesAtFourthOrderToTheLawItSamples) {
  // max |spline - law| over the whole sampled range (ends included) for n samples, n = n0,
  // 2 n0 - 1, 4 n0 - 3 (the spacing halved twice): the ratios of Phi, Phi', Phi''
  const auto ratios = [](const MoleculePotential& exact, double a, double b, int n0) {
    const auto f = [&](double x) { return exact.raw(x).phi; };
    std::vector<std::array<double, 3>> e;
    for (int n : {n0, 2 * n0 - 1, 4 * n0 - 3}) {
      const MoleculePotential s({spline_term(f, a, b, n)}, a);
      std::array<double, 3> m = {0, 0, 0};
      for (double x = a; x <= b; x += 0.000913) {
        const PhiValue p = s.evaluate(x), q = exact.evaluate(x);
        m = {std::max(m[0], std::abs(p.phi - q.phi)), std::max(m[1], std::abs(p.d1 - q.d1)),
             std::max(m[2], std::abs(p.d2 - q.d2))};
      }
      e.push_back(m);
    }
    std::vector<std::array<double, 3>> r;
    for (int i = 0; i < 2; ++i) {
      r.push_back({e[i][0] / e[i + 1][0], e[i][1] / e[i + 1][1], e[i][2] / e[i + 1][2]});
      std::printf(
          "%s: spacing %.4g -> half: error ratios Phi %.2f, Phi' %.2f, Phi'' %.2f "
          "(max errors then %.3g %.3g %.3g)\n",
          exact.describe().c_str(), (b - a) / ((n0 - 1) << i), r[i][0], r[i][1], r[i][2],
          e[i + 1][0], e[i + 1][1], e[i + 1][2]);
    }
    return r;
  };
  // soft_exponential exp(-x) on [0.5, 10.5] (decayed to 7e-5 of its largest sample)
  const auto se = ratios(MoleculePotential::soft_exponential(1.0, 1.0), 0.5, 10.5, 81);
  for (const auto& r : se) {
    EXPECT_GT(r[0], 13.5);  // O(h^4): 16
    EXPECT_LT(r[0], 17.0);
    EXPECT_GT(r[1], 7.0);  // O(h^3): 8
    EXPECT_LT(r[1], 8.5);
    EXPECT_GT(r[2], 3.6);  // O(h^2): 4
    EXPECT_LT(r[2], 4.3);
  }
  EXPECT_GT(se[1][0], se[0][0]);  // towards 16 from below
  EXPECT_GT(se[1][0], 15.0);
  // Debye-Hueckel exp(-x)/x on [1, 9]: its derivatives grow as n!/x^(n+1) at x = 1, the
  // ratio reaches 16 more slowly (the largest error is in the first interval)
  const auto de = ratios(MoleculePotential::debye(1.0, 1.0), 1.0, 9.0, 161);
  EXPECT_GT(de[0][0], 12.0);
  EXPECT_GT(de[1][0], 13.5);
  EXPECT_LT(de[1][0], 17.0);
  EXPECT_GT(de[1][0], de[0][0]);
  // Noisy samples (+-1e-3 on exp(-x), 201 on [0.5, 10.5]): the smoothing spline's Phi' is
  // closer to the law's than the interpolating spline's
  {
    std::vector<double> x, y;
    unsigned state = 1;
    for (int i = 0; i < 201; ++i) {
      x.push_back(0.5 + 10.0 * i / 200);
      state = state * 1103515245u + 12345u;
      y.push_back(std::exp(-x.back()) + ((state >> 8) % 1000 / 1000.0 - 0.5) * 2e-3);
    }
    const auto slope_error = [&](double smoothing) {
      const SampledPotential sp(x, y, smoothing);
      double m = 0, p, d1, d2;
      for (double t = 0.5; t <= 10.5; t += 0.001) {
        sp.evaluate(t, p, d1, d2);
        m = std::max(m, std::abs(d1 + std::exp(-t)));
      }
      return m;
    };
    const double interpolating = slope_error(0), smoothed = slope_error(1e-4);
    std::printf("noisy samples: max |Phi' error| interpolating %.3g, smoothing 1e-4 %.3g\n",
                interpolating, smoothed);
    EXPECT_LT(smoothed, 0.6 * interpolating);
    EXPECT_THROW(SampledPotential(x, y, -1.0), SampleError);
  }
  // C2 at a sample, and the samples are interpolated
  const SampledPotential sp({0.5, 0.7, 1.0, 1.2, 1.6, 2.0}, {3.0, 1.0, -0.5, -0.3, -0.05, 0.0});
  double p0, a1, a2, p1, b1, b2;
  sp.evaluate(1.0 - 1e-12, p0, a1, a2);
  sp.evaluate(1.0, p1, b1, b2);
  EXPECT_NEAR(p1, -0.5, 1e-15);
  EXPECT_NEAR(a1, b1, 1e-9);
  EXPECT_NEAR(a2, b2, 1e-9);
  // beyond the last sample: 0
  sp.evaluate(2.0 + 1e-9, p0, a1, a2);
  EXPECT_EQ(p0, 0.0);
  EXPECT_EQ(a1, 0.0);
  EXPECT_EQ(a2, 0.0);
  // below the first sample only through the regularization
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Table;
  t.custom = std::make_shared<SampledPotential>(sp);
  EXPECT_THROW(MoleculePotential({t}, 0.0), std::invalid_argument);
  EXPECT_THROW(MoleculePotential({t}, 0.4), std::invalid_argument);
  EXPECT_NO_THROW(MoleculePotential({t}, 0.5));
  // refused samples
  EXPECT_THROW(SampledPotential({1, 2, 3}, {1, 0, 0}), SampleError);
  EXPECT_THROW(SampledPotential({1, 2, 2, 3}, {1, 0.5, 0, 0}), SampleError);
  EXPECT_THROW(SampledPotential({1, 2, 3, 4}, {1, 0.5, 0.2, 0.1}), SampleError);  // no decay
}

// ---- a whole model -------------------------------------------------------------------------

TEST(CustomLaws, WholeModelWithAFormulaLawGivesTheBuiltInResult) {
  // examples/crossed_fibers_debye/circle.yaml: Debye repulsion between crossed fibres, the
  // built-in law and the same law as a formula through --set
  const std::string file =
      std::string(SECTIO_SOURCE_DIR) + "/examples/crossed_fibers_debye/circle.yaml";
  const auto solve = [&](const std::vector<std::string>& overrides) {
    const model::ModelDefinition def = io::read_model_file(file, overrides);
    std::ostringstream log;
    app::RunOutcome o = app::run_model_definition(def, "", log, nullptr);
    EXPECT_EQ(o.status, app::kConverged) << o.error;
    return o;
  };
  const app::RunOutcome a = solve({});
  const app::RunOutcome b =
      solve({"interactions[0].potential={type: formula, formula: \"k*exp(-x/lambda)/x\", "
             "parameters: {k: 8000, lambda: 0.1}}"});
  ASSERT_EQ(a.result.final_state.size(), b.result.final_state.size());
  double moved = 0, diff = 0;
  for (std::size_t i = 0; i < a.result.final_state.size(); ++i)
    for (std::size_t j = 0; j < a.result.final_state[i].x.size(); ++j) {
      const auto& A = a.result.final_state[i];
      const auto& B = b.result.final_state[i];
      moved = std::max(moved, (A.x[j] - A.X[j]).norm());
      diff = std::max(diff, (A.x[j] - B.x[j]).norm());
    }
  std::printf("largest displacement %.6g, largest difference formula - built-in %.3g\n", moved,
              diff);
  EXPECT_GT(moved, 1e-3);  // the fibres do move apart
  EXPECT_LT(diff, 1e-10 * moved);
  ASSERT_EQ(a.result.interactions.size(), 1u);
  EXPECT_NEAR(b.result.interactions[0].energy, a.result.interactions[0].energy,
              1e-10 * std::abs(a.result.interactions[0].energy));
}
