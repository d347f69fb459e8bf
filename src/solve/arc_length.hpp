#pragma once
// Path following by the arc-length method: the load factor lambda becomes an unknown and
// each step advances a fixed distance Delta s along the equilibrium path in (u, lambda)
// space (Riks; Crisfield's spherical constraint), so that limit points in load or in
// prescribed displacement (snap-through, snap-back, e.g. the snap-off of an adhering fiber)
// are passed instead of stopping Newton there. An optional alternative to the load-stepping
// Newton of solve/static_solver.hpp, with the same model interface and the same results
// (StaticSolution, StepObserver).
//
// The load factor scales the dead loads and the prescribed displacements alike:
//   r(u, lambda) = f_int(u, x_c(lambda)) - lambda f_ext,   x_c(lambda) = x_c0 + lambda u_c,
// so for displacement control the arc-length steps follow the prescribed displacement
// through its turning points (the reaction is then read off the constrained rows).
// Constraint per step: |Delta u|^2 + psi^2 Delta lambda^2 = Delta s^2, with |.| over the
// translational free dofs (rotations and coupling multipliers have other units) and psi a
// length per unit load factor (see ArcLengthOptions::load_scale).
#include <functional>
#include <optional>
#include <iosfwd>
#include <string>

#include "model/beam_model.hpp"
#include "solve/linear_solver.hpp"
#include "solve/stepping.hpp"

namespace sectio::solve {

struct ArcLengthOptions {
  // First step: load-factor increment of the predictor; sets the first arc length Delta s0.
  double initial_step = 0.01;
  // Bounds on the arc length relative to Delta s0, and the number of corrector iterations
  // the step-size control aims at (Delta s *= sqrt(target / iterations), at most doubled).
  double max_arc_ratio = 10.0;
  double min_arc_ratio = 1e-4;
  int target_iterations = 5;
  int max_iterations = 25;             // corrector iterations per step
  int max_steps = 1000;                // path steps before giving up
  int max_cutbacks = 10;               // successive halvings of a failing step
  double residual_tolerance = 1e-8;    // as StaticSolverOptions
  double increment_tolerance = 1e-10;  // on |du| / characteristic length
  // psi: length per unit load factor in the constraint. 0 = the norm of the prescribed
  // translations at load factor 1, or the characteristic length without any.
  double load_scale = 0;
  // The run ends, converged, at this load factor (the last step lands on it exactly, with
  // lambda held fixed). The path may pass below it and come back (snap-back).
  double final_load_factor = 1.0;
  LinearSolverSettings linear_solver;  // see solve/linear_solver.hpp
  // Displacement control (Batoz & Dhatt): instead of the sphere, the increment of the free
  // global dof `control_dof` is the step's arc length (its sign kept from the first step);
  // -1 = the spherical constraint. With `control_until` the path ends, converged, when the
  // displacement of that dof reaches it (the last step lands on it).
  int control_dof = -1;
  std::optional<double> control_until;
  // Predictor of the spherical constraint (issue 16.4): None (the default, and what
  // solver.predictor leaves) takes the tangent, oriented along the last step. Extrapolate
  // continues the last converged step (free dofs on the manifold, load factor, both scaled
  // to the arc length, so the predictor lies on the sphere) without a factorization at the
  // converged point: 20 % less CPU on snap_in, but on the shallow arch it halves the arc
  // lengths after the limit point (136 steps instead of 74) and the path ends elsewhere, so
  // it is not used by model files yet. The first step of a phase, a landing on
  // final_load_factor and displacement control take the tangent in any case.
  Predictor predictor = Predictor::None;
  // Divergence guard of the corrector (as NewtonOptions).
  double divergence_growth = 1e3;
  double max_increment = 0;
  // sectio run --stop-after-steps: stop with status "interrupted" at this step (0 = never).
  int stop_after_steps = 0;
  // Optional end of the path before final_load_factor, asked after every converged point
  // (after on_step): true ends the run with status "stopped" (e.g. once a branch of
  // interest has been traced).
  std::function<bool(const model::NodalState&, double load_factor)> stop_when;
  // Throws std::invalid_argument naming the offending option.
  void validate() const;
};

// Follows the equilibrium path from the reference state (lambda = 0) until lambda reaches
// final_load_factor (status "converged") or stop_when says so ("stopped"). Never throws for a
// failing corrector: status "failed" (after the cut-backs, or max_steps) with a message, and
// `state` the last converged point. Each converged point is passed to `on_step`
// (StepRecord::load_factor = lambda of the point, which may decrease along the path).
// StaticSolution::step_size is the next arc length.
StaticSolution solve_arc_length(const model::BeamModel& model, const ArcLengthOptions& options,
                                std::ostream& log, const StepObserver& on_step = {});

// One arc-length phase of a static run (solve/static_solver.cpp): follows the path of
// `phase` from `at` (state, load factor of the phase, step count, arc lengths and the last
// direction; updated to the last converged point), recording each converged point. The
// phase's interaction strengths must not change (start.strengths == end.strengths).
// Returns the status: "converged" (the phase's end reached), "stopped", "interrupted" or
// "failed", with `message`; `last_residual` is the residual of `at.state`.
std::string follow_path(const model::BeamModel& model, const ArcLengthOptions& options,
                        const PhasePlan& phase, RestartPoint& at, StepRecorder& recorder,
                        Eigen::VectorXd& last_residual, std::string& message, std::ostream& log);

}  // namespace sectio::solve
