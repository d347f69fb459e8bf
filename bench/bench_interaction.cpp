// Cost of one beam-pair evaluation of an SSIP (paper eqs. 23, 50-53): two 3-node elements
// (order 2) crossing at a centroid distance of 4 radii, moderately deformed, 5 x 5 Gauss
// points (one segment each), integrated by interaction::integrate_pairs exactly as the FE
// model does it, residual + consistent tangent and residual only, per law kind:
// molecular quadrature (eq. 23) at resolution 2 and 4, the closed-form disk laws
// (large_separation, small_gap with regularization), the tabulated law and the quadratic
// law (penalty, eq. 66, with a reference offset). The split benchmarks time the pieces of
// one residual + tangent evaluation separately: the 25 law evaluations alone, the 25
// section-pair evaluations (law + forces, moments and the 12 x 12 section tangent, eq. 53),
// the section kinematics of the 10 sample points, the scatter B^T r, B^T K B, and the spin
// stiffness (forward AD of the spin shape functions, once per sample point).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>

#include "beam/reference_curve.hpp"
#include "beam/simo_reissner_element.hpp"
#include "interaction/element_pair.hpp"
#include "interaction/section_pair_assembly.hpp"
#include "potential/disk_closed_form_law.hpp"
#include "potential/molecular_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/section_pair.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

using namespace sectio;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

namespace {

constexpr double kRadius = 0.1;

section::SectionStiffness stiffness() {
  section::SectionStiffness k;
  k.EA = 10, k.GA2 = 4, k.GA3 = 4, k.GIT = 2, k.EI2 = 1.5, k.EI3 = 1.5;
  return k;
}

// Element a along x, element b along y crossing above it at height 4 R, both deformed.
struct Pair {
  std::vector<beam::SimoReissnerElement> elements;
  std::vector<interaction::ElementView> views;
  std::vector<interaction::SamplePoint> pa, pb;
  std::vector<interaction::PairTerm> terms;
  Pair(bool offset) {
    std::mt19937 g(3);
    std::uniform_real_distribution<double> u(-1, 1);
    auto rnd = [&](double s) { return Vec3(s * u(g), s * u(g), s * u(g)); };
    auto la = beam::make_line(Vec3(-0.5, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0, 1));
    auto lb = beam::make_line(Vec3(0, -0.5, 4 * kRadius), Vec3(0, 0.5, 4 * kRadius), Vec3(0, 0, 1));
    for (auto* c : {la.get(), lb.get()}) {
      const beam::BeamMesh m = beam::mesh_curve(*c, 1, 2);
      elements.emplace_back(m.X, m.Lambda, stiffness());
      interaction::ElementView v;
      for (std::size_t k = 0; k < m.X.size(); ++k) {
        v.x.push_back(m.X[k] + rnd(0.2 * kRadius));
        v.R.push_back(so3::exp<double>(rnd(0.3)) * m.Lambda[k]);
      }
      views.push_back(v);
    }
    views[0].element = &elements[0];
    views[1].element = &elements[1];
    pa = interaction::element_rule(elements[0], 5, 1, 0.0);
    pb = interaction::element_rule(elements[1], 5, 1, 0.0);
    for (std::size_t i = 0; i < pa.size(); ++i)
      for (std::size_t j = 0; j < pb.size(); ++j) {
        interaction::PairTerm t{int(i), int(j), pa[i].weight * pb[j].weight};
        if (offset) {  // reference pose of the pair (section 5.1), as a coupling has it
          Vec3 Xa, Xb;
          Mat3 La, Lb;
          elements[0].reference_section(pa[i].xi, Xa, La);
          elements[1].reference_section(pb[j].xi, Xb, Lb);
          t.offset = true;
          t.R0 = La.transpose() * (Xb - Xa);
          t.Psi0 = so3::log<double>(Mat3(La.transpose() * Lb));
        }
        terms.push_back(t);
      }
  }
  void kinematics(std::vector<beam::SectionKinematics>& ka,
                  std::vector<beam::SectionKinematics>& kb) const {
    ka.clear();
    kb.clear();
    for (const auto& p : pa) ka.push_back(elements[0].section(views[0].x, views[0].R, p.xi));
    for (const auto& p : pb) kb.push_back(elements[1].section(views[1].x, views[1].R, p.xi));
  }
};

const potential::MoleculePotential kVdw = potential::MoleculePotential::power(-1.0, 6.0);
const section::CrossSection kDisk{section::circle(kRadius), {}};

// Law kinds by index (benchmark argument).
enum LawKind { Molecular2, Molecular4, LargeSeparation, SmallGap, Tabulated, Quadratic, kKinds };
const char* kLawNames[] = {"molecular_res2", "molecular_res4", "large_separation",
                           "small_gap",      "tabulated",      "quadratic_penalty"};

std::shared_ptr<const potential::SsipLaw> make_law(int kind) {
  using namespace potential;
  static std::shared_ptr<const SsipLaw> cache[kKinds];
  if (cache[kind]) return cache[kind];
  switch (kind) {
    case Molecular2:
      cache[kind] = std::make_shared<MolecularLaw>(kDisk, kDisk, kVdw, 2);
      break;
    case Molecular4:
      cache[kind] = std::make_shared<MolecularLaw>(kDisk, kDisk, kVdw, 4);
      break;
    case LargeSeparation:
      cache[kind] = std::make_shared<DiskLargeSeparationLaw>(
          DiskLargeSeparationLaw::from_sections(kDisk, kDisk, kVdw, 2));
      break;
    case SmallGap: {
      GapRegularization reg;
      reg.kind = GapRegularization::Kind::LinearForce;
      reg.g_reg = 0.1 * kRadius;
      cache[kind] = std::make_shared<DiskSmallGapVdwLaw>(-1.0, 1.0, kRadius, 1.0, kRadius, reg);
      break;
    }
    case Tabulated: {
      // A small table (built once, ~1 s): evaluation cost does not depend on the grid size.
      TableOptions o;
      o.order = 6;
      o.n_d = 10;
      o.n_a = o.n_b = o.n_w = 6;
      o.d_min = 2.0 * kRadius;
      o.d_max = 16.0 * kRadius;
      cache[kind] = std::make_shared<TabulatedLaw>(TabulatedLaw::build(kDisk, kDisk, kVdw, o));
      break;
    }
    default:
      cache[kind] = std::make_shared<PenaltyLaw>(1e3, 10.0);
      break;
  }
  return cache[kind];
}

void element_pair(benchmark::State& state, bool tangent, bool reference = false) {
  const int kind = int(state.range(0));
  const Pair pair(kind == Quadratic);
  const auto law = make_law(kind);
  std::vector<beam::SectionKinematics> ka, kb;
  interaction::LocalSystem out;
  for (auto _ : state) {
    // Everything one element pair costs in the model: kinematics, 25 section pairs,
    // scatter and (with the tangent) the spin stiffness.
    pair.kinematics(ka, kb);
    out.resize(36, tangent);
    out.energy = 0;
    if (reference)
      interaction::integrate_pairs_reference(*law, pair.views[0], ka, pair.views[1], kb,
                                             pair.terms, INFINITY, tangent, out);
    else
      interaction::integrate_pairs(*law, pair.views[0], ka, pair.views[1], kb, pair.terms,
                                   INFINITY, tangent, out);
    benchmark::DoNotOptimize(out.residual.data());
  }
  state.SetLabel(kLawNames[kind]);
}

}  // namespace

static void BM_ElementPairResidualTangent(benchmark::State& state) { element_pair(state, true); }
BENCHMARK(BM_ElementPairResidualTangent)->DenseRange(0, kKinds - 1)->Unit(benchmark::kMicrosecond);

static void BM_ElementPairResidual(benchmark::State& state) { element_pair(state, false); }
BENCHMARK(BM_ElementPairResidual)->DenseRange(0, kKinds - 1)->Unit(benchmark::kMicrosecond);

// The same with the scatter per section pair of before issue 16.3 (dense B per pair).
static void BM_ElementPairResidualTangentReference(benchmark::State& state) {
  element_pair(state, true, true);
}
BENCHMARK(BM_ElementPairResidualTangentReference)
    ->DenseRange(0, kKinds - 1)
    ->Unit(benchmark::kMicrosecond);

static void BM_ElementPairResidualReference(benchmark::State& state) {
  element_pair(state, false, true);
}
BENCHMARK(BM_ElementPairResidualReference)
    ->DenseRange(0, kKinds - 1)
    ->Unit(benchmark::kMicrosecond);

// --- cost split of one residual + tangent evaluation ---------------------------------------

// The 25 law evaluations (value, gradient, Hessian) at the pair's relative coordinates.
static void BM_SplitLawOnly(benchmark::State& state) {
  const int kind = int(state.range(0));
  const Pair pair(kind == Quadratic);
  const auto law = make_law(kind);
  std::vector<beam::SectionKinematics> ka, kb;
  pair.kinematics(ka, kb);
  std::vector<std::pair<Vec3, Vec3>> q;
  for (const auto& t : pair.terms) {
    const auto rc = potential::relative_coordinates(ka[t.i].position, ka[t.i].triad,
                                                    kb[t.j].position, kb[t.j].triad);
    q.emplace_back(rc.R21 - t.R0, rc.Psi21 - t.Psi0);
  }
  for (auto _ : state)
    for (const auto& [R, P] : q) benchmark::DoNotOptimize(law->evaluate(R, P, true));
  state.SetLabel(kLawNames[kind]);
}
BENCHMARK(BM_SplitLawOnly)->DenseRange(0, kKinds - 1)->Unit(benchmark::kMicrosecond);

// The 25 section-pair evaluations: law + relative coordinates, forces, moments and the
// 12 x 12 section tangent (eq. 53 and its linearization).
static void BM_SplitSectionPairs(benchmark::State& state) {
  const int kind = int(state.range(0));
  const Pair pair(kind == Quadratic);
  const auto law = make_law(kind);
  std::vector<beam::SectionKinematics> ka, kb;
  pair.kinematics(ka, kb);
  for (auto _ : state)
    for (const auto& t : pair.terms) {
      const auto r = t.offset ? potential::evaluate_pair(interaction::OffsetLaw(*law, t.R0, t.Psi0),
                                                         ka[t.i].position, ka[t.i].triad,
                                                         kb[t.j].position, kb[t.j].triad, true)
                              : potential::evaluate_pair(*law, ka[t.i].position, ka[t.i].triad,
                                                         kb[t.j].position, kb[t.j].triad, true);
      benchmark::DoNotOptimize(r.tangent.data());
    }
  state.SetLabel(kLawNames[kind]);
}
BENCHMARK(BM_SplitSectionPairs)->DenseRange(0, kKinds - 1)->Unit(benchmark::kMicrosecond);

// Section kinematics (centroid, triad, N, spin shape functions) at the 5 + 5 sample points.
static void BM_SplitKinematics(benchmark::State& state) {
  const Pair pair(false);
  std::vector<beam::SectionKinematics> ka, kb;
  for (auto _ : state) {
    pair.kinematics(ka, kb);
    benchmark::DoNotOptimize(ka.data());
  }
}
BENCHMARK(BM_SplitKinematics)->Unit(benchmark::kMicrosecond);

// Scatter of 25 section pairs: w B^T r_s and w B^T K_s B into the 36 x 36 element-pair system.
// Argument 0: per sample point (SampleScatter, as integrate_pairs does it); 1: per pair with
// the block-structured scatter_pair; 2: per pair with the dense reference (before 16.3).
static void BM_SplitScatter(benchmark::State& state) {
  const int variant = int(state.range(0));
  const Pair pair(false);
  std::vector<beam::SectionKinematics> ka, kb;
  pair.kinematics(ka, kb);
  const auto law = make_law(LargeSeparation);
  const auto r = potential::evaluate_pair(*law, ka[0].position, ka[0].triad, kb[0].position,
                                          kb[0].triad, true);
  interaction::LocalSystem out;
  interaction::SampleScatter scatter;
  for (auto _ : state) {
    out.resize(36, true);
    if (variant == 0) {
      scatter.begin(ka, kb, true);
      for (const auto& t : pair.terms) scatter.add(t.i, t.j, r.residual, &r.tangent, t.weight);
      scatter.finish(0, 18, out);
    } else {
      for (const auto& t : pair.terms)
        (variant == 1 ? interaction::scatter_pair : interaction::scatter_pair_reference)(
            &ka[t.i], 0, &kb[t.j], 18, r.residual, &r.tangent, t.weight, out);
    }
    benchmark::DoNotOptimize(out.tangent.data());
  }
  static const char* names[] = {"per_sample_point", "per_pair_blocks", "per_pair_dense_reference"};
  state.SetLabel(names[variant]);
}
BENCHMARK(BM_SplitScatter)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// Spin stiffness (variation of the spin shape functions under the summed moment, forward
// AD), once per sample point: 5 + 5 calls.
static void BM_SplitSpinStiffness(benchmark::State& state) {
  const Pair pair(false);
  const Vec3 m(0.3, -0.2, 0.5);
  for (auto _ : state) {
    for (int e = 0; e < 2; ++e)
      for (const auto& p : e == 0 ? pair.pa : pair.pb)
        benchmark::DoNotOptimize(
            pair.elements[e].spin_stiffness(pair.views[e].x, pair.views[e].R, p.xi, m).data());
  }
}
BENCHMARK(BM_SplitSpinStiffness)->Unit(benchmark::kMicrosecond);
