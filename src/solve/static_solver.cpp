#include "solve/static_solver.hpp"

#include "solve/linear_solver.hpp"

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
namespace {


std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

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

}  // namespace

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
  make_linear_solver(linear_solver);  // throws for an unknown name
}

StaticSolverOptions StaticSolverOptions::from(const model::SolverDefinition& d) {
  StaticSolverOptions o;
  o.load_steps = d.load_steps;
  o.max_iterations = d.max_iterations;
  o.residual_tolerance = d.residual_tolerance;
  o.increment_tolerance = d.increment_tolerance;
  o.max_cutbacks = d.max_cutbacks;
  o.min_step = d.min_step;
  o.linear_solver = d.linear_solver;
  return o;
}

namespace {

class Newton {
 public:
  Newton(const model::BeamModel& m, const StaticSolverOptions& o, std::ostream& log)
      : model_(m), opt_(o), log_(log), map_(m.constrained()),
        linear_(make_linear_solver(o.linear_solver)) {}

  // Iterates at load factor `lambda` from `state`; `prescribed` is the increment of the
  // constrained dofs, imposed in the first iteration together with the linearized response
  // of the free dofs (K_ff dx_f = -R_f - K_fc dx_c): a far better predictor than moving the
  // constrained nodes alone, which for prescribed rotations can wind the beam up.
  NewtonReport run(model::NodalState& state, double lambda, const Eigen::VectorXd& prescribed) {
    NewtonReport rep;
    const int nf = map_.num_free();
    Eigen::VectorXd f_int;
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd kfc_dxc(nf);  // K_fc dx_c, for the prescribed increment
    bool impose = prescribed.size() > 0 && prescribed.lpNorm<Eigen::Infinity>() > 0;
    model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& k) {
      for (std::size_t a = 0; a < dofs.size(); ++a) {
        const int fa = map_.free_of_global[dofs[a]];
        if (fa < 0) continue;
        for (std::size_t b = 0; b < dofs.size(); ++b) {
          const int fb = map_.free_of_global[dofs[b]];
          if (fb >= 0) {
            triplets.emplace_back(fa, fb, k(a, b));
          } else if (impose) {
            kfc_dxc(fa) += k(a, b) * prescribed(dofs[b]);
          }
        }
      }
    };
    const Eigen::VectorXd load = lambda * model_.external_load();
    double first_norm = -1;
    double last_increment = std::numeric_limits<double>::infinity();
    for (int it = 0;; ++it) {
      triplets.clear();
      kfc_dxc.setZero();
      try {
        rep.energy = model_.assemble_internal(state, f_int, &insert);
      } catch (const std::domain_error& e) {
        // Non-finite element output: the assembly names the beam and element.
        rep.reason = std::string(e.what()) + " at iteration " + std::to_string(it);
        return rep;
      }
      rep.residual = f_int - load;
      // Force rows (nodal dofs) and constraint rows (Lagrange multipliers of couplings,
      // whose residual is the constraint value, a length or an angle) are measured apart.
      Eigen::VectorXd r_free(nf), load_free = Eigen::VectorXd::Zero(nf);
      double reaction2 = 0, force2 = 0, constraint2 = 0;
      const int nodal = model_.num_nodal_dofs();
      for (int g = 0; g < model_.num_dofs(); ++g) {
        const int f = map_.free_of_global[g];
        if (f >= 0) {
          r_free(f) = rep.residual(g);
          if (g < nodal) {
            load_free(f) = load(g);
            force2 += rep.residual(g) * rep.residual(g);
          } else {
            constraint2 += rep.residual(g) * rep.residual(g);
          }
        } else {
          reaction2 += rep.residual(g) * rep.residual(g);
        }
      }
      // Scale: the applied load or the support reactions, whichever is larger; constraint
      // values relative to the characteristic length.
      const double ref = std::max({load_free.norm(), std::sqrt(reaction2), 1e-300});
      const double rnorm = std::max(std::sqrt(force2) / ref,
                                    std::sqrt(constraint2) / model_.characteristic_length());
      rep.residual_norms.push_back(rnorm);
      if (!std::isfinite(rnorm)) {
        rep.reason = "non-finite residual at iteration " + std::to_string(it);
        return rep;
      }
      log_ << "    iter " << it << "  |R|/ref = " << format("%.3e", rnorm);
      if (it > 0) log_ << "  |dx|/L = " << format("%.3e", last_increment);
      log_ << "\n";
      // An increment at round-off level cannot change the state any more: the residual
      // left is the floating-point noise of the internal forces (e.g. EA * 1e-16), which
      // may exceed a tight tolerance when the applied load is small.
      const bool roundoff = it > 0 && last_increment <= 1e-14;
      const bool small_residual =
          rnorm <= opt_.residual_tolerance || r_free.norm() == 0.0 || roundoff;
      if (!impose && small_residual && (it == 0 || last_increment <= opt_.increment_tolerance)) {
        if (roundoff && rnorm > opt_.residual_tolerance) {
          log_ << "    (residual at round-off level: increment below 1e-14)\n";
        }
        rep.outcome = Outcome::Converged;
        rep.iterations = it;
        return rep;
      }
      if (first_norm < 0) first_norm = rnorm;
      if (it >= opt_.max_iterations) {
        rep.reason = "no convergence in " + std::to_string(opt_.max_iterations) + " iterations";
        return rep;
      }
      if (it > 2 && rnorm > 1e6 * std::max(first_norm, 1.0)) {
        rep.reason = "residual diverging";
        return rep;
      }
      Eigen::SparseMatrix<double> k(nf, nf);
      k.setFromTriplets(triplets.begin(), triplets.end());
      if (!linear_->factorize(k)) {
        rep.reason = "singular tangent (is the structure supported against rigid motion?)";
        return rep;
      }
      const Eigen::VectorXd dx_free = linear_->solve(impose ? Eigen::VectorXd(-r_free - kfc_dxc)
                                                       : Eigen::VectorXd(-r_free));
      Eigen::VectorXd dx = Eigen::VectorXd::Zero(model_.num_dofs());
      if (impose) dx = prescribed;
      impose = false;
      for (int f = 0; f < nf; ++f) dx(map_.global_of_free[f]) = dx_free(f);
      // Increment of the nodal dofs only (multipliers are forces, not lengths).
      double dx2 = 0;
      for (int f = 0; f < nf; ++f)
        if (map_.global_of_free[f] < nodal) dx2 += dx_free(f) * dx_free(f);
      last_increment = std::sqrt(dx2) / model_.characteristic_length();
      // The plain norm overflows for entries above ~1e154; only then take the scaled one,
      // so that a huge but finite increment reaches the element, which names itself.
      if (!std::isfinite(last_increment) && dx_free.allFinite())
        last_increment = dx_free.stableNorm() / model_.characteristic_length();
      rep.increment_norms.push_back(last_increment);
      if (!std::isfinite(last_increment)) {
        rep.reason = "non-finite increment at iteration " + std::to_string(it) + " (" +
                     nonfinite_dofs(dx) + ")";
        return rep;
      }
      model::BeamModel::update(state, dx);
    }
  }

  // The first few dofs of v that are NaN/inf, e.g. "beam 'b' node 3 ux".
  std::string nonfinite_dofs(const Eigen::VectorXd& v) const {
    std::ostringstream s;
    int shown = 0;
    for (int g = 0; g < v.size() && shown < 3; ++g) {
      if (std::isfinite(v(g))) continue;
      s << (shown++ ? ", " : "") << model_.describe_dof(g);
    }
    return s.str();
  }

  // "beam 'b' node 3 rz (1.2e+03)" for the largest free residual entries.
  std::string largest_residuals(const Eigen::VectorXd& residual, int count) const {
    std::vector<int> idx;
    for (int g = 0; g < residual.size(); ++g) {
      if (map_.free_of_global[g] >= 0) idx.push_back(g);
    }
    const int n = std::min<int>(count, static_cast<int>(idx.size()));
    auto mag = [&](int g) {
      const double v = std::abs(residual(g));
      return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
    };
    std::partial_sort(idx.begin(), idx.begin() + n, idx.end(),
                      [&](int a, int b) { return mag(a) > mag(b); });
    std::ostringstream s;
    if (n == 0) return "none available (no finite residual was assembled in this step)";
    for (int i = 0; i < n; ++i) {
      if (i) s << ", ";
      s << model_.describe_dof(idx[i]) << " ("
        << format("%.3e", residual(idx[i])) << ")";
    }
    return s.str();
  }

 private:
  const model::BeamModel& model_;
  const StaticSolverOptions& opt_;
  std::ostream& log_;
  DofMap map_;
  std::unique_ptr<LinearSolver> linear_;
};

}  // namespace

StaticSolution solve_static(const model::BeamModel& model, const StaticSolverOptions& options,
                            std::ostream& log, const StepObserver& on_step,
                            const RestartPoint* start) {
  options.validate();
  StaticSolution sol;
  sol.state = model.reference_state();
  Newton newton(model, options, log);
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
