#include "solve/arc_length.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "solve/linear_solver.hpp"

namespace sectio::solve {
namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// The model seen as r(u_f, lambda) on its free dofs: residual, tangent K_ff and the load
// vector of the load factor, q = -dr/dlambda = f_ext,f - K_fc u_c (dead loads and the
// prescribed displacements u_c per unit load factor).
class PathSystem {
 public:
  PathSystem(const model::BeamModel& m, const ArcLengthOptions& o)
      : model_(m), linear_(make_linear_solver(o.linear_solver)) {
    const auto& constrained = m.constrained();
    free_of_global_.assign(constrained.size(), -1);
    for (std::size_t g = 0; g < constrained.size(); ++g)
      if (!constrained[g]) {
        free_of_global_[g] = int(global_of_free_.size());
        global_of_free_.push_back(int(g));
      }
    u_c_ = m.prescribed_increment(0.0, 1.0);
    const int nf = num_free();
    translational_.assign(nf, false);
    for (int f = 0; f < nf; ++f) {
      const int g = global_of_free_[f];
      translational_[f] = g < m.num_nodal_dofs() && g % 6 < 3;
    }
    double prescribed2 = 0;
    for (int g = 0; g < m.num_nodal_dofs(); ++g)
      if (constrained[g] && g % 6 < 3) prescribed2 += u_c_(g) * u_c_(g);
    psi_ = o.load_scale > 0  ? o.load_scale
           : prescribed2 > 0 ? std::sqrt(prescribed2)
                             : m.characteristic_length();
  }

  int num_free() const { return int(global_of_free_.size()); }
  double psi() const { return psi_; }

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
    triplets_.clear();
    kfc_uc_ = Eigen::VectorXd::Zero(nf);
    model::MatrixInserter insert = [&](const std::vector<int>& dofs, const Eigen::MatrixXd& k) {
      for (std::size_t a = 0; a < dofs.size(); ++a) {
        const int fa = free_of_global_[dofs[a]];
        if (fa < 0) continue;
        for (std::size_t b = 0; b < dofs.size(); ++b) {
          const int fb = free_of_global_[dofs[b]];
          if (fb >= 0)
            triplets_.emplace_back(fa, fb, k(a, b));
          else
            kfc_uc_(fa) += k(a, b) * u_c_(dofs[b]);
        }
      }
    };
    Eigen::VectorXd f_int;
    try {
      e.energy = model_.assemble_internal(state, f_int, &insert);
    } catch (const std::domain_error& ex) {
      e.reason = ex.what();
      return e;
    }
    const Eigen::VectorXd load = lambda * model_.external_load();
    e.residual = f_int - load;
    // Norms as in the load-stepping Newton: force rows against the applied load or the
    // reactions, constraint rows (coupling multipliers) against the characteristic length.
    e.r_free.resize(nf);
    double load2 = 0, reaction2 = 0, force2 = 0, constraint2 = 0;
    const int nodal = model_.num_nodal_dofs();
    for (int g = 0; g < model_.num_dofs(); ++g) {
      const int f = free_of_global_[g];
      const double r = e.residual(g);
      if (f < 0) {
        reaction2 += r * r;
        continue;
      }
      e.r_free(f) = r;
      if (g < nodal) {
        force2 += r * r;
        load2 += load(g) * load(g);
      } else {
        constraint2 += r * r;
      }
    }
    const double ref = std::max({std::sqrt(load2), std::sqrt(reaction2), 1e-300});
    e.rnorm =
        std::max(std::sqrt(force2) / ref, std::sqrt(constraint2) / model_.characteristic_length());
    if (!std::isfinite(e.rnorm)) {
      e.reason = "non-finite residual";
      return e;
    }
    q_ = Eigen::VectorXd(nf);
    const Eigen::VectorXd& fext = model_.external_load();
    for (int f = 0; f < nf; ++f) q_(f) = fext(global_of_free_[f]) - kfc_uc_(f);
    e.ok = true;
    return e;
  }

  // Factorizes the tangent of the last evaluation.
  bool factorize() {
    Eigen::SparseMatrix<double> k(num_free(), num_free());
    k.setFromTriplets(triplets_.begin(), triplets_.end());
    return linear_->factorize(k);
  }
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
  // Newton's increment measure).
  double increment_norm(const Eigen::VectorXd& du) const {
    double s = 0;
    for (int f = 0; f < num_free(); ++f)
      if (global_of_free_[f] < model_.num_nodal_dofs()) s += du(f) * du(f);
    return std::sqrt(s) / model_.characteristic_length();
  }
  // Full increment: free dofs du, prescribed dofs dlambda * u_c.
  Eigen::VectorXd expand(const Eigen::VectorXd& du, double dlambda) const {
    Eigen::VectorXd dx = dlambda * u_c_;
    for (int f = 0; f < num_free(); ++f) dx(global_of_free_[f]) = du(f);
    return dx;
  }

 private:
  const model::BeamModel& model_;
  std::unique_ptr<LinearSolver> linear_;
  std::vector<int> free_of_global_, global_of_free_;
  std::vector<bool> translational_;
  Eigen::VectorXd u_c_, kfc_uc_, q_;
  std::vector<Eigen::Triplet<double>> triplets_;
  double psi_ = 1;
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
  solve::validate(linear_solver);  // throws for an unknown name or a bad PETSc setting
}

StaticSolution solve_arc_length(const model::BeamModel& model, const ArcLengthOptions& opt,
                                std::ostream& log, const StepObserver& on_step) {
  opt.validate();
  StaticSolution sol;
  sol.state = model.reference_state();
  PathSystem sys(model, opt);
  const double psi = sys.psi(), psi2 = psi * psi;
  const int nf = sys.num_free();
  double lambda = 0, ds = 0, ds0 = 0;
  Eigen::VectorXd prev_du = Eigen::VectorXd::Zero(nf);  // last converged step increment
  double prev_dl = 0;
  int step_number = 0, cutbacks = 0;
  PathSystem::Evaluation at_state = sys.evaluate(sol.state, lambda);
  if (!at_state.ok) {
    sol.result.status = "failed";
    sol.result.message = "arc length: the reference state cannot be assembled: " + at_state.reason;
    return sol;
  }
  Eigen::VectorXd last_residual = at_state.residual;
  bool tangent_current = true;  // the system holds the tangent at the converged state
  const double end = opt.final_load_factor;
  while (lambda < end - 1e-12) {
    if (step_number >= opt.max_steps) {
      sol.result.status = "failed";
      sol.result.message = "arc length: " + std::to_string(opt.max_steps) +
                           " steps without reaching load factor " + format("%.6g", end) +
                           "; last load factor " + format("%.6g", lambda);
      log << "error: " << sol.result.message << "\n";
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!tangent_current) at_state = sys.evaluate(sol.state, lambda);
    tangent_current = false;
    std::string reason;
    model::NodalState trial = sol.state;
    Eigen::VectorXd Du;
    double Dl = 0;
    bool fixed = false;  // landing on the final load factor with lambda held
    int it = 0;
    bool converged = false;
    PathSystem::Evaluation e;
    std::vector<double> rnorms, inorms;
    if (!at_state.ok || !sys.factorize()) {
      reason = at_state.ok ? "singular tangent at the converged state" : at_state.reason;
    } else {
      // Predictor: tangent direction (b, 1), oriented along the previous step.
      const Eigen::VectorXd b = sys.solve(sys.q());
      const double tangent_len = std::sqrt(sys.dot(b, b) + psi2);
      double dl;
      if (step_number == 0 && ds0 == 0) {
        dl = opt.initial_step;
        ds = ds0 = dl * tangent_len;
      } else {
        dl = ds / tangent_len;
        if (sys.dot(b, prev_du) + psi2 * prev_dl < 0) dl = -dl;
      }
      if (lambda + dl > end) {
        fixed = true;
        dl = end - lambda;
      }
      Du = dl * b;
      Dl = dl;
      model::BeamModel::update(trial, sys.expand(Du, Dl));
      double last_inc = std::numeric_limits<double>::infinity(), first = -1;
      for (it = 0;; ++it) {
        e = sys.evaluate(trial, lambda + Dl);
        if (!e.ok) {
          reason = e.reason + " at iteration " + std::to_string(it);
          break;
        }
        rnorms.push_back(e.rnorm);
        log << "    iter " << it << "  |R|/ref = " << format("%.3e", e.rnorm);
        if (it > 0) log << "  |du|/L = " << format("%.3e", last_inc);
        log << "\n";
        const bool roundoff = it > 0 && last_inc <= 1e-14;
        if ((e.rnorm <= opt.residual_tolerance || roundoff) &&
            (it == 0 || last_inc <= opt.increment_tolerance)) {
          converged = true;
          break;
        }
        if (first < 0) first = e.rnorm;
        if (it >= opt.max_iterations) {
          reason = "no convergence in " + std::to_string(opt.max_iterations) + " iterations";
          break;
        }
        if (it > 2 && e.rnorm > 1e6 * std::max(first, 1.0)) {
          reason = "residual diverging";
          break;
        }
        if (!sys.factorize()) {
          reason = "singular tangent";
          break;
        }
        const Eigen::VectorXd a = sys.solve(-e.r_free);
        double dlam = 0;
        Eigen::VectorXd du = a;
        if (!fixed) {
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
        last_inc = sys.increment_norm(du);
        inorms.push_back(last_inc);
        if (!std::isfinite(last_inc) || !std::isfinite(Dl)) {
          reason = "non-finite increment at iteration " + std::to_string(it);
          break;
        }
        model::BeamModel::update(trial, sys.expand(du, dlam));
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (converged) {
      ++step_number;
      lambda = fixed ? end : lambda + Dl;
      sol.state = std::move(trial);
      at_state = e;
      tangent_current = true;
      last_residual = e.residual;
      prev_du = Du;
      prev_dl = Dl;
      model::StepRecord rec;
      rec.step = step_number;
      rec.load_factor = lambda;
      rec.iterations = it;
      rec.residual_norms = rnorms;
      rec.increment_norms = inorms;
      rec.energy = e.energy;
      rec.seconds = seconds;
      sol.result.steps.push_back(rec);
      log << "step " << step_number << "  load factor " << format("%.6g", lambda) << "  (d "
          << format("%.3g", Dl) << ", arc " << format("%.3g", ds) << ") converged in " << it
          << " iterations, energy " << format("%.10g", e.energy) << "\n";
      if (on_step) on_step(rec, sol.state, lambda);
      if (opt.stop_when && opt.stop_when(sol.state, lambda)) {
        sol.result.status = "stopped";
        sol.result.message = "arc length stopped by its stop condition at load factor " +
                             format("%.6g", lambda) + " after " + std::to_string(step_number) +
                             " steps";
        log << sol.result.message << "\n";
        break;
      }
      cutbacks = 0;
      const double grow = std::min(2.0, std::sqrt(double(opt.target_iterations) / std::max(1, it)));
      ds = std::clamp(ds * grow, opt.min_arc_ratio * ds0, opt.max_arc_ratio * ds0);
      continue;
    }
    log << "  step failed at load factor " << format("%.6g", lambda + Dl) << ": " << reason << "\n";
    ++cutbacks;
    ds *= 0.5;
    if (cutbacks > opt.max_cutbacks || ds < opt.min_arc_ratio * ds0 * (1 - 1e-12)) {
      sol.result.status = "failed";
      sol.result.message = "arc length failed after load factor " + format("%.6g", lambda) + " (" +
                           reason + ") after " + std::to_string(cutbacks - 1) +
                           " cut-backs of the arc length";
      log << "error: " << sol.result.message << "\n";
      break;
    }
    log << "  cutting the arc length back to " << format("%.3g", ds) << "\n";
  }
  sol.load_factor = lambda;
  sol.step_size = ds;
  sol.result.reactions = model.reactions(last_residual);
  if (sol.result.status == "converged")
    sol.result.message = "arc length reached load factor " + format("%.6g", lambda) + " in " +
                         std::to_string(step_number) + " steps";
  return sol;
}

}  // namespace sectio::solve
