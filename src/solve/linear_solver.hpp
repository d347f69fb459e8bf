#pragma once
// Linear-solver adapter: assembly writes the tangent through an inserter into a sparse
// matrix, the solver sees only that matrix. Backends (the tangent is not symmetric away from
// equilibrium, so all of them are general LU or Krylov solvers):
//   "umfpack"    SuiteSparse UMFPACK through Eigen's UmfPackLU (multifrontal LU; the
//                symbolic analysis is kept while the sparsity pattern stays the same). The
//                default: as fast as SparseLU on small models, faster on large ones, and it
//                reports running out of memory (SparseLU's expansion after a failed
//                allocation keeps a freed buffer and segfaults: docs/hardening.md);
//   "sparse_lu"  Eigen SparseLU with COLAMD ordering;
//   "dense_lu"   Eigen partial-pivoting LU, for small models and debugging;
//   "petsc"      PETSc KSP + PC on PETSC_COMM_SELF (solve/petsc_solver.hpp), in builds with
//                SECTIO_HAVE_PETSC; PETSc is initialized on first use only.
// Every backend checks its answer: a singular matrix, a failed factorization or a Krylov
// solve that does not converge returns false with the reason, never a wrong vector.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

namespace sectio::solve {

// Settings of the "petsc" backend; names follow PETSc's (-ksp_type, -pc_type, ...).
// The default is a direct solve by MUMPS: on beam-network tangents (slender beams, penalty
// links, away from equilibrium: ill-conditioned and indefinite) ILU/ASM + GMRES converge
// on small networks only and GAMG not at all, while MUMPS is also the fastest direct solver
// at 1e5 dofs (BENCHMARKS.md, "Linear solvers (issue 5)").
struct PetscSettings {
  std::string ksp;          // preonly, gmres, fgmres, bcgs, cg; "" = preonly for pc lu, else gmres
  std::string pc = "lu";    // lu, ilu, asm, gamg, jacobi, none
  double rtol = 1e-10;        // Krylov: |r| <= max(rtol |b|, atol) (true residual)
  double atol = 1e-50;
  int max_iterations = 1000;
  int gmres_restart = 100;    // gmres/fgmres restart length
  int ilu_levels = 1;         // ILU(k) fill levels (pc ilu, and the ASM blocks), RCM order
  // Factorization package of pc lu / ilu: mumps, superlu, superlu_dist, umfpack, petsc
  // (PETSc's own LU, which does not pivot); "" = mumps for lu where PETSc has it, else petsc.
  std::string factor_solver;
  // Raw PETSc options for experts, written as on PETSc's command line without a prefix
  // ("-ksp_monitor -pc_asm_overlap 2"); they apply to this solver only and override the
  // settings above.
  std::string options;
  // Throws std::invalid_argument naming the offending setting.
  void validate() const;
  // The Krylov method used: ksp, or its default for pc.
  std::string ksp_type() const { return !ksp.empty() ? ksp : pc == "lu" ? "preonly" : "gmres"; }
};

struct LinearSolverSettings {
  std::string name = "umfpack";
  PetscSettings petsc;  // used by name == "petsc"
  // Threads of the factorization and the solves (solver.factorization_threads): n > 0 runs
  // them on n threads whatever OMP_NUM_THREADS says; 0 leaves OpenMP's count. The default 1:
  // UMFPACK on OpenBLAS factorizes a 1,000-fibre network in 1.12 s on one thread and 1.30 s
  // on two (its fronts are small: fibres are one-dimensional), and one thread keeps a whole
  // solve the same bits for any thread count, as the assembly always is; a threaded BLAS
  // splits its sums by thread count (issue 16.5, BENCHMARKS.md).
  int threads = 1;
  LinearSolverSettings() = default;
  // Implicit on purpose: a backend named alone keeps the defaults of its settings, so
  // `options.linear_solver = "umfpack"` reads as before the settings existed.
  LinearSolverSettings(std::string backend) : name(std::move(backend)) {}  // NOLINT
  LinearSolverSettings(const char* backend) : name(backend) {}             // NOLINT
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Factorizes (or sets up the preconditioner of) k; false if that fails (singular matrix,
  // zero pivot), with the reason in last_error(). The symbolic analysis is reused while
  // the sparsity pattern stays the same (it does for every Newton iteration of a model).
  virtual bool factorize(const Eigen::SparseMatrix<double>& k) = 0;
  // Solves k x = rhs with the last factorized k. False if the solve failed (a Krylov method
  // did not converge, or the answer leaves |rhs - k x| > 1e-6 |rhs|, as a factorization
  // that missed a zero pivot does): `why` (if given) and last_error() then say why, e.g.
  // the KSP reason.
  virtual bool solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& x, std::string* why) const = 0;
  // The solution, or on failure a vector of NaN (so that a caller that only looks at the
  // numbers stops at a non-finite increment) with the reason in last_error().
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  // Why the last factorize() or solve() failed; empty after a success.
  const std::string& last_error() const { return error_; }
  // Krylov iterations of the last solve (0 for direct backends).
  int last_iterations() const { return iterations_; }
  // The backend's name and, for PETSc, its KSP/PC, e.g. "petsc (gmres + ilu(1))".
  virtual std::string description() const = 0;
  // True if the backend uses a near null space (algebraic multigrid); Newton then passes
  // the rigid-body modes of the free dofs (rigid_body_modes below) once.
  virtual bool wants_near_null_space() const { return false; }
  // Columns: near-null-space vectors on the rows of the matrix (need not be orthonormal).
  virtual void set_near_null_space(const Eigen::MatrixXd& /*modes*/) {}

 protected:
  // Records a failure (returns false) or clears the error (returns true).
  bool fail(std::string why) const;
  bool succeed() const;
  // |b - k x| / |b| (0 for b = 0, infinite for a non-finite x). Not the normwise backward
  // error |r| / (|k| |x| + |b|): a factorization with a tiny pivot in place of a zero one
  // returns a huge x whose backward error is small, and Newton needs the residual anyway.
  static double relative_residual(const Eigen::SparseMatrix<double>& k, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& b);
  // Above it a direct solution is refused. Backward-stable LU leaves ~1e-16 cond-weighted,
  // but slender beams are ill-conditioned (the elastica's tangent leaves 3e-6 and Newton
  // still converges quadratically), while a missed zero pivot leaves O(1): the bound sits
  // between, an inexact but useful Newton direction is kept.
  static constexpr double kMaxRelativeResidual = 1e-3;
  mutable std::string error_;
  mutable int iterations_ = 0;
};

// Accepted names and PETSc settings, without creating a solver (so without initializing
// PETSc). Throws std::invalid_argument naming the offending setting; "petsc" in a build
// without PETSc is refused with that said.
void validate(const LinearSolverSettings& settings);
// Throws std::invalid_argument as validate() does. With settings.threads > 0 the backend
// is wrapped so that factorize() and solve() run on that many threads.
std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings& settings);
// The BLAS the process runs on ("OpenBLAS 0.3.21 (OpenMP)", "reference or unknown BLAS"),
// for benchmarks and messages: its kind and threads decide the factorization's speed.
std::string blas_description();
// Backend names this build offers, and whether it has PETSc.
const std::vector<std::string>& linear_solver_names();
bool have_petsc();
// What PETSc makes of settings.options ("" if fine, always "" without PETSc): an option it
// refuses (-pc_type bogus) or never reads (a misspelling), from a trial solve of a 4 x 4
// system (initializes PETSc).
std::string petsc_options_problem(const PetscSettings& settings);

// The six rigid-body modes (three translations, three rotations about the origin) of
// 6-dof beam nodes at `positions`, on the free dofs: row f is global dof
// global_of_free[f]; node n owns dofs 6n..6n+5 (ux, uy, uz, rx, ry, rz: spatial spin),
// dofs >= 6 * positions.size() (coupling multipliers) get zero rows.
Eigen::MatrixXd rigid_body_modes(const std::vector<Eigen::Vector3d>& positions,
                                 const std::vector<int>& global_of_free);

}  // namespace sectio::solve
