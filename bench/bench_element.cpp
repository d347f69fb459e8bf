// Element cost per call: energy, residual only, residual + analytic tangent (the default
// path of SimoReissnerElement::residual) and residual + forward-AD tangent (the reference
// kept in simo_reissner_element.cpp), for 2..5 nodes, in a realistic deformed state
// (helical reference, large rotation, moderate strains); and the spin stiffness per sample
// point, analytic against forward AD (issue 16.2).
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "beam/reference_curve.hpp"
#include "beam/simo_reissner_element.hpp"
#include "so3/so3.hpp"


namespace {
using namespace sectio::beam;

struct Setup {
  BeamMesh mesh;
  sectio::section::SectionStiffness k;
  std::unique_ptr<SimoReissnerElement> e;
  std::vector<Vec3> x;
  std::vector<Mat3> R;
};

Setup make(int nodes) {
  const auto c = make_helix(Vec3::Zero(), Vec3(0, 0, 1), 0.5, 0.3, 0.2);
  const BeamMesh m = mesh_curve(*c, 1, nodes - 1);
  sectio::section::SectionStiffness k;
  k.EA = 1e3, k.GA2 = k.GA3 = 4e2, k.GIT = 2.0, k.EI2 = 1.5, k.EI3 = 1.2;
  Setup s;
  s.mesh = m;
  s.k = k;
  s.e = std::make_unique<SimoReissnerElement>(m.X, m.Lambda, k);
  std::mt19937 g(1);
  std::uniform_real_distribution<double> u(-1, 1);
  const Mat3 Q = sectio::so3::exp<double>(Vec3(0.9, -1.4, 0.6));
  for (int i = 0; i < nodes; ++i) {
    s.x.push_back(Q * m.X[i] + 0.02 * Vec3(u(g), u(g), u(g)));
    s.R.push_back(sectio::so3::exp<double>(Vec3(0.2 * Vec3(u(g), u(g), u(g)))) * Q * m.Lambda[i]);
  }
  return s;
}

void BM_Residual(benchmark::State& st) {
  const Setup s = make(int(st.range(0)));
  Eigen::VectorXd r;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.e->residual(s.x, s.R, r));
    benchmark::DoNotOptimize(r.data());
  }
}
void BM_ResidualTangent(benchmark::State& st) {
  const Setup s = make(int(st.range(0)));
  Eigen::VectorXd r;
  Eigen::MatrixXd K;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.e->residual(s.x, s.R, r, &K));
    benchmark::DoNotOptimize(K.data());
  }
}
// Forward AD reference; includes rebuilding the element data (Gauss rule, reference strains:
// see BM_ElementSetup for that share) since the reference is not part of the public class.
void BM_ResidualTangentAD(benchmark::State& st) {
  const Setup s = make(int(st.range(0)));
  Eigen::VectorXd r;
  Eigen::MatrixXd K;
  for (auto _ : st) {
    benchmark::DoNotOptimize(residual_ad_tangent(s.mesh.X, s.mesh.Lambda, s.k, 0, s.x, s.R, r, K));
    benchmark::DoNotOptimize(K.data());
  }
}
void BM_ElementSetup(benchmark::State& st) {
  const Setup s = make(int(st.range(0)));
  for (auto _ : st) {
    SimoReissnerElement e(s.mesh.X, s.mesh.Lambda, s.k);
    benchmark::DoNotOptimize(&e);
  }
}
void BM_Energy(benchmark::State& st) {
  const Setup s = make(int(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(s.e->energy(s.x, s.R));
}
// Spin stiffness per sample point (issue 16.2): the analytic default, the add-into overload
// (no heap allocation) and the forward-AD reference, cycling over 10 Gauss points of the
// element with a nonzero moment.
template <int Variant>
void BM_SpinStiffness(benchmark::State& st) {
  const Setup s = make(int(st.range(0)));
  const int n6 = 6 * int(st.range(0));
  std::array<double, 10> xi;
  for (int i = 0; i < 10; ++i) xi[i] = -0.97 + 1.94 * i / 9.0;
  const Vec3 m(0.3, -0.2, 0.5);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n6, n6);
  int i = 0;
  for (auto _ : st) {
    const double x = xi[i++ % 10];
    if constexpr (Variant == 0) {
      benchmark::DoNotOptimize(s.e->spin_stiffness(s.x, s.R, x, m).data());
    } else if constexpr (Variant == 1) {
      s.e->add_spin_stiffness(s.x, s.R, x, m, K);
      benchmark::DoNotOptimize(K.data());
    } else {
      benchmark::DoNotOptimize(s.e->spin_stiffness_ad(s.x, s.R, x, m).data());
    }
  }
}
void BM_SpinStiffnessAnalytic(benchmark::State& st) { BM_SpinStiffness<0>(st); }
void BM_SpinStiffnessAddInto(benchmark::State& st) { BM_SpinStiffness<1>(st); }
void BM_SpinStiffnessAD(benchmark::State& st) { BM_SpinStiffness<2>(st); }
}  // namespace

BENCHMARK(BM_SpinStiffnessAnalytic)->Arg(2)->Arg(3)->Arg(5);
BENCHMARK(BM_SpinStiffnessAddInto)->Arg(2)->Arg(3)->Arg(5);
BENCHMARK(BM_SpinStiffnessAD)->Arg(2)->Arg(3)->Arg(5);
BENCHMARK(BM_Energy)->DenseRange(2, 5);
BENCHMARK(BM_Residual)->DenseRange(2, 5);
BENCHMARK(BM_ResidualTangent)->DenseRange(2, 5);
BENCHMARK(BM_ResidualTangentAD)->DenseRange(2, 5);
BENCHMARK(BM_ElementSetup)->DenseRange(2, 5);
