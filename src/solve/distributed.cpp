#include "solve/distributed.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#ifdef SECTIO_HAVE_PETSC
#include <petscksp.h>
#include <petscmat.h>

#include "solve/petsc_solver.hpp"
#include "solve/sparsity_pattern.hpp"
#endif

namespace sectio::solve::mpi {
namespace {

World g_world;
bool g_started = false;

// Ranks mpirun asked for, from the launcher's environment (1 when not under mpirun).
int launcher_size() {
  for (const char* key : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* v = std::getenv(key)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  }
  return 1;
}

}  // namespace

const World& world() { return g_world; }

#ifndef SECTIO_HAVE_PETSC

std::string start(int*, char***) {
  if (launcher_size() > 1)
    return "this sectio was built without PETSc/MPI (SECTIO_WITH_PETSC=OFF): it cannot run "
           "distributed; run it without mpirun";
  return "";
}
void finish() {}
void sum(Eigen::VectorXd&) {}
double sum(double x) { return x; }
bool any(bool x) { return x; }
std::string first_message(const std::string& message) { return message; }
std::unique_ptr<LinearSolver> make_distributed_solver(const LinearSolverSettings&, int, int) {
  throw std::logic_error("distributed solver without PETSc");
}

#else

std::string start(int* argc, char*** argv) {
  (void)argc;
  (void)argv;  // PETSc reads no command line: sectio's own options go to CLI11
  if (launcher_size() <= 1) return "";
  // As for the serial backend: PETSc must not take over SIGSEGV/SIGFPE.
  PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr);
  if (PetscInitialize(nullptr, nullptr, nullptr, nullptr) != 0)
    return "cannot initialize PETSc/MPI";
  g_started = true;
  MPI_Comm_rank(PETSC_COMM_WORLD, &g_world.rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &g_world.size);
  return "";
}

void finish() {
  if (!g_started) return;
  g_started = false;
  PetscFinalize();
}

void sum(Eigen::VectorXd& v) {
  if (g_world.size == 1) return;
  // Reduce + broadcast instead of Allreduce: the reduction order is then that of one
  // rank, and every rank holds the same bits.
  const int n = static_cast<int>(v.size());
  if (g_world.rank == 0) {
    MPI_Reduce(MPI_IN_PLACE, v.data(), n, MPI_DOUBLE, MPI_SUM, 0, PETSC_COMM_WORLD);
  } else {
    MPI_Reduce(v.data(), nullptr, n, MPI_DOUBLE, MPI_SUM, 0, PETSC_COMM_WORLD);
  }
  MPI_Bcast(v.data(), n, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
}

double sum(double x) {
  Eigen::VectorXd v(1);
  v(0) = x;
  sum(v);
  return v(0);
}

bool any(bool x) {
  if (g_world.size == 1) return x;
  int in = x ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  return out != 0;
}

std::string first_message(const std::string& message) {
  if (g_world.size == 1) return message;
  int mine = message.empty() ? g_world.size : g_world.rank, owner = g_world.size;
  MPI_Allreduce(&mine, &owner, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
  if (owner == g_world.size) return "";
  int length = g_world.rank == owner ? static_cast<int>(message.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, owner, PETSC_COMM_WORLD);
  std::string text = g_world.rank == owner ? message : std::string(length, ' ');
  MPI_Bcast(text.data(), length, MPI_CHAR, owner, PETSC_COMM_WORLD);
  return text;
}

namespace {

// PETSc calls return an error code; any failure makes the whole operation fail on every
// rank (the calls are collective), with PETSc's message in `error_`.
#define SECTIO_PETSC_TRY(call)                                \
  do {                                                        \
    if (PetscErrorCode ierr_ = (call); ierr_ != 0) {          \
      error_ = std::string("PETSc error in ") + #call;        \
      return false;                                           \
    }                                                         \
  } while (0)

class DistributedSolver final : public LinearSolver {
 public:
  DistributedSolver(const LinearSolverSettings& s, int first_row, int end_row)
      : settings_(s), first_(first_row), end_(end_row) {}
  ~DistributedSolver() override {
    if (scatter_) VecScatterDestroy(&scatter_);
    if (all_) VecDestroy(&all_);
    if (x_) VecDestroy(&x_);
    if (b_) VecDestroy(&b_);
    if (ksp_) KSPDestroy(&ksp_);
    if (a_) MatDestroy(&a_);
  }

  bool factorize(const Eigen::SparseMatrix<double>& k) override {
    bool ok = false;
    error_.clear();
    try {
      ok = assemble(k);
    } catch (const std::exception& e) {  // configure_ksp: PETSc's message
      error_ = e.what();
    }
    const std::string mine = ok                ? std::string()
                             : error_.empty() ? "PETSc setup failed on rank " + std::to_string(world().rank)
                                              : error_;
    const std::string why = first_message(mine);
    if (!why.empty()) return fail(why);
    return succeed();
  }

  bool solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& x, std::string* why) const override {
    auto* self = const_cast<DistributedSolver*>(this);
    error_.clear();
    const bool ok = self->solve_into(rhs, x);
    const std::string mine = ok                ? std::string()
                             : error_.empty() ? "PETSc solve failed on rank " + std::to_string(world().rank)
                                              : error_;
    const std::string reason = first_message(mine);
    if (!reason.empty()) {
      fail(reason);
      if (why) *why = error_;
      return false;
    }
    return succeed();
  }

  bool wants_near_null_space() const override { return settings_.petsc.pc == "gamg"; }
  // `modes` over all free dofs (the same on every rank): orthonormalized as a whole, then
  // this rank keeps its rows.
  void set_near_null_space(const Eigen::MatrixXd& modes) override {
    modes_ = petsc::orthonormal_columns(modes).middleRows(first_, end_ - first_);
  }

  std::string description() const override {
    return "petsc distributed on " + std::to_string(world().size) + " ranks (" + settings_.petsc.ksp_type() +
           " + " + settings_.petsc.pc + ")";
  }

 private:
  bool assemble(const Eigen::SparseMatrix<double>& k) {
    const PetscInt n = k.rows(), m = end_ - first_;
    // Rows of this rank's contributions, in PETSc's row-major insertion order.
    const Eigen::SparseMatrix<double, Eigen::RowMajor> rows(k);
    // Every rank's contributions keep their pattern (Newton iterations between two pair
    // searches that find new pairs): the matrix keeps its layout, and the factorization
    // its symbolic analysis, only the values are added anew.
    const bool same = pattern_.same_as(k);
    if (a_ && !any(!same)) {
      SECTIO_PETSC_TRY(MatZeroEntries(a_));
      SECTIO_PETSC_TRY(insert(a_, rows));
      SECTIO_PETSC_TRY(MatAssemblyBegin(a_, MAT_FINAL_ASSEMBLY));
      SECTIO_PETSC_TRY(MatAssemblyEnd(a_, MAT_FINAL_ASSEMBLY));
      SECTIO_PETSC_TRY(KSPSetOperators(ksp_, a_, a_));
      SECTIO_PETSC_TRY(KSPSetUp(ksp_));
      return true;
    }
    // The pattern may change between iterations (the pair search finds new element
    // pairs): a MATPREALLOCATOR pass counts the nonzeros of every owned row, including
    // the parts other ranks send, so that the real matrix is allocated exactly.
    Mat pre = nullptr;
    SECTIO_PETSC_TRY(MatCreate(PETSC_COMM_WORLD, &pre));
    SECTIO_PETSC_TRY(MatSetType(pre, MATPREALLOCATOR));
    SECTIO_PETSC_TRY(MatSetSizes(pre, m, m, n, n));
    SECTIO_PETSC_TRY(MatSetUp(pre));
    SECTIO_PETSC_TRY(insert(pre, rows));
    SECTIO_PETSC_TRY(MatAssemblyBegin(pre, MAT_FINAL_ASSEMBLY));
    SECTIO_PETSC_TRY(MatAssemblyEnd(pre, MAT_FINAL_ASSEMBLY));
    if (a_) MatDestroy(&a_);
    pattern_.invalidate();  // valid again once the new matrix is set up
    SECTIO_PETSC_TRY(MatCreate(PETSC_COMM_WORLD, &a_));
    SECTIO_PETSC_TRY(MatSetType(a_, MATAIJ));
    SECTIO_PETSC_TRY(MatSetSizes(a_, m, m, n, n));
    SECTIO_PETSC_TRY(MatPreallocatorPreallocate(pre, PETSC_TRUE, a_));
    MatDestroy(&pre);
    SECTIO_PETSC_TRY(insert(a_, rows));
    SECTIO_PETSC_TRY(MatAssemblyBegin(a_, MAT_FINAL_ASSEMBLY));
    SECTIO_PETSC_TRY(MatAssemblyEnd(a_, MAT_FINAL_ASSEMBLY));
    if (modes_.cols() > 0) SECTIO_PETSC_TRY(attach_near_null_space());
    if (!ksp_) {
      SECTIO_PETSC_TRY(KSPCreate(PETSC_COMM_WORLD, &ksp_));
      SECTIO_PETSC_TRY(KSPSetOperators(ksp_, a_, a_));
      petsc::configure_ksp(ksp_, settings_.petsc, "sectio_mpi_");
    } else {
      SECTIO_PETSC_TRY(KSPSetOperators(ksp_, a_, a_));
    }
    SECTIO_PETSC_TRY(KSPSetUp(ksp_));
    pattern_.same_as(k);
    return true;
  }

  // GAMG coarsens with the rigid-body modes (set_near_null_space), as in the serial backend.
  PetscErrorCode attach_near_null_space() {
    std::vector<Vec> vecs(modes_.cols(), nullptr);
    for (Eigen::Index j = 0; j < modes_.cols(); ++j) {
      PetscErrorCode ierr = MatCreateVecs(a_, &vecs[j], nullptr);
      if (ierr) return ierr;
      PetscScalar* v = nullptr;
      if ((ierr = VecGetArray(vecs[j], &v))) return ierr;
      for (Eigen::Index i = 0; i < modes_.rows(); ++i) v[i] = modes_(i, j);
      if ((ierr = VecRestoreArray(vecs[j], &v))) return ierr;
    }
    MatNullSpace nsp = nullptr;
    PetscErrorCode ierr = MatNullSpaceCreate(PETSC_COMM_WORLD, PETSC_FALSE,
                                             static_cast<PetscInt>(vecs.size()), vecs.data(), &nsp);
    if (!ierr) ierr = MatSetNearNullSpace(a_, nsp);
    MatNullSpaceDestroy(&nsp);
    for (Vec& v : vecs) VecDestroy(&v);
    return ierr;
  }

  static PetscErrorCode insert(Mat a, const Eigen::SparseMatrix<double, Eigen::RowMajor>& rows) {
    for (Eigen::Index r = 0; r < rows.outerSize(); ++r) {
      const Eigen::Index begin = rows.outerIndexPtr()[r], end = rows.outerIndexPtr()[r + 1];
      if (begin == end) continue;
      const PetscInt row = static_cast<PetscInt>(r);
      PetscErrorCode ierr =
          MatSetValues(a, 1, &row, static_cast<PetscInt>(end - begin),
                       rows.innerIndexPtr() + begin, rows.valuePtr() + begin, ADD_VALUES);
      if (ierr) return ierr;
    }
    return 0;
  }

  bool solve_into(const Eigen::VectorXd& rhs, Eigen::VectorXd& out) {
    if (!b_) {
      SECTIO_PETSC_TRY(MatCreateVecs(a_, &x_, &b_));
      SECTIO_PETSC_TRY(VecScatterCreateToAll(x_, &scatter_, &all_));
    }
    PetscScalar* b = nullptr;
    SECTIO_PETSC_TRY(VecGetArray(b_, &b));
    for (int i = first_; i < end_; ++i) b[i - first_] = rhs(i);
    SECTIO_PETSC_TRY(VecRestoreArray(b_, &b));
    SECTIO_PETSC_TRY(KSPSolve(ksp_, b_, x_));
    KSPConvergedReason reason;
    SECTIO_PETSC_TRY(KSPGetConvergedReason(ksp_, &reason));
    PetscInt its = 0;
    KSPGetIterationNumber(ksp_, &its);
    iterations_ = static_cast<int>(its);
    if (reason < 0) {
      error_ = "PETSc KSP did not converge: " + petsc::reason_text(reason);
      return false;
    }
    SECTIO_PETSC_TRY(VecScatterBegin(scatter_, x_, all_, INSERT_VALUES, SCATTER_FORWARD));
    SECTIO_PETSC_TRY(VecScatterEnd(scatter_, x_, all_, INSERT_VALUES, SCATTER_FORWARD));
    const PetscScalar* x = nullptr;
    SECTIO_PETSC_TRY(VecGetArrayRead(all_, &x));
    out = Eigen::Map<const Eigen::VectorXd>(x, rhs.size());
    SECTIO_PETSC_TRY(VecRestoreArrayRead(all_, &x));
    return true;
  }

  LinearSolverSettings settings_;
  int first_, end_;
  Eigen::MatrixXd modes_;  // near-null space, this rank's rows
  SparsityPattern pattern_;  // of the last matrix set up (this rank's contributions)
  Mat a_ = nullptr;
  KSP ksp_ = nullptr;
  Vec x_ = nullptr, b_ = nullptr, all_ = nullptr;
  VecScatter scatter_ = nullptr;
};

#undef SECTIO_PETSC_TRY

}  // namespace

std::unique_ptr<LinearSolver> make_distributed_solver(const LinearSolverSettings& settings,
                                                      int first_row, int end_row) {
  return std::make_unique<DistributedSolver>(settings, first_row, end_row);
}

#endif

}  // namespace sectio::solve::mpi
