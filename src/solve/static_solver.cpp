#include "solve/static_solver.hpp"

#include "solve/linear_solver.hpp"
#include "solve/newton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace sectio::solve {

void StaticSolverOptions::validate() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("solver option ") + what);
  };
  need(load_steps >= 1, "load_steps must be >= 1");
  need(max_iterations >= 1, "max_iterations must be >= 1");
  need(residual_tolerance > 0 && std::isfinite(residual_tolerance),
       "residual_tolerance must be positive");
  need(increment_tolerance > 0 && std::isfinite(increment_tolerance),
       "increment_tolerance must be positive");
  need(max_cutbacks >= 0, "max_cutbacks must be >= 0");
  need(min_step > 0 && min_step <= 1, "min_step must be in (0, 1]");
  need(stop_after_steps >= 0, "stop_after_steps must be >= 0");
  solve::validate(linear_solver);  // throws for an unknown name or a bad PETSc setting
}

StaticSolverOptions StaticSolverOptions::from(const model::SolverDefinition& d) {
  StaticSolverOptions o;
  o.load_steps = d.load_steps;
  o.max_iterations = d.max_iterations;
  o.residual_tolerance = d.residual_tolerance;
  o.increment_tolerance = d.increment_tolerance;
  o.max_cutbacks = d.max_cutbacks;
  o.min_step = d.min_step;
  o.linear_solver = linear_solver_settings(d);
  return o;
}

LinearSolverSettings linear_solver_settings(const model::SolverDefinition& d) {
  LinearSolverSettings s(d.linear_solver);
  const model::SolverDefinition::Petsc& p = d.petsc;
  s.petsc.ksp = p.ksp;
  s.petsc.pc = p.pc;
  s.petsc.rtol = p.rtol;
  s.petsc.atol = p.atol;
  s.petsc.max_iterations = p.max_iterations;
  s.petsc.gmres_restart = p.restart;
  s.petsc.ilu_levels = p.levels;
  s.petsc.factor_solver = p.factor_solver;
  s.petsc.options = p.options;
  return s;
}


StaticSolution solve_static(const model::BeamModel& model, const StaticSolverOptions& options,
                            std::ostream& log, const StepObserver& on_step,
                            const RestartPoint* start) {
  options.validate();
  StaticSolution sol;
  sol.state = model.reference_state();
  Newton newton(model, {options.max_iterations, options.residual_tolerance,
                        options.increment_tolerance, options.linear_solver},
                log);
  const double nominal = 1.0 / options.load_steps;
  double lambda = 0, step = nominal;
  int cutbacks = 0, step_number = 0;
  Eigen::VectorXd last_residual = Eigen::VectorXd::Zero(model.num_dofs());
  if (start) {
    if (start->state.x.size() != sol.state.x.size() || start->state.q.size() != sol.state.q.size())
      throw std::invalid_argument("restart: the saved state has " +
                                  std::to_string(start->state.x.size()) + " nodes, the model " +
                                  std::to_string(sol.state.x.size()));
    if (!(start->load_factor >= 0 && start->load_factor <= 1) ||
        !(start->step_size > 0 && start->step_size <= nominal) || start->step < 0)
      throw std::invalid_argument("restart: load factor must be in [0, 1] and step size in (0, " +
                                  format("%.6g", nominal) + "]");
    if (start->state.lambda.size() != model.num_multipliers())
      throw std::invalid_argument("restart: the saved state has " +
                                  std::to_string(start->state.lambda.size()) +
                                  " coupling multipliers, the model " +
                                  std::to_string(model.num_multipliers()));
    sol.state = start->state;
    lambda = start->load_factor;
    step = start->step_size;
    step_number = start->step;
    sol.result.steps = start->history;
    // Reactions of the saved state, in case no further step is needed.
    Eigen::VectorXd f_int;
    model.assemble_internal(sol.state, f_int, nullptr);
    last_residual = f_int - lambda * model.external_load();
  }
  // Interaction and coupling records of sol.state (one assembly without tangent, only
  // for models that have them); `records_current` says whether they belong to sol.state.
  std::vector<model::InteractionRecord> interaction_records;
  std::vector<model::CouplingRecord> coupling_records;
  bool records_current = false;
  bool interrupted = false;
  while (lambda < 1.0 - 1e-12) {
    if (options.stop_after_steps > 0 && step_number >= options.stop_after_steps) {
      interrupted = true;
      sol.result.status = "interrupted";
      sol.result.message = "stopped after step " + std::to_string(step_number) +
                           " (--stop-after-steps) at load factor " + format("%.6g", lambda) +
                           "; continue with --restart";
      log << sol.result.message << "\n";
      break;
    }
    const double target = std::min(1.0, lambda + step);
    log << "step " << step_number + 1 << "  load factor " << format("%.6g", target) << "  (step "
        << format("%.3g", target - lambda) << ")\n";
    const auto t0 = std::chrono::steady_clock::now();
    model::NodalState trial = sol.state;
    NewtonReport rep = newton.run(trial, target, model.prescribed_increment(lambda, target));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rep.outcome == Outcome::Converged) {
      ++step_number;
      lambda = target;
      sol.state = std::move(trial);
      last_residual = rep.residual;
      model::StepRecord rec;
      rec.step = step_number;
      rec.load_factor = lambda;
      rec.iterations = rep.iterations;
      rec.residual_norms = rep.residual_norms;
      rec.increment_norms = rep.increment_norms;
      rec.energy = rep.energy;
      rec.seconds = seconds;
      rec.reactions = model.reactions(last_residual);
      if (model.has_interactions()) {
        model.interaction_output(sol.state, interaction_records, coupling_records);
        for (const auto& r : interaction_records)
          rec.interactions.push_back(model::step_summary(r));
        for (const auto& r : coupling_records) rec.couplings.push_back(model::step_summary(r));
      }
      records_current = true;
      sol.result.steps.push_back(rec);
      log << "  converged in " << rep.iterations << " iterations, energy "
          << format("%.10g", rep.energy) << ", " << format("%.3f", seconds * 1e3) << " ms\n";
      if (on_step) on_step(rec, sol.state, lambda);
      cutbacks = 0;
      step = std::min(nominal, 2 * step);  // recover the nominal step after a cut-back
      continue;
    }
    log << "  failed: " << rep.reason << "\n";
    ++cutbacks;
    step *= 0.5;
    if (cutbacks > options.max_cutbacks || step < options.min_step) {
      sol.result.status = "failed";
      sol.result.message = "Newton failed at load factor " + format("%.6g", target) + " (" +
                           rep.reason + ") after " + std::to_string(cutbacks - 1) +
                           " cut-backs; last converged load factor " + format("%.6g", lambda) +
                           ". Largest residuals: " + newton.largest_residuals(rep.residual, 5);
      log << "error: " << sol.result.message << "\n";
      break;
    }
    log << "  cutting the step back to " << format("%.3g", step) << "\n";
  }
  sol.load_factor = lambda;
  sol.step_size = step;
  sol.result.reactions = model.reactions(last_residual);
  if (model.has_interactions()) {
    // No converged step in this call (a restart at its end, or a failing first step):
    // the records are those of the state the run ends in.
    if (!records_current)
      model.interaction_output(sol.state, interaction_records, coupling_records);
    sol.result.interactions = std::move(interaction_records);
    sol.result.couplings = std::move(coupling_records);
  }
  if (sol.result.status != "failed" && !interrupted) {
    sol.result.message = "converged to load factor 1 in " + std::to_string(step_number) + " steps";
  }
  return sol;
}

}  // namespace sectio::solve
