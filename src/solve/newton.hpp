#pragma once
// Newton–Raphson at a fixed load factor with multiplicative rotation updates, shared by the
// static load stepping and the time integrators. The model is seen only through assembly
// (residual, tangent through an inserter) and update; constrained dofs are eliminated.
// Time integrators add their inertia or drag through `ExtraTerms`.
#include <Eigen/Core>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "model/beam_model.hpp"
#include "solve/linear_solver.hpp"
#include "solve/sparse_assembler.hpp"

namespace sectio::solve {

// printf-style formatting of one number, for logs and messages.
std::string format(const char* fmt, double a);




// Free-dof numbering: constrained dofs are eliminated from the linear system.
struct DofMap {
  std::vector<int> free_of_global;  // -1 for constrained dofs
  std::vector<int> global_of_free;
  explicit DofMap(const std::vector<bool>& constrained) {
    free_of_global.assign(constrained.size(), -1);
    for (std::size_t g = 0; g < constrained.size(); ++g) {
      if (!constrained[g]) {
        free_of_global[g] = static_cast<int>(global_of_free.size());
        global_of_free.push_back(static_cast<int>(g));
      }
    }
  }
  int num_free() const { return static_cast<int>(global_of_free.size()); }
};

enum class Outcome { Converged, Diverged };

struct NewtonReport {
  Outcome outcome = Outcome::Diverged;
  int iterations = 0;
  std::vector<double> residual_norms, increment_norms;
  double energy = 0;
  std::string reason;
  Eigen::VectorXd residual;  // last full residual (for reactions / diagnostics)
};


struct NewtonOptions {
  int max_iterations = 25;
  double residual_tolerance = 1e-8;
  double increment_tolerance = 1e-10;
  LinearSolverSettings linear_solver;  // backend and its settings (solve/linear_solver.hpp)
};

// Forces added to the internal ones (inertia, drag, stochastic loads) in the state: adds
// to f (num_dofs) and, with an inserter, their tangent. Their norm joins the residual scale.
using ExtraTerms = std::function<void(const model::NodalState&, Eigen::VectorXd& f,
                                      const model::MatrixInserter* insert)>;

class Newton {
 public:
  Newton(const model::BeamModel& m, const NewtonOptions& o, std::ostream& log);
  // Iterates at load factor `lambda` from `state`; `prescribed` is the increment of the
  // constrained dofs, imposed in the first iteration together with the linearized response
  // of the free dofs (K_ff dx_f = -R_f - K_fc dx_c): a far better predictor than moving the
  // constrained nodes alone, which for prescribed rotations can wind the beam up.
  NewtonReport run(model::NodalState& state, double lambda, const Eigen::VectorXd& prescribed,
                   const ExtraTerms* extra = nullptr);
  // The first few dofs of v that are NaN/inf, e.g. "beam 'b' node 3 ux".
  std::string nonfinite_dofs(const Eigen::VectorXd& v) const;
  // "beam 'b' node 3 rz (1.2e+03)" for the largest free residual entries.
  std::string largest_residuals(const Eigen::VectorXd& residual, int count) const;

 private:
  const model::BeamModel& model_;
  NewtonOptions opt_;
  std::ostream& log_;
  DofMap map_;
  bool distributed_ = false;  // a run of several MPI ranks (solve/distributed.hpp)
  std::unique_ptr<SparseAssembler> assembler_;  // the tangent and its kept pattern
  std::unique_ptr<LinearSolver> linear_;
};

}  // namespace sectio::solve
