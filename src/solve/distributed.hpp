#pragma once
// Distributed runs (issue 5): `mpirun -np P sectio run model.yaml`. Every rank reads the
// model and keeps the whole state; rank r assembles only its block of beams (elements,
// element pairs by their first element, couplings by their section a:
// BeamModel::set_partition), the residual is summed over the ranks, the tangent is summed
// by PETSc into one distributed matrix (MATMPIAIJ, rows split by the owned nodes) and
// solved by a PETSc KSP; every rank receives the whole increment. All ranks therefore
// take the same Newton decisions from the same numbers, and only rank 0 writes output.
// Without PETSc (SECTIO_HAVE_PETSC undefined) the world is one rank and nothing here
// talks to MPI.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "solve/linear_solver.hpp"

namespace sectio::solve::mpi {

struct World {
  int rank = 0;
  int size = 1;
};

// Called first in main(): when the process was started by mpirun with more than one rank
// (Open MPI's OMPI_COMM_WORLD_SIZE, MPICH/Hydra's PMI_SIZE), initializes MPI and PETSc.
// A serial run never touches MPI. Returns an error message (empty on success), e.g. for
// mpirun of a build without PETSc.
std::string start(int* argc, char*** argv);
// Finalizes what start() initialized (idempotent).
void finish();

// Rank and size of the run ({0, 1} for a serial run).
const World& world();

// Sums v over the ranks (in rank order on rank 0) and gives every rank rank 0's result,
// bit for bit, so that all ranks continue from identical numbers.
void sum(Eigen::VectorXd& v);
double sum(double x);
// True on every rank if it is true on any rank.
bool any(bool x);
// On every rank: the message of the lowest rank whose `message` is not empty ("" if all
// are), so that rank 0, which alone logs, can name what failed on another rank.
std::string first_message(const std::string& message);

// The distributed PETSc solver of a run with world().size > 1. factorize() receives the
// rank's partial tangent (its own contributions, any rows of the n x n free system);
// PETSc adds the parts into one matrix whose rows [first_row, end_row) live here.
// solve() takes the whole right-hand side (identical on every rank) and returns the whole
// solution on every rank. `settings` as for the serial PETSc backend.
std::unique_ptr<LinearSolver> make_distributed_solver(const LinearSolverSettings& settings,
                                                      int first_row, int end_row);

}  // namespace sectio::solve::mpi
