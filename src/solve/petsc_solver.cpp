#include "solve/petsc_solver.hpp"

#ifdef SECTIO_HAVE_PETSC

#include <Eigen/QR>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sectio::solve::petsc {
namespace {

static_assert(sizeof(PetscInt) == sizeof(int), "PETSc with 32-bit indices expected");
static_assert(sizeof(PetscScalar) == sizeof(double), "real double PETSc expected");

std::string message_of(PetscErrorCode code) {
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  return text ? text : "PETSc error " + std::to_string(code);
}

// The specific text of the first PETSc error raised in the innermost QuietErrors scope
// ("Matrix is missing diagonal entry 7"), empty if none.
thread_local std::string first_error;

PetscErrorCode keep_message(MPI_Comm, int, const char*, const char*, PetscErrorCode code,
                            PetscErrorType, const char* message, void*) {
  if (first_error.empty() && message) first_error = message;
  return code;
}

// PETSc calls inside one scope return their error codes without printing a traceback; the
// first message is kept for the adapter's report.
class QuietErrors {
 public:
  QuietErrors() {
    first_error.clear();
    PetscPushErrorHandler(keep_message, nullptr);
  }
  ~QuietErrors() { PetscPopErrorHandler(); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
};

// "Object is in wrong state: Matrix is missing diagonal entry 7".
std::string describe(PetscErrorCode code) {
  std::string text = message_of(code);
  if (!first_error.empty()) text += ": " + first_error;
  first_error.clear();
  return text;
}

// Throws std::runtime_error "<what>: <PETSc message>" for a nonzero code.
void check(PetscErrorCode code, const char* what) {
  if (code) throw std::runtime_error(std::string("PETSc ") + what + ": " + describe(code));
}

void finalize_at_exit() {
  PetscBool initialized = PETSC_FALSE, finalized = PETSC_FALSE;
  PetscInitialized(&initialized);
  PetscFinalized(&finalized);
  if (initialized && !finalized) PetscFinalize();
}

bool finalized() {
  PetscBool f = PETSC_FALSE;
  PetscFinalized(&f);
  return f == PETSC_TRUE;
}

// settings.options with every option name given `prefix`: "-ksp_monitor" -> "-sectio1_ksp_monitor";
// values (numbers, also negative ones) stay.
std::string prefixed(const std::string& options, const std::string& prefix) {
  std::istringstream in(options);
  std::string token, out;
  while (in >> token) {
    if (token.size() > 1 && token[0] == '-' && std::isalpha(static_cast<unsigned char>(token[1])))
      token = "-" + prefix + token.substr(1);
    out += (out.empty() ? "" : " ") + token;
  }
  return out;
}

// The factorization package used: factor_solver, or MUMPS for LU where PETSc has it
// (PETSc's own LU does not pivot).
std::string factor_of(const PetscSettings& s) {
  std::string f = s.factor_solver;
#ifdef PETSC_HAVE_MUMPS
  if (f.empty() && s.pc == "lu") f = "mumps";
#endif
  return f;
}

class PetscSolver final : public LinearSolver {
 public:
  explicit PetscSolver(const PetscSettings& s) : s_(s) { s_.validate(); }
  ~PetscSolver() override { destroy(); }
  PetscSolver(const PetscSolver&) = delete;
  PetscSolver& operator=(const PetscSolver&) = delete;

  bool factorize(const Eigen::SparseMatrix<double>& k) override {
    try {
      ensure_initialized();
      QuietErrors quiet;
      k_ = k;
      k_.makeCompressed();
      load_matrix();
      if (!ksp_) {
        check(KSPCreate(PETSC_COMM_SELF, &ksp_), "KSPCreate");
        configure_ksp(ksp_, s_);
      }
      check(KSPSetOperators(ksp_, a_, a_), "KSPSetOperators");
      // KSPSetUp factorizes (pc lu, ilu) or builds the hierarchy (gamg); a zero pivot is a
      // failed reason of the PC, not an error code.
      const PetscErrorCode code = KSPSetUp(ksp_);
      PC pc;
      check(KSPGetPC(ksp_, &pc), "KSPGetPC");
      PCFailedReason failed = PC_NOERROR;
      PCGetFailedReason(pc, &failed);
      if (code || failed != PC_NOERROR) {
        std::string why = "PETSc " + description() + ": preconditioner setup failed (";
        why += failed != PC_NOERROR ? std::string(PCFailedReasons[failed]) : describe(code);
        return fail(why + ")");
      }
      return succeed();
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }

  bool solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& x, std::string* why) const override {
    auto failed = [&](std::string text) {
      fail(std::move(text));
      if (why) *why = error_;
      return false;
    };
    iterations_ = 0;
    if (!ksp_ || rhs.size() != k_.rows()) return failed("PETSc: solve() before factorize()");
    QuietErrors quiet;
    x.setZero(rhs.size());
    Vec b = nullptr, v = nullptr;
    PetscErrorCode code = VecCreateSeqWithArray(PETSC_COMM_SELF, 1, rhs.size(), rhs.data(), &b);
    if (!code) code = VecCreateSeqWithArray(PETSC_COMM_SELF, 1, x.size(), x.data(), &v);
    if (!code) code = KSPSolve(ksp_, b, v);
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    PetscInt its = 0;
    PetscReal rnorm = 0;
    if (!code) {
      KSPGetConvergedReason(ksp_, &reason);
      KSPGetIterationNumber(ksp_, &its);
      KSPGetResidualNorm(ksp_, &rnorm);
    }
    VecDestroy(&b);
    VecDestroy(&v);
    iterations_ = its;
    if (code) return failed("PETSc " + description() + ": KSPSolve failed: " + describe(code));
    if (reason < 0) {
      std::ostringstream s;
      s << "PETSc " << description() << " did not converge: " << reason_text(reason) << " after "
        << its << " iterations, |r| = " << rnorm << " (|b| = " << rhs.norm() << ")";
      return failed(s.str());
    }
    // Right preconditioning makes rtol bound the true residual; check it anyway (also for
    // preonly, which reports success for whatever a factorization gives).
    const double e = relative_residual(k_, x, rhs);
    if (!(e <= std::max(kMaxRelativeResidual, 10 * s_.rtol))) {
      std::ostringstream s;
      s << "PETSc " << description() << ": inaccurate solution (|b - K x| / |b| = " << e
        << " after " << its << " iterations, " << reason_text(reason)
        << "): singular or ill-conditioned matrix";
      return failed(s.str());
    }
    return succeed();
  }

  std::string description() const override {
    std::string pc = s_.pc;
    if (pc == "ilu" && s_.ilu_levels > 0) pc += "(" + std::to_string(s_.ilu_levels) + ")";
    const std::string factor = factor_of(s_);
    if ((s_.pc == "lu" || s_.pc == "ilu") && !factor.empty()) pc += " [" + factor + "]";
    return "petsc (" + s_.ksp_type() + " + " + pc + ")";
  }

  bool wants_near_null_space() const override { return s_.pc == "gamg"; }
  void set_near_null_space(const Eigen::MatrixXd& modes) override {
    modes_ = orthonormal_columns(modes);
    nullspace_dirty_ = true;
  }

 private:
  // Copies k_ into a MatSeqAIJ: a new matrix when the pattern changed, else the values.
  void load_matrix() {
    using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
    RowMajor r = k_;
    r.makeCompressed();
    const bool same = a_ && rows_ == r.rows() && outer_.size() == std::size_t(r.rows() + 1) &&
                      inner_.size() == std::size_t(r.nonZeros()) &&
                      std::equal(outer_.begin(), outer_.end(), r.outerIndexPtr()) &&
                      std::equal(inner_.begin(), inner_.end(), r.innerIndexPtr());
    if (same) {
      PetscScalar* values = nullptr;
      check(MatSeqAIJGetArray(a_, &values), "MatSeqAIJGetArray");
      std::copy(r.valuePtr(), r.valuePtr() + r.nonZeros(), values);
      check(MatSeqAIJRestoreArray(a_, &values), "MatSeqAIJRestoreArray");
    } else {
      create_matrix(r);
    }
    if (nullspace_dirty_) attach_near_null_space();
  }

  void create_matrix(const Eigen::SparseMatrix<double, Eigen::RowMajor, int>& r) {
    if (a_) check(MatDestroy(&a_), "MatDestroy");
    rows_ = r.rows();
    outer_.assign(r.outerIndexPtr(), r.outerIndexPtr() + r.rows() + 1);
    inner_.assign(r.innerIndexPtr(), r.innerIndexPtr() + r.nonZeros());
    check(MatCreate(PETSC_COMM_SELF, &a_), "MatCreate");
    check(MatSetSizes(a_, rows_, rows_, rows_, rows_), "MatSetSizes");
    check(MatSetType(a_, MATSEQAIJ), "MatSetType");
    check(MatSeqAIJSetPreallocationCSR(a_, outer_.data(), inner_.data(), r.valuePtr()),
          "MatSeqAIJSetPreallocationCSR");
    nullspace_dirty_ = true;
  }

  void attach_near_null_space() {
    if (modes_.cols() > 0 && modes_.rows() == rows_) {
      std::vector<Vec> vecs(modes_.cols());
      for (int j = 0; j < modes_.cols(); ++j) {
        check(VecCreateSeq(PETSC_COMM_SELF, rows_, &vecs[j]), "VecCreateSeq");
        PetscScalar* p = nullptr;
        check(VecGetArray(vecs[j], &p), "VecGetArray");
        std::copy(modes_.col(j).data(), modes_.col(j).data() + rows_, p);
        check(VecRestoreArray(vecs[j], &p), "VecRestoreArray");
      }
      MatNullSpace nsp = nullptr;
      check(MatNullSpaceCreate(PETSC_COMM_SELF, PETSC_FALSE, modes_.cols(), vecs.data(), &nsp),
            "MatNullSpaceCreate");
      check(MatSetNearNullSpace(a_, nsp), "MatSetNearNullSpace");
      MatNullSpaceDestroy(&nsp);
      for (Vec& v : vecs) VecDestroy(&v);
    }
    nullspace_dirty_ = false;
  }

  void destroy() {
    // After PetscFinalize (a solver outliving the atexit handler) there is nothing to free.
    if (finalized()) return;
    if (ksp_) KSPDestroy(&ksp_);
    if (a_) MatDestroy(&a_);
  }

  PetscSettings s_;
  Eigen::SparseMatrix<double> k_;  // the last factorized matrix, for the residual check
  Mat a_ = nullptr;
  KSP ksp_ = nullptr;
  Eigen::Index rows_ = 0;
  std::vector<PetscInt> outer_, inner_;  // the CSR pattern of a_
  Eigen::MatrixXd modes_;                // orthonormal near null space, or none
  bool nullspace_dirty_ = false;
};

}  // namespace

void ensure_initialized() {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  PetscBool initialized = PETSC_FALSE;
  PetscInitialized(&initialized);
  if (initialized) return;
  if (finalized())
    throw std::runtime_error("PETSc was finalized already and cannot be initialized again");
  // Options set before PetscInitialize are kept by it.
  PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr);
  const PetscErrorCode code = PetscInitializeNoArguments();
  if (code) throw std::runtime_error("PetscInitialize failed: " + message_of(code));
  std::atexit(finalize_at_exit);
}

void configure_ksp(KSP ksp, const PetscSettings& s, const std::string& prefix_in) {
  s.validate();
  static std::atomic<int> counter{0};
  const std::string prefix =
      prefix_in.empty() ? "sectio" + std::to_string(++counter) + "_" : prefix_in;
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  const std::string type = s.ksp_type();
  check(KSPSetType(ksp, type.c_str()), "KSPSetType");
  check(PCSetType(pc, s.pc.c_str()), "PCSetType");
  check(KSPSetTolerances(ksp, s.rtol, s.atol, PETSC_DEFAULT, s.max_iterations),
        "KSPSetTolerances");
  if (type == "gmres" || type == "fgmres") {
    check(KSPGMRESSetRestart(ksp, s.gmres_restart), "KSPGMRESSetRestart");
  }
  // The true residual is what Newton needs; gmres and bcgs support right preconditioning
  // (fgmres only it, cg only left: it is SPD-only anyway).
  if (type == "gmres" || type == "bcgs" || type == "fgmres")
    check(KSPSetPCSide(ksp, PC_RIGHT), "KSPSetPCSide");
  // ILU in reverse Cuthill-McKee order: a network's dofs are numbered fibre by fibre, so
  // in natural order ILU drops the fill that couples crossing fibres, and GMRES stalls
  // (the crosslinked network: natural ILU(1) 378 iterations, RCM ILU(1) 28).
  if (s.pc == "ilu") {
    check(PCFactorSetLevels(pc, s.ilu_levels), "PCFactorSetLevels");
    check(PCFactorSetMatOrderingType(pc, MATORDERINGRCM), "PCFactorSetMatOrderingType");
  }
  const std::string factor = factor_of(s);
  if ((s.pc == "lu" || s.pc == "ilu") && !factor.empty())
    check(PCFactorSetMatSolverType(pc, factor.c_str()), "PCFactorSetMatSolverType");
  check(KSPSetOptionsPrefix(ksp, prefix.c_str()), "KSPSetOptionsPrefix");
  // Sub-solvers of ASM blocks read their options at PCSetUp under "<prefix>sub_".
  std::string options;
  if (s.pc == "asm")
    options += "-sub_pc_factor_levels " + std::to_string(s.ilu_levels) +
               " -sub_pc_factor_mat_ordering_type rcm ";
  options += s.options;
  if (!options.empty())
    check(PetscOptionsInsertString(nullptr, prefixed(options, prefix).c_str()),
          "PetscOptionsInsertString (solver.petsc.options)");
  check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
}

Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& modes) {
  // PETSc wants orthonormal vectors; zero columns (modes without free dofs) are dropped.
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(modes);
  const Eigen::MatrixXd q =
      qr.householderQ() * Eigen::MatrixXd::Identity(modes.rows(), modes.cols());
  Eigen::MatrixXd out(modes.rows(), 0);
  const Eigen::VectorXd r = qr.matrixQR().diagonal().cwiseAbs();
  const double scale = r.size() ? r.maxCoeff() : 0;
  for (int j = 0; j < r.size(); ++j)
    if (r(j) > 1e-12 * scale) {
      out.conservativeResize(Eigen::NoChange, out.cols() + 1);
      out.col(out.cols() - 1) = q.col(j);
    }
  return out;
}

std::string reason_text(KSPConvergedReason r) {
  const char* name = KSPConvergedReasons[r];
  std::string text = name ? std::string("KSP_") + name : "KSP reason " + std::to_string(r);
  switch (r) {
    case KSP_DIVERGED_ITS: return text + ": iteration limit reached";
    case KSP_DIVERGED_DTOL: return text + ": residual grew beyond the divergence tolerance";
    case KSP_DIVERGED_BREAKDOWN: return text + ": Krylov method broke down";
    case KSP_DIVERGED_BREAKDOWN_BICG: return text + ": BiCG broke down";
    case KSP_DIVERGED_NONSYMMETRIC: return text + ": matrix or preconditioner not symmetric";
    case KSP_DIVERGED_INDEFINITE_PC: return text + ": preconditioner is indefinite";
    case KSP_DIVERGED_NANORINF: return text + ": residual is NaN or infinite";
    case KSP_DIVERGED_INDEFINITE_MAT: return text + ": matrix is indefinite";
    case KSP_DIVERGED_PC_FAILED:
      return text + ": preconditioner failed (e.g. a zero pivot: singular matrix)";
    case KSP_CONVERGED_RTOL: return text + ": relative tolerance reached";
    case KSP_CONVERGED_ATOL: return text + ": absolute tolerance reached";
    case KSP_CONVERGED_ITS: return text + ": direct solve (preonly)";
    default: return text;
  }
}

std::unique_ptr<LinearSolver> make_solver(const PetscSettings& settings) {
  return std::make_unique<PetscSolver>(settings);
}

// PETSc's printing (the trial's -ksp_monitor, -ksp_view) silenced while one is alive.
PetscErrorCode print_nothing(FILE*, const char[], va_list) { return 0; }
class QuietOutput {
 public:
  QuietOutput() : saved_(PetscVFPrintf) { PetscVFPrintf = print_nothing; }
  ~QuietOutput() { PetscVFPrintf = saved_; }
  QuietOutput(const QuietOutput&) = delete;
  QuietOutput& operator=(const QuietOutput&) = delete;

 private:
  PetscErrorCode (*saved_)(FILE*, const char[], va_list);
};

std::string options_problem(const PetscSettings& s) {
  if (s.options.empty()) return "";
  ensure_initialized();
  QuietErrors quiet;
  QuietOutput silent;
  static std::atomic<int> counter{0};
  const std::string prefix = "sectiocheck" + std::to_string(++counter) + "_";
  // A trial solve of a 4 x 4 identity with these settings: setup and solve read every
  // option a real solve would (the factorization's, the monitors', the viewers').
  const PetscInt n = 4;
  Mat a = nullptr;
  Vec b = nullptr, x = nullptr;
  KSP ksp = nullptr;
  std::string problem;
  try {
    check(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, 1, nullptr, &a), "MatCreateSeqAIJ");
    for (PetscInt i = 0; i < n; ++i) check(MatSetValue(a, i, i, 1.0, INSERT_VALUES), "MatSetValue");
    check(MatAssemblyBegin(a, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(a, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    check(MatCreateVecs(a, &x, &b), "MatCreateVecs");
    check(VecSet(b, 1.0), "VecSet");
    check(KSPCreate(PETSC_COMM_SELF, &ksp), "KSPCreate");
    check(KSPSetOperators(ksp, a, a), "KSPSetOperators");
    configure_ksp(ksp, s, prefix);
    check(KSPSetUp(ksp), "KSPSetUp");
    check(KSPSolve(ksp, b, x), "KSPSolve");
  } catch (const std::exception& e) {
    problem = std::string("PETSc refuses these options: ") + e.what();
  }
  // Options PETSc never looked at: misspelled, or for another object.
  std::istringstream in(prefixed(s.options, prefix));
  std::vector<std::string> unused;
  for (std::string token; in >> token;) {
    if (token.rfind("-" + prefix, 0) != 0) continue;
    PetscBool used = PETSC_FALSE;
    PetscOptionsUsed(nullptr, token.c_str() + 1, &used);
    if (!used) unused.push_back("-" + token.substr(1 + prefix.size()));
    PetscOptionsClearValue(nullptr, token.c_str());
  }
  if (ksp) KSPDestroy(&ksp);
  if (x) VecDestroy(&x);
  if (b) VecDestroy(&b);
  if (a) MatDestroy(&a);
  if (problem.empty() && !unused.empty()) {
    problem = "PETSc did not use the option" + std::string(unused.size() > 1 ? "s" : "");
    for (const auto& u : unused) problem += " " + u;
    problem += " (misspelled, or not an option of this KSP/PC; see -help of a PETSc program)";
  }
  return problem;
}

}  // namespace sectio::solve::petsc

#endif  // SECTIO_HAVE_PETSC
