// Issue 5: the linear-solver adapter (solve/linear_solver.hpp) and its backends: Eigen's
// SparseLU and dense LU, SuiteSparse UMFPACK and PETSc (KSP + PC, serial). Each backend
// against dense partial-pivoting LU on (a) random sparse nonsymmetric systems and (b) real
// tangents (the cross-linked fibre network of examples/crosslinked_network at a deformed
// state, and the rolled-up cantilever); (c) the network's static run solved end to end by
// each backend: the same Newton iterations in every step, displacements and reactions equal
// to 1e-7 relative; (d) failures: a singular matrix gives false and a reason (never a
// vector), a Krylov solve that does not converge gives the KSP reason.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "solve/linear_solver.hpp"
#include "solve/newton.hpp"
#include "solve/static_solver.hpp"

#ifdef SECTIO_HAVE_PETSC
#include "solve/petsc_solver.hpp"
#endif

namespace {

using namespace sectio;
using solve::LinearSolverSettings;
using SpMat = Eigen::SparseMatrix<double>;

std::string source(const std::string& relative) {
  return std::string(SECTIO_SOURCE_DIR) + "/" + relative;
}

LinearSolverSettings petsc(const std::string& ksp, const std::string& pc, int levels = 0,
                           const std::string& factor = "") {
  LinearSolverSettings s("petsc");
  s.petsc.ksp = ksp;
  s.petsc.pc = pc;
  s.petsc.ilu_levels = levels;
  s.petsc.factor_solver = factor;
  return s;
}

// A backend under test and how close it must come to dense LU. Direct solvers are
// backward stable: their error is round-off times the condition number, as dense LU's.
// Krylov solvers stop at rtol = 1e-10 of the true residual.
struct Backend {
  LinearSolverSettings settings;
  bool iterative = false;
  // ILU(0) and GAMG (with the rigid-body near null space) converge on the cantilever and
  // random matrices but not on the network tangent (BENCHMARKS.md).
  bool for_networks = true;
};

std::vector<Backend> direct_backends() {
  std::vector<Backend> b = {{{"sparse_lu"}}, {{"dense_lu"}}, {{"umfpack"}}};
  if (solve::have_petsc()) {
    b.push_back({petsc("preonly", "lu", 0, "petsc")});
    b.push_back({LinearSolverSettings("petsc")});  // the default: LU by MUMPS
    b.push_back({petsc("preonly", "lu", 0, "superlu")});
    b.push_back({petsc("preonly", "lu", 0, "umfpack")});
  }
  return b;
}

// Krylov solvers that converge on beam tangents (BENCHMARKS.md, "Linear solvers").
std::vector<Backend> krylov_backends() {
  std::vector<Backend> b;
  if (!solve::have_petsc()) return b;
  b.push_back({petsc("gmres", "ilu", 0), true, false});  // breaks down on the network
  b.push_back({petsc("gmres", "ilu", 2), true});
  b.push_back({petsc("gmres", "asm", 1), true});
  b.push_back({petsc("gmres", "gamg"), true, false});
  b.push_back({petsc("fgmres", "lu"), true});
  return b;
}

std::vector<Backend> all_backends() {
  std::vector<Backend> b = direct_backends();
  for (const Backend& k : krylov_backends()) b.push_back(k);
  return b;
}

std::string name(const solve::LinearSolver& s) { return s.description(); }

// Random sparse nonsymmetric matrix, about `per_row` off-diagonal entries a row in
// [-1, 1] and a diagonal that makes it comfortably nonsingular (but not symmetric: a
// Krylov method must work for it).
SpMat random_matrix(int n, int per_row, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> col(0, n - 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < per_row; ++k) t.emplace_back(i, col(rng), u(rng));
    t.emplace_back(i, i, (per_row + 1.0) * (u(rng) > 0 ? 1 : -1) + u(rng));
  }
  SpMat a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

Eigen::VectorXd random_vector(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

double relative(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).norm() / ref.norm();
}

// Solves with `b` and returns the relative difference to the dense LU solution `ref`.
double solve_with(const Backend& backend, const SpMat& a, const Eigen::VectorXd& rhs,
                  const Eigen::VectorXd& ref, std::string* description = nullptr,
                  int* iterations = nullptr, const Eigen::MatrixXd* modes = nullptr) {
  auto s = solve::make_linear_solver(backend.settings);
  if (modes && s->wants_near_null_space()) s->set_near_null_space(*modes);
  if (description) *description = name(*s);
  EXPECT_TRUE(s->factorize(a)) << name(*s) << ": " << s->last_error();
  Eigen::VectorXd x;
  std::string why;
  EXPECT_TRUE(s->solve(rhs, x, &why)) << name(*s) << ": " << why;
  EXPECT_TRUE(s->last_error().empty());
  if (iterations) *iterations = s->last_iterations();
  if (x.size() == rhs.size())
    std::cout << "    |b - K x| / |b| = " << (rhs - a * x).norm() / rhs.norm() << "\n";
  return relative(x, ref);
}

// The tangent K_ff of a model on its free dofs at `state` (as Newton assembles it).
SpMat free_tangent(const model::BeamModel& m, const model::NodalState& state,
                   Eigen::VectorXd* residual_free = nullptr) {
  const solve::DofMap map(m.constrained());
  std::vector<Eigen::Triplet<double>> t;
  const model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& k) {
    for (std::size_t a = 0; a < dofs.size(); ++a) {
      const int fa = map.free_of_global[dofs[a]];
      if (fa < 0) continue;
      for (std::size_t b = 0; b < dofs.size(); ++b) {
        const int fb = map.free_of_global[dofs[b]];
        if (fb >= 0) t.emplace_back(fa, fb, k(a, b));
      }
    }
  };
  Eigen::VectorXd f;
  m.assemble_internal(state, f, &insert);
  if (residual_free) {
    residual_free->resize(map.num_free());
    for (int i = 0; i < map.num_free(); ++i) (*residual_free)(i) = f(map.global_of_free[i]);
  }
  SpMat k(map.num_free(), map.num_free());
  k.setFromTriplets(t.begin(), t.end());
  return k;
}

// Rigid-body modes of the free dofs (the near null space GAMG gets from Newton).
Eigen::MatrixXd modes_of(const model::BeamModel& m) {
  return solve::rigid_body_modes(m.reference_positions(),
                                 solve::DofMap(m.constrained()).global_of_free);
}

// A model's state after `steps` converged load steps (sparse LU).
model::NodalState deformed_state(const model::ModelDefinition& d, const model::BeamModel& m,
                                 int steps) {
  solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
  o.stop_after_steps = steps;
  std::ostringstream log;
  const solve::StaticSolution sol = solve::solve_static(m, o, log);
  EXPECT_EQ(sol.result.status, "interrupted") << log.str();
  return sol.state;
}

// ---------------------------------------------------------------------------------------

TEST(LinearSolvers, RandomNonsymmetricSystemsAgreeWithDenseLu) {
  for (const int n : {40, 600}) {
    const SpMat a = random_matrix(n, 6, 17 + n);
    const Eigen::VectorXd rhs = random_vector(n, 3 + n);
    const Eigen::VectorXd ref = Eigen::MatrixXd(a).partialPivLu().solve(rhs);
    ASSERT_GT((Eigen::MatrixXd(a) - Eigen::MatrixXd(a).transpose()).norm(), 1.0);
    for (const Backend& b : all_backends()) {
      std::string what;
      int its = 0;
      const double e = solve_with(b, a, rhs, ref, &what, &its);
      std::cout << "n = " << n << "  " << what << ": |x - x_dense| / |x_dense| = " << e
                << (b.iterative ? "  (" + std::to_string(its) + " iterations)" : "") << "\n";
      EXPECT_LT(e, b.iterative ? 1e-8 : 1e-12) << what;
    }
  }
}

TEST(LinearSolvers, PatternIsReusedWhileItStaysAndRenewedWhenItChanges) {
  const int n = 200;
  const SpMat a1 = random_matrix(n, 5, 1);
  SpMat a2 = a1;  // same pattern, other values
  for (int k = 0; k < a2.nonZeros(); ++k) a2.valuePtr()[k] *= 1.0 + 0.3 * std::sin(k);
  const SpMat a3 = random_matrix(n, 5, 2);  // another pattern, same size
  const Eigen::VectorXd rhs = random_vector(n, 9);
  for (const Backend& b : all_backends()) {
    auto s = solve::make_linear_solver(b.settings);
    for (const SpMat* a : std::vector<const SpMat*>{&a1, &a2, &a3, &a1}) {
      const Eigen::VectorXd ref = Eigen::MatrixXd(*a).partialPivLu().solve(rhs);
      ASSERT_TRUE(s->factorize(*a)) << name(*s) << ": " << s->last_error();
      Eigen::VectorXd x;
      ASSERT_TRUE(s->solve(rhs, x, nullptr)) << name(*s) << ": " << s->last_error();
      EXPECT_LT(relative(x, ref), b.iterative ? 1e-8 : 1e-12) << name(*s);
    }
  }
}

// Real tangents: not symmetric (vdW pairs and follower rotations away from equilibrium),
// badly scaled (EA / EI = 4 / r^2 = 1.6e5 per length squared, penalty links), so the
// agreement with dense LU is bounded by the condition number: the bound is stated per case
// and the residual |K x - b| / |b| is checked as well.
void expect_tangent_solves(const SpMat& k, const Eigen::VectorXd& rhs, const std::string& what,
                           double direct_tol, double krylov_tol, const Eigen::MatrixXd& modes,
                           bool network) {
  const Eigen::MatrixXd dense(k);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(dense);
  const Eigen::VectorXd ref = lu.solve(rhs);
  std::cout << what << ": " << k.rows() << " free dofs, " << k.nonZeros()
            << " nonzeros, asymmetry |K - K^T| / |K| = "
            << (dense - dense.transpose()).norm() / dense.norm() << "\n";
  for (const Backend& b : all_backends()) {
    if (network && !b.for_networks) continue;
    std::string d;
    int its = 0;
    const double e = solve_with(b, k, rhs, ref, &d, &its, &modes);
    std::cout << "  " << d << ": |x - x_dense| / |x_dense| = " << e
              << (b.iterative ? "  (" + std::to_string(its) + " iterations)" : "") << "\n";
    EXPECT_LT(e, b.iterative ? krylov_tol : direct_tol) << what << ", " << d;
  }
}

TEST(LinearSolvers, CrosslinkedNetworkTangentAtADeformedState) {
  const model::ModelDefinition d =
      io::read_model_file(source("examples/crosslinked_network/network.yaml"));
  const model::BeamModel m(d);
  const model::NodalState s = deformed_state(d, m, 3);  // 3 % stretch
  Eigen::VectorXd r;
  const SpMat k = free_tangent(m, s, &r);
  const Eigen::VectorXd rhs = random_vector(int(k.rows()), 5);
  expect_tangent_solves(k, rhs, "crosslinked network at 3 % stretch", 1e-8, 1e-7,
                        modes_of(m), true);
}

TEST(LinearSolvers, CantileverTangentRolledHalfway) {
  const model::ModelDefinition d = io::read_model_file(source("examples/rollup/rollup.yaml"));
  const model::BeamModel m(d);
  const model::NodalState s = deformed_state(d, m, 5);  // half a circle
  const SpMat k = free_tangent(m, s);
  const Eigen::VectorXd rhs = random_vector(int(k.rows()), 6);
  expect_tangent_solves(k, rhs, "cantilever rolled into a half circle", 1e-9, 1e-7,
                        modes_of(m), false);
}

// (c) The network's whole static run by each backend: the Newton path must be the same.
TEST(LinearSolvers, CrosslinkedNetworkRunIsTheSameWithEveryBackend) {
  const model::ModelDefinition d =
      io::read_model_file(source("examples/crosslinked_network/network.yaml"));
  const model::BeamModel m(d);
  std::vector<LinearSolverSettings> runs = {{"sparse_lu"}, {"umfpack"}};
  if (solve::have_petsc()) {
    runs.push_back(LinearSolverSettings("petsc"));  // the default: LU by MUMPS
    runs.push_back(petsc("gmres", "ilu", 1));
    runs.push_back(petsc("gmres", "asm", 1));
  }
  struct Outcome {
    std::string backend;
    std::vector<int> iterations;
    model::NodalState state;
    Eigen::VectorXd reactions;
    double seconds = 0;
  };
  std::vector<Outcome> out;
  for (const LinearSolverSettings& ls : runs) {
    solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
    o.linear_solver = ls;
    std::ostringstream log;
    const solve::StaticSolution sol = solve::solve_static(m, o, log);
    ASSERT_EQ(sol.result.status, "converged") << ls.name << "\n" << log.str();
    Outcome r;
    r.backend = solve::make_linear_solver(ls)->description();
    for (const auto& step : sol.result.steps) {
      r.iterations.push_back(step.iterations);
      r.seconds += step.seconds;
    }
    r.state = sol.state;
    std::vector<double> f;
    for (const model::Reaction& re : sol.result.reactions)
      for (int c = 0; c < 3; ++c) f.push_back(re.force(c)), f.push_back(re.moment(c));
    r.reactions = Eigen::Map<Eigen::VectorXd>(f.data(), Eigen::Index(f.size()));
    out.push_back(r);
  }
  const Outcome& ref = out[0];
  const int nodes = int(ref.state.x.size());
  double scale_u = 0;
  for (int n = 0; n < nodes; ++n)
    scale_u = std::max(scale_u, (ref.state.x[n] - m.reference_positions()[n]).norm());
  ASSERT_GT(scale_u, 0.05);  // 10 % stretch of a unit box
  for (const Outcome& r : out) {
    double du = 0, dq = 0;
    for (int n = 0; n < nodes; ++n) {
      du = std::max(du, (r.state.x[n] - ref.state.x[n]).norm());
      dq = std::max(dq, r.state.q[n].angularDistance(ref.state.q[n]));
    }
    const double dr = (r.reactions - ref.reactions).norm() / ref.reactions.norm();
    std::ostringstream its;
    for (int i : r.iterations) its << i << " ";
    std::cout << r.backend << ": iterations per step " << its.str() << " solve time "
              << r.seconds << " s; max |u - u_ref| / max |u_ref| = " << du / scale_u
              << ", rotations " << dq << " rad, reactions " << dr << "\n";
    EXPECT_EQ(r.iterations, ref.iterations) << r.backend;
    EXPECT_LT(du / scale_u, 1e-7) << r.backend;
    EXPECT_LT(dq, 1e-7) << r.backend;
    EXPECT_LT(dr, 1e-7) << r.backend;
  }
}

// (d) Singular matrices: factorize() or solve() says so; never a wrong vector.
TEST(LinearSolvers, SingularMatrixFailsWithAReason) {
  const int n = 30;
  std::vector<SpMat> singular;
  {
    SpMat a = random_matrix(n, 4, 3);  // a zero row and column (an unconnected dof)
    a.prune([](int i, int j, double) { return i != 7 && j != 7; });
    singular.push_back(a);
  }
  {
    Eigen::MatrixXd a = Eigen::MatrixXd(random_matrix(n, 4, 4));
    a.row(11) = a.row(4);  // two equal rows
    singular.push_back(a.sparseView());
  }
  const Eigen::VectorXd rhs = random_vector(n, 1);
  for (const Backend& b : all_backends()) {
    for (std::size_t c = 0; c < singular.size(); ++c) {
      auto s = solve::make_linear_solver(b.settings);
      const bool factorized = s->factorize(singular[c]);
      std::string why = s->last_error();
      bool solved = false;
      Eigen::VectorXd x;
      if (factorized) {
        solved = s->solve(rhs, x, &why);
        EXPECT_TRUE(s->solve(rhs).array().isNaN().all()) << name(*s);
      }
      EXPECT_FALSE(factorized && solved) << name(*s) << " case " << c << " |x| = " << x.norm();
      EXPECT_FALSE(why.empty()) << name(*s);
      EXPECT_EQ(why, s->last_error());
      std::cout << name(*s) << ", singular case " << c << ": " << why << "\n";
    }
  }
}

TEST(LinearSolvers, UnknownNamesAndBadSettingsAreRefused) {
  EXPECT_THROW(solve::make_linear_solver({"superlu"}), std::invalid_argument);
  EXPECT_THROW(solve::validate({"sparse_LU"}), std::invalid_argument);
  for (const std::string& n : solve::linear_solver_names()) EXPECT_NO_THROW(solve::validate({n}));
  if (!solve::have_petsc()) {
    try {
      solve::validate({"petsc"});
      ADD_FAILURE() << "petsc accepted without PETSc";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("this build has no PETSc"), std::string::npos);
    }
    return;
  }
  auto refused = [](LinearSolverSettings s, const std::string& fragment) {
    try {
      solve::validate(s);
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  LinearSolverSettings s("petsc");
  s.petsc.pc = "ilux";
  refused(s, "pc 'ilux'");
  s = LinearSolverSettings("petsc");
  s.petsc.ksp = "preonly";
  s.petsc.pc = "ilu";
  refused(s, "needs pc lu");
  s = LinearSolverSettings("petsc");
  s.petsc.rtol = 0;
  refused(s, "rtol");
  s = LinearSolverSettings("petsc");
  s.petsc.factor_solver = "pardiso";
  refused(s, "factor_solver 'pardiso'");
}

TEST(LinearSolvers, RigidBodyModesAreNullVectorsOfAFreeBeam) {
  // A free cantilever (no supports) in its reference state: K z = 0 for the six modes.
  model::ModelDefinition d = io::read_model_file(source("examples/rollup/rollup.yaml"));
  d.supports.clear();
  d.nodal_loads.clear();
  d.prescribed.clear();
  const model::BeamModel m(d);
  const SpMat k = free_tangent(m, m.reference_state());
  std::vector<int> all(m.num_dofs());
  for (int g = 0; g < m.num_dofs(); ++g) all[g] = g;
  const Eigen::MatrixXd z = solve::rigid_body_modes(m.reference_positions(), all);
  ASSERT_EQ(z.rows(), k.rows());
  double knorm = 0;
  for (int i = 0; i < k.outerSize(); ++i)
    for (SpMat::InnerIterator it(k, i); it; ++it) knorm = std::max(knorm, std::abs(it.value()));
  for (int j = 0; j < 6; ++j)
    EXPECT_LT((k * z.col(j)).norm(), 1e-10 * knorm * z.col(j).norm()) << "mode " << j;
}

#ifdef SECTIO_HAVE_PETSC

TEST(LinearSolvers, KrylovNonConvergenceReportsTheKspReason) {
  const model::ModelDefinition d = io::read_model_file(source("examples/rollup/rollup.yaml"));
  const model::BeamModel m(d);
  const SpMat k = free_tangent(m, deformed_state(d, m, 2));
  LinearSolverSettings s = petsc("gmres", "jacobi");
  s.petsc.max_iterations = 5;
  auto solver = solve::make_linear_solver(s);
  ASSERT_TRUE(solver->factorize(k)) << solver->last_error();
  Eigen::VectorXd x;
  std::string why;
  EXPECT_FALSE(solver->solve(random_vector(int(k.rows()), 2), x, &why));
  std::cout << why << "\n";
  EXPECT_NE(why.find("KSP_DIVERGED_ITS"), std::string::npos) << why;
  EXPECT_NE(why.find("after 5 iterations"), std::string::npos) << why;
  EXPECT_NE(why.find("gmres + jacobi"), std::string::npos) << why;
  EXPECT_TRUE(solver->solve(random_vector(int(k.rows()), 2)).array().isNaN().all());
  // ... and through Newton: the static run fails with the reason instead of a garbage step.
  solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
  o.linear_solver = s;
  o.max_cutbacks = 1;
  std::ostringstream log;
  const solve::StaticSolution sol = solve::solve_static(m, o, log);
  EXPECT_EQ(sol.result.status, "failed");
  EXPECT_EQ(sol.result.steps.size(), 0u);
  std::cout << sol.result.message << "\n";
}

TEST(LinearSolvers, PetscOptionsStringAppliesToThisSolverOnly) {
  const SpMat a = random_matrix(100, 5, 8);
  const Eigen::VectorXd rhs = random_vector(100, 8);
  // An option that breaks the solve (1 iteration at most) applies to its own solver...
  LinearSolverSettings s = petsc("gmres", "jacobi");
  s.petsc.options = "-ksp_max_it 1";
  auto limited = solve::make_linear_solver(s);
  ASSERT_TRUE(limited->factorize(a));
  Eigen::VectorXd x;
  EXPECT_FALSE(limited->solve(rhs, x, nullptr));
  EXPECT_EQ(limited->last_iterations(), 1);
  // ... and not to the next one.
  auto plain = solve::make_linear_solver(petsc("gmres", "jacobi"));
  ASSERT_TRUE(plain->factorize(a));
  EXPECT_TRUE(plain->solve(rhs, x, nullptr)) << plain->last_error();
  EXPECT_GT(plain->last_iterations(), 1);
  // A bad value in the options is a failure with PETSc's message, not a crash.
  s.petsc.options = "-ksp_type nosuchksp";
  auto bad = solve::make_linear_solver(s);
  EXPECT_FALSE(bad->factorize(a));
  EXPECT_NE(bad->last_error().find("KSPSetFromOptions"), std::string::npos) << bad->last_error();
}

TEST(LinearSolvers, PetscIsInitializedOnlyByAPetscSolver) {
  PetscBool init = PETSC_FALSE;
  PetscInitialized(&init);
  if (init) GTEST_SKIP() << "PETSc initialized by an earlier test of this process";
  // Validating PETSc settings, other backends, Newton with them: no PETSc.
  solve::validate(petsc("gmres", "gamg"));
  const model::ModelDefinition d = io::read_model_file(source("examples/rollup/rollup.yaml"));
  const model::BeamModel m(d);
  std::ostringstream log;
  solve::solve_static(m, solve::StaticSolverOptions::from(d.solver), log);
  auto u = solve::make_linear_solver({"umfpack"});
  auto p = solve::make_linear_solver({"petsc"});  // created, not used yet
  PetscInitialized(&init);
  EXPECT_EQ(init, PETSC_FALSE);
  ASSERT_TRUE(p->factorize(random_matrix(10, 2, 1)));
  PetscInitialized(&init);
  EXPECT_EQ(init, PETSC_TRUE);
  solve::petsc::ensure_initialized();  // idempotent
}

#endif  // SECTIO_HAVE_PETSC

}  // namespace
