// Cost of one section-pair evaluation (value + gradient + Hessian in q = (R21, Psi21)):
// molecular quadrature law (eq. 23) per molecule-potential kind and quadrature order, the
// closed-form disk law, and the tabulated law against the quadrature law it replaces.
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "potential/disk_closed_form_law.hpp"
#include "potential/molecular_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/section_beam_law.hpp"
#include "potential/tabulated_law.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {
MoleculePotential potential_kind(int kind) {
  switch (kind) {
    case 0: return MoleculePotential::power(-1.0, 6);
    case 1: return MoleculePotential::lennard_jones(0.2, 0.3);
    case 2: return MoleculePotential::debye(1.0, 0.8);
    default: {
      std::vector<PotentialTerm> t(2);
      t[0].k = -1.0;
      t[0].m = 6;
      t[1].k = 1e-3;
      t[1].m = 12;
      return MoleculePotential(t, 0.05);
    }
  }
}
const char* kind_name(int kind) {
  static const char* names[] = {"vdw", "lennard_jones", "debye", "vdw+steric"};
  return names[kind];
}
const Vec3 kR(0.2, 1.3, 0.4), kPsi(0.3, -0.5, 1.1);
}  // namespace

// Ellipse (density gradient) vs rectangle, args: kind, order.
static void BM_MolecularLaw(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0)), order = static_cast<int>(state.range(1));
  section::CrossSection s1{section::ellipse(0.6, 0.3), {}}, s2{section::rectangle(1.0, 0.5), {}};
  s1.density.gradient = section::Vec2(0.4, 0.0);
  const MolecularLaw law(s1, s2, potential_kind(kind), order);
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(kR, kPsi, true));
  state.SetLabel(std::string(kind_name(kind)) + ", " + std::to_string(law.pair_count()) + " pairs");
}
BENCHMARK(BM_MolecularLaw)->ArgsProduct({{0, 1, 2, 3}, {2, 4, 8}});

static void BM_MolecularLawValueOnly(benchmark::State& state) {
  section::CrossSection s1{section::ellipse(0.6, 0.3), {}}, s2{section::rectangle(1.0, 0.5), {}};
  const MolecularLaw law(s1, s2, potential_kind(0), static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(kR, kPsi, false));
}
BENCHMARK(BM_MolecularLawValueOnly)->Arg(4)->Arg(8);

// Two disks: quadrature vs tabulated vs closed form, same configuration.
static void BM_DiskQuadrature(benchmark::State& state) {
  const section::CrossSection s1{section::circle(0.5), {}}, s2{section::circle(0.4), {}};
  const MolecularLaw law(s1, s2, potential_kind(0), static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(kR, kPsi, true));
  state.SetLabel(std::to_string(law.pair_count()) + " pairs");
}
BENCHMARK(BM_DiskQuadrature)->Arg(4)->Arg(6)->Arg(8);

static void BM_DiskTabulated(benchmark::State& state) {
  const section::CrossSection s1{section::circle(0.5), {}}, s2{section::circle(0.4), {}};
  TableOptions o;
  o.order = 6;
  o.n_d = 10;
  o.n_a = o.n_b = o.n_w = 6;  // evaluation cost does not depend on the grid size
  const TabulatedLaw law = TabulatedLaw::build(s1, s2, potential_kind(0), o);
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(kR, kPsi, true));
}
BENCHMARK(BM_DiskTabulated);

static void BM_DiskClosedFormLargeSeparation(benchmark::State& state) {
  const section::CrossSection s1{section::circle(0.5), {}}, s2{section::circle(0.4), {}};
  const auto law = DiskLargeSeparationLaw::from_sections(s1, s2, potential_kind(0), 2);
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(kR, kPsi, true));
}
BENCHMARK(BM_DiskClosedFormLargeSeparation);

// Issue 16.1: cost of the three order paths (value, value + gradient, value + gradient +
// Hessian) per law, through the SsipLaw interface as the interaction code calls it, and the
// previous code (second-order jets on every path: evaluate_reference) where there is one.
// Args: law (0 large separation, 1 small gap LJ regularized, 2 tabulated, 3 quadratic,
// 4 Lagrange), order (0 value, 1 gradient, 2 hessian, 3 reference value (bool false: jets),
// 4 reference hessian).
namespace {
const SsipLaw& order_law(int which) {
  static const section::CrossSection s1{section::circle(0.5), {}}, s2{section::circle(0.4), {}};
  static const DiskLargeSeparationLaw large =
      DiskLargeSeparationLaw::from_sections(s1, s2, potential_kind(0), 2);
  static const DiskSmallGapLaw small(
      DiskSmallGapLaw::power_terms(MoleculePotential::lennard_jones(0.2, 0.3)), 1.0, 0.5, 1.0,
      0.4, {GapRegularization::Kind::LinearForce, 0.02});
  static const TabulatedLaw table = [] {
    TableOptions o;
    o.order = 6;
    o.n_d = 10;
    o.n_a = o.n_b = o.n_w = 6;
    return TabulatedLaw::build(s1, s2, potential_kind(0), o);
  }();
  static const QuadraticLaw quadratic(2.0 * Mat3::Identity(), Mat3::Identity(), Vec3(0, 1, 0));
  static const LagrangeLaw lagrange(Vec3(0.3, -0.2, 1.0), Vec3(0.1, 0.4, -0.5));
  const SsipLaw* laws[] = {&large, &small, &table, &quadratic, &lagrange};
  return *laws[which];
}
const char* order_law_name(int which) {
  static const char* names[] = {"large_separation", "small_gap_lj_reg", "tabulated", "quadratic",
                                "lagrange"};
  return names[which];
}
LawValue reference_path(const SsipLaw& law, bool hessian) {
  if (auto* l = dynamic_cast<const DiskLargeSeparationLaw*>(&law))
    return l->evaluate_reference(kR, kPsi, hessian);
  if (auto* t = dynamic_cast<const TabulatedLaw*>(&law))
    return t->evaluate_reference(kR, kPsi, hessian);
  throw std::invalid_argument("no reference path for " + law.name());
}
}  // namespace

static void BM_LawOrder(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), order = static_cast<int>(state.range(1));
  const SsipLaw& law = order_law(which);
  static const char* orders[] = {"value", "gradient", "hessian", "reference_bool_false",
                                 "reference_hessian"};
  const Order o = order == 0 ? Order::value : order == 1 ? Order::gradient : Order::hessian;
  if (order <= 2)
    for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(kR, kPsi, o));
  else
    for (auto _ : state) benchmark::DoNotOptimize(reference_path(law, order == 4));
  state.SetLabel(std::string(order_law_name(which)) + ", " + orders[order]);
}
BENCHMARK(BM_LawOrder)->ArgsProduct({{0, 2}, {0, 1, 2, 3, 4}});  // laws with a reference
BENCHMARK(BM_LawOrder)->ArgsProduct({{1, 3, 4}, {0, 1, 2}});

// The section-beam law (not an SsipLaw): arg order as above (0..2). Before, the bool form false
// (now == order 1) was its cheapest path; there was no value-only path.
static void BM_SectionBeamOrder(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  static const SectionBeamLaw law(
      SectionBeamLaw::power_terms(MoleculePotential::lennard_jones(0.2, 0.3)), 1.0, 0.5, 1.0, 0.4,
      {GapRegularization::Kind::LinearForce, 0.02});
  const Vec3 c1(0.2, 0.0, 0.95), t1(0.6, 0.8, 0.0), p2(0, 0, 0), d2(1.0, 0.1, 0.05);
  const Order o = order == 0 ? Order::value : order == 1 ? Order::gradient : Order::hessian;
  for (auto _ : state) benchmark::DoNotOptimize(law.evaluate(c1, t1, p2, d2, o));
  static const char* orders[] = {"value", "gradient", "hessian"};
  state.SetLabel(orders[order]);
}
BENCHMARK(BM_SectionBeamOrder)->DenseRange(0, 2);
