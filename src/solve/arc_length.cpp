#include "solve/arc_length.hpp"

#include "solve/stop.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "solve/linear_solver.hpp"
#include "solve/sparse_assembler.hpp"

namespace sectio::solve {
namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// The model seen as r(u_f, lambda) on its free dofs for one phase: residual, tangent K_ff and
// the load vector of the load factor, q = -dr/dlambda = df_ext,f - K_fc u_c (the phase's
// change of the dead loads and of the prescribed displacements per unit load factor).
class PathSystem {
 public:
  PathSystem(const model::BeamModel& m, const ArcLengthOptions& o, const PhasePlan& phase)
      : model_(m), map_(m.constrained()), assembler_(map_.num_free()),
        linear_(make_linear_solver(o.linear_solver)) {
    if (phase.uniform) {
      u_c_ = m.prescribed_increment(0.0, 1.0);
      df_ = m.external_load();
      f0_ = Eigen::VectorXd::Zero(m.num_dofs());
    } else {
      u_c_ = m.prescribed_increment(phase.start, phase.end);
      f0_ = m.external_load(phase.start);
      df_ = m.external_load(phase.end) - f0_;
      strengths_ = phase.start.strengths;
    }
    uniform_ = phase.uniform;
    const int nf = num_free();
    translational_.assign(nf, false);
    for (int f = 0; f < nf; ++f) {
      const int g = map_.global_of_free[f];
      translational_[f] = g < m.num_nodal_dofs() && g % 6 < 3;
    }
    double prescribed2 = 0;
    for (int g = 0; g < m.num_nodal_dofs(); ++g)
      if (map_.free_of_global[g] < 0 && g % 6 < 3) prescribed2 += u_c_(g) * u_c_(g);
    psi_ = o.load_scale > 0  ? o.load_scale
           : prescribed2 > 0 ? std::sqrt(prescribed2)
                             : m.characteristic_length();
    if (o.control_dof >= 0) {
      control_ = map_.free_of_global.at(o.control_dof);
      if (control_ < 0)
        throw std::invalid_argument("arc length: the control dof " + m.describe_dof(o.control_dof) +
                                    " is constrained (supported or prescribed)");
    }
  }

  int num_free() const { return map_.num_free(); }
  double psi() const { return psi_; }
  int control() const { return control_; }  // free index of the control dof, -1 = none
  const std::vector<double>* strengths() const { return uniform_ ? nullptr : &strengths_; }

  struct Evaluation {
    bool ok = false;
    std::string reason;
    double rnorm = 0, energy = 0;
    Eigen::VectorXd residual;  // full (num_dofs), for reactions
    Eigen::VectorXd r_free;
  };

  // Residual and tangent at (state, lambda); the tangent is kept for factorize().
  Evaluation evaluate(const model::NodalState& state, double lambda) {
    Evaluation e;
    const int nf = num_free();
    assembler_.begin();
    kfc_uc_ = Eigen::VectorXd::Zero(nf);
    std::vector<int> free;
    model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& k) {
      free.resize(dofs.size());
      for (std::size_t a = 0; a < dofs.size(); ++a) free[a] = map_.free_of_global[dofs[a]];
      assembler_.add(free, k);
      for (std::size_t a = 0; a < dofs.size(); ++a) {
        if (free[a] < 0) continue;
        for (std::size_t b = 0; b < dofs.size(); ++b)
          if (free[b] < 0) kfc_uc_(free[a]) += k(a, b) * u_c_(dofs[b]);
      }
    };
    Eigen::VectorXd f_int;
    try {
      e.energy = model_.assemble_internal(state, f_int, &insert, strengths());
    } catch (const std::domain_error& ex) {
      e.reason = ex.what();
      return e;
    }
    const Eigen::VectorXd load = uniform_ ? Eigen::VectorXd(lambda * df_)
                                          : Eigen::VectorXd(f0_ + lambda * df_);
    e.residual = f_int - load;
    e.r_free.resize(nf);
    for (int f = 0; f < nf; ++f) e.r_free(f) = e.residual(map_.global_of_free[f]);
    e.rnorm = residual_norm(model_, map_, e.residual, load);
    if (!std::isfinite(e.rnorm)) {
      e.reason = "non-finite residual";
      return e;
    }
    q_ = Eigen::VectorXd(nf);
    for (int f = 0; f < nf; ++f) q_(f) = df_(map_.global_of_free[f]) - kfc_uc_(f);
    e.ok = true;
    return e;
  }

  // Factorizes the tangent of the last evaluation.
  bool factorize() { return linear_->factorize(assembler_.finish()); }
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const { return linear_->solve(rhs); }
  const Eigen::VectorXd& q() const { return q_; }

  // Inner product of the constraint: translational free dofs only.
  double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    double s = 0;
    for (int f = 0; f < num_free(); ++f)
      if (translational_[f]) s += a(f) * b(f);
    return s;
  }
  // Norm of the nodal part of a free increment over the characteristic length (the
  // Newton's increment measure), and its largest translation.
  double increment_norm(const Eigen::VectorXd& du, double* largest = nullptr) const {
    double s = 0, big = 0;
    for (int f = 0; f < num_free(); ++f) {
      const int g = map_.global_of_free[f];
      if (g >= model_.num_nodal_dofs()) continue;
      s += du(f) * du(f);
      if (g % 6 < 3) big = std::max(big, std::abs(du(f)));
    }
    if (largest) *largest = big / model_.characteristic_length();
    return std::sqrt(s) / model_.characteristic_length();
  }
  // Full increment: free dofs du, prescribed dofs dlambda * u_c.
  Eigen::VectorXd expand(const Eigen::VectorXd& du, double dlambda) const {
    Eigen::VectorXd dx = dlambda * u_c_;
    for (int f = 0; f < num_free(); ++f) dx(map_.global_of_free[f]) = du(f);
    return dx;
  }

 private:
  const model::BeamModel& model_;
  DofMap map_;
  SparseAssembler assembler_;
  std::unique_ptr<LinearSolver> linear_;
  std::vector<bool> translational_;
  Eigen::VectorXd u_c_, kfc_uc_, q_, f0_, df_;
  std::vector<double> strengths_;
  bool uniform_ = true;
  double psi_ = 1;
  int control_ = -1;
};

}  // namespace

void ArcLengthOptions::validate() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("arc-length option ") + what);
  };
  need(std::isfinite(initial_step) && initial_step > 0, "initial_step must be positive");
  need(std::isfinite(max_arc_ratio) && max_arc_ratio >= 1, "max_arc_ratio must be >= 1");
  need(std::isfinite(min_arc_ratio) && min_arc_ratio > 0 && min_arc_ratio <= 1,
       "min_arc_ratio must be in (0, 1]");
  need(target_iterations >= 1, "target_iterations must be >= 1");
  need(max_iterations >= 1, "max_iterations must be >= 1");
  need(max_steps >= 1, "max_steps must be >= 1");
  need(max_cutbacks >= 0, "max_cutbacks must be >= 0");
  need(residual_tolerance > 0 && std::isfinite(residual_tolerance),
       "residual_tolerance must be positive");
  need(increment_tolerance > 0 && std::isfinite(increment_tolerance),
       "increment_tolerance must be positive");
  need(load_scale >= 0 && std::isfinite(load_scale), "load_scale must be >= 0");
  need(std::isfinite(final_load_factor) && final_load_factor > 0,
       "final_load_factor must be positive");
  need(!control_until || control_dof >= 0, "control_until needs a control dof");
  need(!control_until || std::isfinite(*control_until), "control_until must be finite");
  need(std::isfinite(divergence_growth) && divergence_growth > 1,
       "divergence_growth must be > 1");
  need(std::isfinite(max_increment) && max_increment >= 0, "max_increment must be >= 0");
  need(stop_after_steps >= 0, "stop_after_steps must be >= 0");
  solve::validate(linear_solver);  // throws for an unknown name or a bad PETSc setting
}

std::string follow_path(const model::BeamModel& model, const ArcLengthOptions& opt,
                        const PhasePlan& phase, RestartPoint& at, StepRecorder& recorder,
                        Eigen::VectorXd& last_residual, std::string& message, std::ostream& log) {
  PathSystem sys(model, opt, phase);
  const double psi = sys.psi(), psi2 = psi * psi;
  const int nf = sys.num_free();
  const int control = sys.control();
  const std::string where = phase.name.empty() ? "" : " (phase '" + phase.name + "')";
  double& lambda = at.load_factor;
  double ds = at.step_size, &ds0 = at.arc0;
  if (at.direction.size() != nf) {
    at.direction = Eigen::VectorXd::Zero(nf);
    at.direction_load = 0;
  }
  Eigen::VectorXd& prev_du = at.direction;  // last converged step increment
  double& prev_dl = at.direction_load;
  double& sign = at.control_sign;           // displacement control: direction of the dof
  int steps_here = 0, cutbacks = 0;
  PathSystem::Evaluation at_state = sys.evaluate(at.state, lambda);
  if (!at_state.ok) {
    message = "arc length" + where + ": the start state cannot be assembled: " + at_state.reason;
    return "failed";
  }
  last_residual = at_state.residual;
  // Displacement of the control dof (state minus reference).
  auto control_value = [&](const model::NodalState& st) {
    const int g = opt.control_dof;
    if (g < 0) return 0.0;
    const int node = g / 6, d = g % 6;
    if (d < 3) return st.x[node](d) - model.reference_positions()[node](d);
    const Eigen::AngleAxisd aa(st.q[node] * model.reference_rotations()[node].conjugate());
    return (aa.angle() * aa.axis())(d - 3);
  };
  bool tangent_current = true;  // the system holds the tangent at the converged state
  const double end = opt.final_load_factor;
  auto reached_end = [&] {
    if (opt.control_until && control >= 0)
      return std::abs(control_value(at.state) - *opt.control_until) <=
             1e-12 * std::max(1.0, std::abs(*opt.control_until));
    return lambda >= end - 1e-12;
  };
  while (!reached_end()) {
    message = stop_between_steps(at.step, opt.stop_after_steps,
                                 " at load factor " + format("%.6g", lambda) + where);
    if (!message.empty()) {
      log << message << "\n";
      at.step_size = ds;
      return "interrupted";
    }
    if (steps_here >= opt.max_steps) {
      message = "arc length" + where + ": " + std::to_string(opt.max_steps) +
                " steps without reaching load factor " + format("%.6g", end) +
                "; last load factor " + format("%.6g", lambda);
      log << "error: " << message << "\n";
      return "failed";
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!tangent_current) at_state = sys.evaluate(at.state, lambda);
    tangent_current = false;
    std::string reason;
    model::NodalState trial = at.state;
    Eigen::VectorXd Du;
    double Dl = 0;
    bool fixed = false;    // landing on the final load factor with lambda held
    bool landing = false;  // landing on control_until
    int it = 0;
    bool converged = false, interrupted = false;
    PathSystem::Evaluation e;
    std::vector<double> rnorms, inorms;
    double target_control = 0;  // displacement control: the step's increment of the dof
    // Extrapolation: the last step scaled to this arc length (it satisfies the constraint,
    // whose norm is that of the last step's translations and load factor).
    const double scale = at.previous_size > 0 ? ds / at.previous_size : 0;
    const bool extrapolate = opt.predictor == Predictor::Extrapolate && control < 0 &&
                             ds0 > 0 && scale > 0 && prev_du.size() == nf &&
                             lambda + scale * prev_dl <= end;
    if (extrapolate && at_state.ok) {
      Du = scale * prev_du;
      Dl = scale * prev_dl;
      model::BeamModel::update(
          trial, extrapolated_increment(at.previous, at.state, scale, model.constrained(),
                                        sys.expand(Eigen::VectorXd::Zero(nf), Dl)));
    }
    if (!at_state.ok || (!extrapolate && !sys.factorize())) {
      reason = at_state.ok ? "singular tangent at the converged state" : at_state.reason;
    } else {
      if (!extrapolate) {
        // Predictor: tangent direction (b, 1), oriented along the previous step.
        const Eigen::VectorXd b = sys.solve(sys.q());
        const double tangent_len = std::sqrt(sys.dot(b, b) + psi2);
        double dl;
        if (control >= 0) {
          // Displacement control: the dof moves by ds per step, in the direction of the first.
          if (ds0 == 0) {
            dl = opt.initial_step;
            ds = ds0 = std::abs(dl * b(control));
            sign = dl * b(control) >= 0 ? 1 : -1;
            if (ds0 == 0) {
              reason = "the control dof does not move with the load factor at the start";
              dl = 0;
            }
          }
          target_control = sign * ds;
          if (opt.control_until) {
            const double now = control_value(at.state), left = *opt.control_until - now;
            if (std::abs(left) <= ds || left * sign < 0) {
              target_control = left;
              landing = true;
            }
          }
          dl = b(control) != 0 ? target_control / b(control) : 0;
        } else if (steps_here == 0 && ds0 == 0) {
          dl = opt.initial_step;
          ds = ds0 = dl * tangent_len;
        } else {
          dl = ds / tangent_len;
          if (sys.dot(b, prev_du) + psi2 * prev_dl < 0) dl = -dl;
        }
        if (!opt.control_until && lambda + dl > end) {
          fixed = true;
          dl = end - lambda;
        }
        Du = dl * b;
        Dl = dl;
        model::BeamModel::update(trial, sys.expand(Du, Dl));
      }
      double last_inc = std::numeric_limits<double>::infinity(), first = -1;
      double norms[3] = {0, 0, 0}, incs[2] = {last_inc, last_inc};
      for (it = 0; reason.empty(); ++it) {
        if (stop_requested()) {
          interrupted = true;  // the step is given up; the loop stops above
          break;
        }
        e = sys.evaluate(trial, lambda + Dl);
        if (!e.ok) {
          reason = e.reason + " at iteration " + std::to_string(it);
          break;
        }
        rnorms.push_back(e.rnorm);
        log << "    iter " << it << "  |R|/ref = " << format("%.3e", e.rnorm);
        if (it > 0) log << "  |du|/L = " << format("%.3e", last_inc);
        log << "\n";
        norms[2] = norms[1];
        norms[1] = norms[0];
        norms[0] = e.rnorm;
        const bool roundoff = it > 0 && last_inc <= 1e-14;
        const bool stalled = at_roundoff_floor(it, norms, incs, opt.residual_tolerance,
                                               opt.increment_tolerance);
        if ((e.rnorm <= opt.residual_tolerance || roundoff || stalled) &&
            (it == 0 || last_inc <= opt.increment_tolerance || stalled)) {
          converged = true;
          break;
        }
        if (first < 0) first = std::max(e.rnorm, 1.0);
        if (it >= opt.max_iterations) {
          reason = "no convergence in " + std::to_string(opt.max_iterations) + " iterations";
          break;
        }
        if (diverging(it, norms, first, opt.divergence_growth)) {
          reason = "residual diverging (" + format("%.3g", e.rnorm / first) +
                   " x its start at iteration " + std::to_string(it) + ")";
          break;
        }
        if (!sys.factorize()) {
          reason = "singular tangent";
          break;
        }
        const Eigen::VectorXd a = sys.solve(-e.r_free);
        double dlam = 0;
        Eigen::VectorXd du = a;
        if (control >= 0) {
          // The control dof keeps the step's increment: (Du + a + dlam bq)_c = target.
          const Eigen::VectorXd bq = sys.solve(sys.q());
          if (bq(control) == 0) {
            reason = "the control dof does not move with the load factor (a limit point of "
                     "the controlled displacement)";
            break;
          }
          dlam = (target_control - Du(control) - a(control)) / bq(control);
          du = a + dlam * bq;
        } else if (!fixed) {
          // Corrector on the sphere |Du + du|^2 + psi^2 (Dl + dlam)^2 = ds^2 with
          // du = a + dlam b (Crisfield): the root closer to the current increment.
          const Eigen::VectorXd bq = sys.solve(sys.q());
          const Eigen::VectorXd w = Du + a;
          const double A = sys.dot(bq, bq) + psi2;
          const double B = 2 * sys.dot(w, bq) + 2 * psi2 * Dl;
          const double C = sys.dot(w, w) + psi2 * Dl * Dl - ds * ds;
          const double disc = B * B - 4 * A * C;
          if (disc < 0) {
            dlam = -B / (2 * A);  // closest point to the sphere along the line
          } else {
            const double sq = std::sqrt(disc);
            const double r1 = (-B + sq) / (2 * A), r2 = (-B - sq) / (2 * A);
            auto align = [&](double r) { return sys.dot(w + r * bq, Du) + psi2 * (Dl + r) * Dl; };
            dlam = align(r1) >= align(r2) ? r1 : r2;
          }
          du = a + dlam * bq;
        }
        Du += du;
        Dl += dlam;
        double largest = 0;
        incs[1] = incs[0];
        last_inc = sys.increment_norm(du, &largest);
        incs[0] = last_inc;
        inorms.push_back(last_inc);
        if (!std::isfinite(last_inc) || !std::isfinite(Dl)) {
          reason = "non-finite increment at iteration " + std::to_string(it);
          break;
        }
        if (opt.max_increment > 0 && largest > opt.max_increment) {
          reason = "increment too large at iteration " + std::to_string(it) + " (a translation of " +
                   format("%.3g", largest) + " x the characteristic length)";
          break;
        }
        model::BeamModel::update(trial, sys.expand(du, dlam));
      }
    }
    // A converged step goes on along the path: an increment that points straight back
    // against the last step's (cosine below -0.9 in the arc-length metric) means the
    // corrector found the sphere's other intersection with the path, the point just left,
    // and the path would be traced backwards from there (seen in the snap-in example past
    // its limit point with UMFPACK's round-off: cosine -1.000, then a run to load factor -4).
    // A shorter arc length finds the point ahead. Sharp but real turns of the path stay
    // (the section-beam pull-off turns at snap-off C with cosine -0.56).
    if (converged && control < 0 && !fixed) {
      const double along = sys.dot(Du, prev_du) + psi2 * Dl * prev_dl;
      const double cosine =
          along / std::sqrt((sys.dot(Du, Du) + psi2 * Dl * Dl) *
                            (sys.dot(prev_du, prev_du) + psi2 * prev_dl * prev_dl));
      if (cosine < -0.9) {
        converged = false;
        reason = "the corrector went back along the path (the increment points straight back "
                 "against the last step's: cosine " + format("%.3f", cosine) + ")";
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (converged) {
      ++at.step;
      ++steps_here;
      lambda = fixed ? end : lambda + Dl;
      at.previous = std::move(at.state);
      at.previous_size = ds;
      at.state = std::move(trial);
      at_state = e;
      tangent_current = true;
      last_residual = e.residual;
      prev_du = Du;
      prev_dl = Dl;
      model::StepRecord rec;
      rec.step = at.step;
      rec.load_factor = lambda;
      rec.phase = phase.name;
      rec.method = "arc_length";
      if (control >= 0) rec.control = control_value(at.state);
      rec.iterations = it;
      rec.residual_norms = rnorms;
      rec.increment_norms = inorms;
      rec.energy = e.energy;
      rec.seconds = seconds;
      log << "step " << at.step << "  load factor " << format("%.6g", lambda) << "  (d "
          << format("%.3g", Dl) << ", arc " << format("%.3g", ds) << ") converged in " << it
          << " iterations, energy " << format("%.10g", e.energy) << "\n";
      recorder.converged(std::move(rec), at.state, &last_residual, sys.strengths());
      if (opt.stop_when && opt.stop_when(at.state, lambda)) {
        message = "arc length stopped by its stop condition at load factor " +
                  format("%.6g", lambda) + " after " + std::to_string(at.step) + " steps";
        log << message << "\n";
        at.step_size = ds;
        return "stopped";
      }
      if (landing) break;
      cutbacks = 0;
      const double grow = std::min(2.0, std::sqrt(double(opt.target_iterations) / std::max(1, it)));
      ds = std::clamp(ds * grow, opt.min_arc_ratio * ds0, opt.max_arc_ratio * ds0);
      at.step_size = ds;
      recorder.checkpoint(at);
      continue;
    }
    if (interrupted) continue;
    log << "  step failed at load factor " << format("%.6g", lambda + Dl) << ": " << reason << "\n";
    ++cutbacks;
    ds *= 0.5;
    if (ds0 == 0 || cutbacks > opt.max_cutbacks || ds < opt.min_arc_ratio * ds0 * (1 - 1e-12)) {
      message = "arc length failed after load factor " + format("%.6g", lambda) + where + " (" +
                reason + ") after " + std::to_string(cutbacks - 1) +
                " cut-backs of the arc length";
      log << "error: " << message << "\n";
      at.step_size = ds;
      return "failed";
    }
    log << "  cutting the arc length back to " << format("%.3g", ds) << "\n";
  }
  at.step_size = ds;
  message = "arc length reached " +
            (opt.control_until && control >= 0
                 ? "the controlled displacement " + format("%.6g", *opt.control_until)
                 : "load factor " + format("%.6g", lambda)) +
            where + " in " + std::to_string(steps_here) + " steps";
  return "converged";
}

StaticSolution solve_arc_length(const model::BeamModel& model, const ArcLengthOptions& opt,
                                std::ostream& log, const StepObserver& on_step) {
  opt.validate();
  StaticSolution sol;
  PhasePlan phase;
  phase.method = PhasePlan::Method::ArcLength;
  RestartPoint at;
  at.state = model.reference_state();
  StepRecorder recorder(model, sol.result, on_step);
  Eigen::VectorXd last_residual = Eigen::VectorXd::Zero(model.num_dofs());
  std::string message;
  const std::string status =
      follow_path(model, opt, phase, at, recorder, last_residual, message, log);
  sol.result.status = status;
  sol.result.message = message;
  recorder.finish(at.state, last_residual, nullptr);
  sol.state = std::move(at.state);
  sol.load_factor = at.load_factor;
  sol.step_size = at.step_size;
  at.state = {};
  sol.next = std::move(at);
  return sol;
}

}  // namespace sectio::solve
