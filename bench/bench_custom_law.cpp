// Issue 19.5: cost of a law of one's own against the built-in law it reproduces.
//  - per molecule pair: Phi from x^2, the gradient g X and the Hessian g I + h X X^T, over
//    1024 pair vectors at distances 0.9 sigma .. 3 sigma (Lennard-Jones), resp. 0.2 .. 3
//    (Debye, and its spline through 400 samples);
//  - per section pair: the molecular SSIP (eq. 23, value + gradient + Hessian) of two circles.
// BENCHMARKS.md "Laws of one's own" has the command and the ratios (medians of repetitions).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "potential/formula_potential.hpp"
#include "potential/molecular_law.hpp"
#include "potential/molecule_potential.hpp"
#include "potential/sampled_potential.hpp"

using namespace sectio;
using namespace sectio::potential;

namespace {

constexpr double kEps = 0.2, kSigma = 0.3, kDebyeK = 1.0, kDebyeL = 0.8;

MoleculePotential law(int kind) {
  PotentialTerm t;
  switch (kind) {
    case 0:
      return MoleculePotential::lennard_jones(kEps, kSigma, 0.1);
    case 1:
      t.kind = PotentialTerm::Kind::Formula;
      t.custom = std::make_shared<FormulaPotential>(
          "4*eps*((sigma/x)^12 - (sigma/x)^6)",
          std::map<std::string, double>{{"eps", kEps}, {"sigma", kSigma}});
      return MoleculePotential({t}, 0.1);
    case 2:
      return MoleculePotential::debye(kDebyeK, kDebyeL, 0.1);
    default: {
      const MoleculePotential d = MoleculePotential::debye(kDebyeK, kDebyeL);
      std::vector<double> x, y;
      for (int i = 0; i < 400; ++i) {
        x.push_back(0.1 + (40.0 - 0.1) * i / 399.0);
        y.push_back(d.raw(x.back()).phi);
      }
      t.kind = PotentialTerm::Kind::Table;
      t.custom = std::make_shared<SampledPotential>(x, y);
      return MoleculePotential({t}, 0.1);
    }
  }
}
const char* kNames[] = {"lennard_jones built-in", "lennard_jones formula", "debye built-in",
                        "debye spline (400 samples)"};

}  // namespace

// args: law kind (0 LJ built-in, 1 LJ formula, 2 Debye built-in, 3 Debye spline)
static void BM_MoleculePair(benchmark::State& state) {
  const int kind = int(state.range(0));
  const MoleculePotential phi = law(kind);
  std::vector<Vec3> X(1024);
  const double lo = kind < 2 ? 0.9 * kSigma : 0.2, hi = kind < 2 ? 3 * kSigma : 3.0;
  for (std::size_t i = 0; i < X.size(); ++i) {
    const double r = lo + (hi - lo) * double(i) / double(X.size()), a = 0.37 * double(i);
    X[i] = r * Vec3(std::cos(a) * std::sin(1.3 * a), std::sin(a) * std::sin(1.3 * a),
                    std::cos(1.3 * a));
  }
  for (auto _ : state) {
    Vec3 grad = Vec3::Zero();
    Mat3 H = Mat3::Zero();
    double e = 0;
    for (const Vec3& x : X) {
      const PhiValue v = phi.evaluate_squared(x.squaredNorm());
      e += v.phi;
      grad += v.g * x;
      H += v.h * x * x.transpose();
      H.diagonal().array() += v.g;
    }
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(grad);
    benchmark::DoNotOptimize(H);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(X.size()));
  state.SetLabel(kNames[kind]);
}
BENCHMARK(BM_MoleculePair)->DenseRange(0, 3);

// The molecular SSIP of two circles (radius 0.5 and 0.4, order 4) at R21 = (0.2, 1.3, 0.4).
static void BM_MolecularSsip(benchmark::State& state) {
  const int kind = int(state.range(0));
  const section::CrossSection s1{section::circle(0.5), {}}, s2{section::circle(0.4), {}};
  const MolecularLaw ssip(s1, s2, law(kind), 4);
  const Vec3 R(0.2, 1.3, 0.4), Psi(0.3, -0.5, 1.1);
  for (auto _ : state) benchmark::DoNotOptimize(ssip.evaluate(R, Psi, true));
  state.SetLabel(std::string(kNames[kind]) + ", " + std::to_string(ssip.pair_count()) + " pairs");
}
BENCHMARK(BM_MolecularSsip)->DenseRange(0, 3);
