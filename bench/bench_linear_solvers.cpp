// Issue 5: factorize + solve time of each linear-solver backend (solve/linear_solver.hpp) on
// two beam-network tangents:
//   network  examples/crosslinked_network/network.yaml after 3 of its 10 load steps
//            (31 fibres, 42 six-dof penalty links, vdW between all fibres; 1626 dofs);
//   lattice  a square lattice of 2 x 65 fibres (x and y, one order-2 element between
//            crossings) with a six-dof penalty link at each of the 4225 crossings, clamped at
//            the fibres' starts, at a perturbed state (random displacements and rotations,
//            so the tangent is nonsymmetric as away from equilibrium): ~1e5 free dofs.
// "first" = a fresh solver: symbolic analysis + numeric factorization + one solve;
// "refactor" = a Newton iteration: new values in the same pattern + one solve.
// Counters: Krylov iterations and the relative residual |b - K x| / |b|.
// Run from the repository root: build/bench/bench_linear_solvers --benchmark_filter=network
// (or lattice; each backend once: --benchmark_filter='lattice/.*/first').
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "so3/so3.hpp"
#include "solve/linear_solver.hpp"
#include "solve/newton.hpp"
#include "solve/static_solver.hpp"

namespace {

using namespace sectio;
using SpMat = Eigen::SparseMatrix<double>;

SpMat free_tangent(const model::BeamModel& m, const model::NodalState& state) {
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
  SpMat k(map.num_free(), map.num_free());
  k.setFromTriplets(t.begin(), t.end());
  k.makeCompressed();
  return k;
}

struct Problem {
  SpMat k;
  std::vector<Eigen::Vector3d> positions;
  std::vector<int> global_of_free;
  Eigen::VectorXd rhs;
};

Eigen::VectorXd random_vector(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

Problem make_problem(const model::ModelDefinition& d, const model::NodalState* state_in,
                     int steps) {
  const model::BeamModel m(d);
  model::NodalState s = state_in ? *state_in : m.reference_state();
  if (steps > 0) {
    solve::StaticSolverOptions o = solve::StaticSolverOptions::from(d.solver);
    o.stop_after_steps = steps;
    std::ostringstream log;
    s = solve::solve_static(m, o, log).state;
  }
  Problem p;
  p.k = free_tangent(m, s);
  p.positions = m.reference_positions();
  p.global_of_free = solve::DofMap(m.constrained()).global_of_free;
  p.rhs = random_vector(int(p.k.rows()), 5);
  std::cerr << "tangent: " << p.k.rows() << " free dofs, " << p.k.nonZeros() << " nonzeros\n";
  return p;
}

// Example files relative to $SECTIO_SOURCE_DIR, else to the working directory (the
// repository root).
std::string source(const std::string& rel) {
  const char* root = std::getenv("SECTIO_SOURCE_DIR");
  return std::string(root ? root : ".") + "/" + rel;
}

const Problem& network() {
  static const Problem p = make_problem(
      io::read_model_file(source("examples/crosslinked_network/network.yaml")),
      nullptr, 3);
  return p;
}

model::ModelDefinition lattice_definition(int n) {
  model::ModelDefinition d;
  d.title = "lattice";
  const double h = 0.1, r = 0.005;
  const double length = (n - 1) * h;
  auto beam = [&](const std::string& name, Eigen::Vector3d a, Eigen::Vector3d b) {
    model::BeamDefinition bd;
    bd.name = name;
    bd.geometry.start = a;
    bd.geometry.end = b;
    bd.elements = n - 1;
    bd.order = 2;
    bd.section.radius = r;
    bd.section.youngs_modulus = 1e4;
    bd.section.poisson_ratio = 0.3;
    d.beams.push_back(bd);
    model::SupportDefinition s;
    s.at.beam = name;
    s.at.kind = model::NodeRef::Kind::Start;
    s.fixed.fill(true);
    d.supports.push_back(s);
  };
  for (int j = 0; j < n; ++j)
    beam("x" + std::to_string(j), {0, j * h, 0}, {length, j * h, 0});
  for (int i = 0; i < n; ++i)
    beam("y" + std::to_string(i), {i * h, 0, 3 * r}, {i * h, length, 3 * r});
  const double ea = 1e4 * M_PI * r * r, ei = 1e4 * M_PI * std::pow(r, 4) / 4;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      model::CouplingDefinition c;
      c.name = "link" + std::to_string(j) + "_" + std::to_string(i);
      c.a.beam = "x" + std::to_string(j);
      c.a.kind = model::SectionRef::Kind::Node;
      c.a.node = 2 * i;
      model::SectionRef b;
      b.beam = "y" + std::to_string(i);
      b.kind = model::SectionRef::Kind::Node;
      b.node = 2 * j;
      c.b = b;
      c.eps_r = 6 * ea / h;
      c.eps_psi = 20 * ei / h;
      d.couplings.push_back(c);
    }
  return d;
}

const Problem& lattice() {
  static const Problem p = [] {
    const model::ModelDefinition d = lattice_definition(65);
    const model::BeamModel m(d);
    model::NodalState s = m.reference_state();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      s.x[i] += 1e-3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Vector3d th = 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      s.q[i] = Eigen::Quaterniond(so3::exp<double>(th)) * s.q[i];
    }
    return make_problem(d, &s, 0);
  }();
  return p;
}

double relative_residual(const SpMat& k, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return (b - k * x).norm() / b.norm();
}

void run(benchmark::State& state, const Problem& p, const solve::LinearSolverSettings& s,
         bool refactor) {
  Eigen::VectorXd x;
  std::unique_ptr<solve::LinearSolver> solver;
  SpMat k2 = p.k;  // same pattern, other values (a next Newton iteration)
  for (int i = 0; i < k2.nonZeros(); ++i) k2.valuePtr()[i] *= 1.0 + 1e-3 * std::sin(i);
  if (refactor) {
    solver = solve::make_linear_solver(s);
    if (solver->wants_near_null_space())
      solver->set_near_null_space(solve::rigid_body_modes(p.positions, p.global_of_free));
    solver->factorize(p.k);
  }
  int flip = 0;
  for (auto _ : state) {
    if (!refactor) {
      solver = solve::make_linear_solver(s);
      if (solver->wants_near_null_space())
        solver->set_near_null_space(solve::rigid_body_modes(p.positions, p.global_of_free));
    }
    const SpMat& k = refactor && (flip++ % 2) ? k2 : p.k;
    if (!solver->factorize(k) || !solver->solve(p.rhs, x, nullptr)) {
      state.SkipWithError(solver->last_error().c_str());
      break;
    }
  }
  if (x.size()) {
    state.counters["krylov_its"] = solver->last_iterations();
    state.counters["residual"] =
        relative_residual(refactor && (flip % 2 == 0) ? k2 : p.k, x, p.rhs);
    state.counters["dofs"] = double(p.k.rows());
  }
  state.SetLabel(solver ? solver->description() : s.name);
}

solve::LinearSolverSettings petsc(const std::string& ksp, const std::string& pc, int levels = 0,
                                  const std::string& factor = "") {
  solve::LinearSolverSettings s("petsc");
  s.petsc.ksp = ksp;
  s.petsc.pc = pc;
  s.petsc.ilu_levels = levels;
  s.petsc.factor_solver = factor;
  return s;
}

void register_all() {
  std::vector<std::pair<std::string, solve::LinearSolverSettings>> backends = {
      {"sparse_lu", {"sparse_lu"}}, {"umfpack", {"umfpack"}}, {"dense_lu", {"dense_lu"}}};
  if (solve::have_petsc()) {
    backends.push_back({"petsc_lu", petsc("preonly", "lu", 0, "petsc")});
    backends.push_back({"petsc_lu_mumps", petsc("preonly", "lu", 0, "mumps")});
    backends.push_back({"petsc_lu_superlu", petsc("preonly", "lu", 0, "superlu")});
    backends.push_back({"petsc_gmres_ilu0", petsc("gmres", "ilu", 0)});  // all ILU: RCM order
    backends.push_back({"petsc_gmres_ilu1", petsc("gmres", "ilu", 1)});
    backends.push_back({"petsc_gmres_ilu2", petsc("gmres", "ilu", 2)});
    backends.push_back({"petsc_gmres_asm_ilu1", petsc("gmres", "asm", 1)});
    backends.push_back({"petsc_gmres_gamg", petsc("gmres", "gamg")});
    backends.push_back({"petsc_gmres_jacobi", petsc("gmres", "jacobi")});
  }
  for (const auto& [label, s] : backends) {
    for (const bool refactor : {false, true}) {
      const std::string mode = refactor ? "refactor" : "first";
      benchmark::RegisterBenchmark(("network/" + label + "/" + mode).c_str(),
                                   [s = s, refactor](benchmark::State& st) {
                                     run(st, network(), s, refactor);
                                   })
          ->Unit(benchmark::kMillisecond);
      if (label == "dense_lu") continue;  // 1e5^2 doubles do not fit
      benchmark::RegisterBenchmark(("lattice/" + label + "/" + mode).c_str(),
                                   [s = s, refactor](benchmark::State& st) {
                                     run(st, lattice(), s, refactor);
                                   })
          ->Unit(benchmark::kMillisecond)
          ->Iterations(2);
    }
  }
}

const bool registered = (register_all(), true);

}  // namespace
