#pragma once
// Static load stepping with Newton–Raphson (multiplicative rotation updates), automatic
// step cut-back on divergence, and a clear failure that keeps the last converged state.
// The solver sees the model only through assembly (residual, tangent) and update.
#include <functional>
#include <iosfwd>
#include <string>

#include "model/beam_model.hpp"
#include "model/model_definition.hpp"
#include "model/run_result.hpp"
#include "solve/linear_solver.hpp"

namespace sectio::solve {

struct StaticSolverOptions {
  int load_steps = 10;
  int max_iterations = 25;
  double residual_tolerance = 1e-8;
  double increment_tolerance = 1e-10;
  int max_cutbacks = 10;
  double min_step = 1e-6;
  LinearSolverSettings linear_solver;  // see solve/linear_solver.hpp
  // Simulated interruption (sectio run --stop-after-steps N): stop with status
  // "interrupted" once converged step N is reached. 0 = never.
  int stop_after_steps = 0;
  // Throws std::invalid_argument naming the offending option.
  void validate() const;
  static StaticSolverOptions from(const model::SolverDefinition& d);
};

// The linear solver of a model file's solver block (linear_solver and solver.petsc).
LinearSolverSettings linear_solver_settings(const model::SolverDefinition& d);

// Called after every converged load step with the step record and the converged state.
using StepObserver =
    std::function<void(const model::StepRecord&, const model::NodalState&, double load_factor)>;

struct StaticSolution {
  model::RunResult result;  // history, status, message, reactions (final_state left empty)
  model::NodalState state;  // last converged state
  double load_factor = 0;   // reached load factor
  double step_size = 0;     // load-factor step the next step would try (after cut-backs)
};

// Where a restarted run continues (sectio run --restart): the last converged state of an
// earlier run, its load factor, number of converged steps, the step size it would have
// tried next and its step history. Continuing from it repeats exactly the arithmetic of
// the uninterrupted run, so the final result is bitwise the same.
struct RestartPoint {
  model::NodalState state;
  double load_factor = 0;
  int step = 0;
  double step_size = 0;
  std::vector<model::StepRecord> history;
};

// Solves from the reference state to load factor 1. `log` receives one line per Newton
// iteration (residual and increment norms) and per step. Never throws for a failing
// Newton: the returned status is "failed" with a message naming the dofs with the largest
// residual, and `state` is the last converged one.
// With `start`, continues from a restart point instead of the reference state.
StaticSolution solve_static(const model::BeamModel& model, const StaticSolverOptions& options,
                            std::ostream& log, const StepObserver& on_step = {},
                            const RestartPoint* start = nullptr);

}  // namespace sectio::solve
