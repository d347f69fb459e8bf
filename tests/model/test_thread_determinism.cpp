// Issue 5: the OpenMP loops (element evaluation in BeamModel::assemble_internal; kinematics,
// pair search and element-pair integration in Interaction::assemble) must not change the
// result bits. Every parallel loop computes into per-item slots, and the scatter into the
// global vector and the inserter runs afterwards in a fixed order, so 1, 2 and 3 threads must
// give the same residual, energy, triplet list and summed sparse tangent, compared with ==,
// and a whole static solve must reach the same state bit for bit.
//
// The model is the cross-linked network of example 5 (120 elements of order 2, vdW between
// all fibres, 42 penalty cross-links): large enough that every parallel loop runs in
// parallel (element and kinematics loops need >= 32 elements, the element-pair loop >= 16
// pairs; checked below), and deformed by a reproducible random perturbation so that the
// pair search and the tangents see a generic state.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/interactions.hpp"
#include "so3/so3.hpp"
#include "solve/static_solver.hpp"

namespace {
using namespace sectio;

// The thresholds of the `if` clauses in beam_model.cpp and interactions.cpp.
constexpr int kElementLoopThreshold = 32;
constexpr int kPairLoopThreshold = 16;

model::ModelDefinition network() {
  return io::read_model_file(SECTIO_SOURCE_DIR "/examples/crosslinked_network/network.yaml");
}

// splitmix64 in [-1, 1): reproducible without <random>'s implementation-defined engines.
struct Draw {
  std::uint64_t s;
  double operator()() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return 2.0 * double(z >> 11) * 0x1p-53 - 1.0;
  }
};

// Nodes moved by up to `dx` per component and turned by up to `dtheta` rad per component.
model::NodalState perturbed(const model::BeamModel& m, double dx, double dtheta) {
  model::NodalState s = m.reference_state();
  Draw draw{42};
  for (std::size_t a = 0; a < s.x.size(); ++a) {
    s.x[a] += dx * Eigen::Vector3d(draw(), draw(), draw());
    s.q[a] = so3::update_spatial(s.q[a], Eigen::Vector3d(dtheta * Eigen::Vector3d(draw(), draw(), draw())));
  }
  return s;
}

struct Assembly {
  double energy = 0;
  Eigen::VectorXd f, f_only;
  double energy_only = 0;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> k;
};

Assembly assemble(const model::BeamModel& m, const model::NodalState& s, int threads) {
  omp_set_num_threads(threads);
  Assembly a;
  model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& ke) {
    for (std::size_t i = 0; i < dofs.size(); ++i)
      for (std::size_t j = 0; j < dofs.size(); ++j) a.triplets.emplace_back(dofs[i], dofs[j], ke(i, j));
  };
  a.energy = m.assemble_internal(s, a.f, &insert);
  a.k.resize(m.num_dofs(), m.num_dofs());
  a.k.setFromTriplets(a.triplets.begin(), a.triplets.end());
  a.k.makeCompressed();
  // The residual-only path (no tangent) is another code path (its rounding may differ from
  // the residual computed with the tangent), compared across thread counts on its own.
  a.energy_only = m.assemble_internal(s, a.f_only, nullptr);
  return a;
}

// Bitwise equality of doubles (== would also accept 0.0 vs -0.0; both are checked).
bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

void expect_same(const Assembly& a, const Assembly& b, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(same_bits(a.energy, b.energy)) << a.energy << " vs " << b.energy;
  ASSERT_EQ(a.f.size(), b.f.size());
  int f_diff = 0;
  for (Eigen::Index i = 0; i < a.f.size(); ++i) f_diff += !same_bits(a.f(i), b.f(i));
  EXPECT_EQ(f_diff, 0) << "residual entries that differ";
  EXPECT_TRUE(same_bits(a.energy_only, b.energy_only));
  ASSERT_EQ(a.f_only.size(), b.f_only.size());
  int fo_diff = 0;
  for (Eigen::Index i = 0; i < a.f_only.size(); ++i) fo_diff += !same_bits(a.f_only(i), b.f_only(i));
  EXPECT_EQ(fo_diff, 0) << "residual-only entries that differ";
  // The two paths agree to rounding.
  EXPECT_LE((a.f_only - a.f).norm(), 1e-12 * a.f.norm());
  ASSERT_EQ(a.triplets.size(), b.triplets.size());
  std::size_t t_diff = 0;
  for (std::size_t i = 0; i < a.triplets.size(); ++i) {
    const auto &p = a.triplets[i], &q = b.triplets[i];
    t_diff += p.row() != q.row() || p.col() != q.col() || !same_bits(p.value(), q.value());
  }
  EXPECT_EQ(t_diff, 0u) << "triplets that differ (order, index or value)";
  ASSERT_EQ(a.k.nonZeros(), b.k.nonZeros());
  Eigen::Index k_diff = 0;
  for (Eigen::Index i = 0; i < a.k.nonZeros(); ++i) {
    k_diff += a.k.innerIndexPtr()[i] != b.k.innerIndexPtr()[i] ||
              !(a.k.valuePtr()[i] == b.k.valuePtr()[i]) ||
              !same_bits(a.k.valuePtr()[i], b.k.valuePtr()[i]);
  }
  for (Eigen::Index c = 0; c <= a.k.outerSize(); ++c)
    k_diff += a.k.outerIndexPtr()[c] != b.k.outerIndexPtr()[c];
  EXPECT_EQ(k_diff, 0) << "tangent entries that differ";
}

class ThreadDeterminism : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef _OPENMP
    GTEST_SKIP() << "built without OpenMP";
#endif
    omp_set_dynamic(0);  // the runtime must not hand out fewer threads than asked
    saved_ = omp_get_max_threads();
  }
  void TearDown() override { omp_set_num_threads(saved_); }
  int saved_ = 1;
};

TEST_F(ThreadDeterminism, AssembleInternalSameBitsFor1And2And3Threads) {
  const model::BeamModel m(network());
  const model::NodalState s = perturbed(m, 0.002, 0.05);  // 0.4 R, ~3 degrees
  // Every parallel loop really runs in parallel on this model.
  ASSERT_GE(int(m.elements().size()), kElementLoopThreshold);
  std::vector<model::InteractionRecord> ir;
  std::vector<model::CouplingRecord> cr;
  m.interaction_output(s, ir, cr);
  ASSERT_EQ(ir.size(), 1u);
  EXPECT_GE(ir[0].element_pairs, 4 * kPairLoopThreshold);
  EXPECT_GT(ir[0].section_pairs, 0);
  std::cout << "network: " << m.num_dofs() << " dofs, " << m.elements().size() << " elements, "
            << ir[0].element_pairs << " element pairs, " << ir[0].section_pairs
            << " section pairs, " << cr.size() << " couplings\n";
  omp_set_num_threads(2);
  ASSERT_EQ(omp_get_max_threads(), 2);

  const Assembly one = assemble(m, s, 1);
  const Assembly two = assemble(m, s, 2);
  const Assembly three = assemble(m, s, 3);
  EXPECT_GT(one.k.nonZeros(), 0);
  EXPECT_GT(one.f.norm(), 0);
  expect_same(one, two, "1 vs 2 threads");
  expect_same(one, three, "1 vs 3 threads");
  // And repeated calls with the same thread count (thread-local pair-search scratch reused).
  expect_same(two, assemble(m, s, 2), "2 threads twice");
}

TEST_F(ThreadDeterminism, StaticSolveSameBitsFor1And2Threads) {
  model::ModelDefinition d = network();
  const model::BeamModel m(d);
  solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
  o.stop_after_steps = 3;  // 3 of the example's 10 load steps (3 % stretch)
  // The factorization on one thread whatever OMP_NUM_THREADS says (solver.
  // factorization_threads: 1, the default): a threaded BLAS splits its sums by thread count.
  ASSERT_EQ(o.linear_solver.threads, 1);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    std::ostringstream log;
    return solve::solve_static(m, o, log);
  };
  const solve::StaticSolution a = run(1), b = run(2);
  ASSERT_EQ(a.result.status, "interrupted");
  ASSERT_EQ(b.result.status, "interrupted");
  ASSERT_EQ(a.result.steps.size(), 3u);
  ASSERT_EQ(b.result.steps.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto &p = a.result.steps[k], &q = b.result.steps[k];
    EXPECT_EQ(p.iterations, q.iterations) << "step " << k;
    EXPECT_GE(p.iterations, 2);
    ASSERT_EQ(p.residual_norms.size(), q.residual_norms.size());
    for (std::size_t i = 0; i < p.residual_norms.size(); ++i)
      EXPECT_TRUE(same_bits(p.residual_norms[i], q.residual_norms[i]))
          << "step " << k << " iteration " << i << ": " << p.residual_norms[i] << " vs "
          << q.residual_norms[i];
    EXPECT_TRUE(same_bits(p.energy, q.energy));
  }
  int diff = 0;
  for (std::size_t n = 0; n < a.state.x.size(); ++n) {
    for (int c = 0; c < 3; ++c) diff += !same_bits(a.state.x[n](c), b.state.x[n](c));
    for (int c = 0; c < 4; ++c) diff += !same_bits(a.state.q[n].coeffs()(c), b.state.q[n].coeffs()(c));
  }
  EXPECT_EQ(diff, 0) << "state components that differ after 3 load steps";
  // The run moved: the state is not the reference one.
  double moved = 0;
  for (std::size_t n = 0; n < a.state.x.size(); ++n)
    moved = std::max(moved, (a.state.x[n] - m.reference_positions()[n]).norm());
  EXPECT_GT(moved, 1e-3);
}

// With the factorization on OpenMP's threads (factorization_threads: 0) the BLAS may split
// its sums by thread count (OpenBLAS does): the runs then differ, but only at round-off,
// and the assembly itself keeps its bits (the tests above).
TEST_F(ThreadDeterminism, StaticSolveOnThreadedFactorizationDiffersOnlyAtRoundOff) {
  model::ModelDefinition d = network();
  const model::BeamModel m(d);
  solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
  o.stop_after_steps = 3;
  o.linear_solver.threads = 0;
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    std::ostringstream log;
    return solve::solve_static(m, o, log);
  };
  const solve::StaticSolution a = run(1), b = run(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(a.result.steps.size(), 3u);
  ASSERT_EQ(b.result.steps.size(), 3u);
  double scale = 0, diff = 0;
  for (std::size_t n = 0; n < a.state.x.size(); ++n) {
    const Eigen::Vector3d u = a.state.x[n] - m.reference_positions()[n];
    scale = std::max(scale, u.norm());
    diff = std::max(diff, (a.state.x[n] - b.state.x[n]).norm());
  }
  EXPECT_GT(scale, 1e-3);
  // Both runs converged to |R| <= 1e-8 |F|: the states agree far below that.
  EXPECT_LT(diff, 1e-9 * scale) << "displacements of the 1- and 2-thread runs";
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_NEAR(a.result.steps[k].energy, b.result.steps[k].energy,
                1e-9 * std::abs(a.result.steps[k].energy));
}

}  // namespace
