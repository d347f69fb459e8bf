#pragma once
// PETSc behind the linear-solver adapter (builds with SECTIO_HAVE_PETSC only): the "petsc"
// backend, serial on PETSC_COMM_SELF (MatSeqAIJ copied from the Eigen matrix, KSP + PC
// chosen by PetscSettings), and the pieces a distributed solve shares with it.
//
// PETSc (and with it MPI) is initialized lazily, by the first PETSc solver created, so that
// runs with the other backends never start MPI; it is finalized at exit. A program that
// initializes PETSc itself (an MPI run) keeps ownership: ensure_initialized() then does
// nothing and registers nothing.
#ifdef SECTIO_HAVE_PETSC

#include <petscksp.h>

#include <memory>
#include <string>

#include "solve/linear_solver.hpp"

namespace sectio::solve::petsc {

// Idempotent. PetscInitialize without command-line arguments (PETSc's signal handlers off:
// a library must not take over SIGSEGV/SIGFPE) and PetscFinalize registered with atexit.
// Throws std::runtime_error if PETSc cannot be initialized.
void ensure_initialized();

// Sets KSP and PC types, tolerances, GMRES restart (right preconditioning, so that rtol
// bounds the true residual), ILU levels, the factorization package, then an options prefix
// of its own (`prefix`, or a fresh "sectioN_" when empty) under which settings.options are
// inserted, and KSPSetFromOptions. Throws std::runtime_error with PETSc's message.
void configure_ksp(KSP ksp, const PetscSettings& settings, const std::string& prefix = "");

// Orthonormal basis of the columns of `modes` (Householder QR), without the columns that
// are (numerically) dependent or zero: the near-null space GAMG coarsens with.
Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& modes);

// Readable KSP convergence reason, e.g. "KSP_DIVERGED_ITS: iteration limit reached".
std::string reason_text(KSPConvergedReason reason);

// The serial backend (make_linear_solver("petsc") returns one).
std::unique_ptr<LinearSolver> make_solver(const PetscSettings& settings);

// What is wrong with settings.options ("" if nothing): an option PETSc refuses (-pc_type
// bogus) or one it never reads (misspelled), found by a trial solve of a 4 x 4 system.
std::string options_problem(const PetscSettings& settings);

}  // namespace sectio::solve::petsc

#endif  // SECTIO_HAVE_PETSC
