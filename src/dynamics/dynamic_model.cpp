#include "dynamics/dynamic_model.hpp"
#include "model/parallel_errors.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "so3/so3.hpp"

namespace sectio::dynamics {

namespace {

std::string where_of(const model::BeamDefinition& b) {
  if (b.where.file.empty()) return "";
  return b.where.file + ":" + std::to_string(b.where.line) + ":" +
         std::to_string(b.where.column) + ": ";
}

// Geometry of a shape section (nullopt for a stiffness-only one).
std::optional<section::SectionGeometry> geometry_of(const model::SectionDefinition& d) {
  using K = model::SectionDefinition::Kind;
  switch (d.kind) {
    case K::Circle: return section::circle_geometry(d.radius);
    case K::Annulus: return section::annulus_geometry(d.radius, d.inner_radius);
    case K::Rectangle: return section::rectangle_geometry(d.width, d.height);
    case K::Ellipse: return section::ellipse_geometry(d.a, d.b);
    case K::Direct: break;
  }
  return std::nullopt;
}

}  // namespace

MassProperties beam_mass(const model::BeamDefinition& b) {
  MassProperties m;
  const auto& d = b.mass;
  if (d.density) {
    const auto g = geometry_of(b.section);
    if (g) {
      m.per_length = *d.density * g->area;
      m.inertia = *d.density * Vec3(g->I2 + g->I3, g->I2, g->I3);
    }
  }
  if (d.per_length) m.per_length = *d.per_length;
  if (d.inertia) m.inertia = *d.inertia;
  if (!(m.per_length > 0) || !(m.inertia.minCoeff() > 0) || !std::isfinite(m.per_length) ||
      !m.inertia.allFinite())
    throw model::ModelError(where_of(b) + "beam '" + b.name +
                            "': dynamics needs its mass: give mass: {density} for a shape "
                            "section, or mass: {per_length, inertia: [J1, J2, J3]}");
  return m;
}

DragProperties beam_drag(const model::BeamDefinition& b, double eta) {
  DragProperties z;
  const double pi = std::numbers::pi;
  if (eta > 0) {
    z.parallel = 2 * pi * eta;
    z.perpendicular = 4 * pi * eta;
    using K = model::SectionDefinition::Kind;
    double r = 0;
    if (b.section.kind == K::Circle || b.section.kind == K::Annulus) {
      r = b.section.radius;
    } else if (const auto g = geometry_of(b.section)) {
      r = std::sqrt(g->area / pi);
    }
    z.rotational = 4 * pi * eta * r * r;
  }
  if (b.drag.parallel) z.parallel = *b.drag.parallel;
  if (b.drag.perpendicular) z.perpendicular = *b.drag.perpendicular;
  if (b.drag.rotational) z.rotational = *b.drag.rotational;
  if (b.drag.rotational_perpendicular) z.rotational_perpendicular = *b.drag.rotational_perpendicular;
  if (!(z.rotational_perpendicular >= 0) || !std::isfinite(z.rotational_perpendicular))
    throw model::ModelError(where_of(b) + "beam '" + b.name +
                            "': drag.rotational_perpendicular must be >= 0 and finite");
  for (double v : {z.parallel, z.perpendicular, z.rotational})
    if (!(v > 0) || !std::isfinite(v))
      throw model::ModelError(where_of(b) + "beam '" + b.name +
                              "': Brownian dynamics needs its drag: give dynamics.viscosity "
                              "or drag: {parallel, perpendicular, rotational}");
  return z;
}

DynamicModel::DynamicModel(const model::BeamModel& model, const model::ModelDefinition& def)
    : model_(model) {
  if (!def.dynamics) throw model::ModelError("the model has no dynamics block");
  const model::DynamicsDefinition& d = *def.dynamics;
  overdamped_ = d.integrator == model::DynamicsDefinition::Integrator::Brownian;
  ga_ = GeneralizedAlpha::from_rho_inf(d.rho_inf);
  kT_ = d.temperature;
  rng_.seed(d.seed);
  initial_ = d.initial_velocities;
  std::vector<MassProperties> beam_m(def.beams.size());
  std::vector<DragProperties> beam_z(def.beams.size());
  for (std::size_t b = 0; b < def.beams.size(); ++b) {
    beam_names_.push_back(def.beams[b].name);
    if (overdamped_) {
      beam_z[b] = beam_drag(def.beams[b], d.viscosity);
    } else {
      beam_m[b] = beam_mass(def.beams[b]);
    }
  }
  for (const model::ModelElement& me : model.elements()) {
    // Brownian dynamics: nodal (lumped) drag, see ElementDynamics
    elements_.emplace_back(me.element, d.inertia_points, overdamped_);
    mass_.push_back(beam_m[me.beam]);
    drag_.push_back(beam_z[me.beam]);
  }
  stochastic_.resize(elements_.size());
}

void DynamicModel::element_state(int e, const model::NodalState& s, std::vector<Vec3>& x,
                                 std::vector<Mat3>& R) const {
  const auto& nodes = model_.elements()[e].nodes;
  x.resize(nodes.size());
  R.resize(nodes.size());
  for (std::size_t a = 0; a < nodes.size(); ++a) {
    x[a] = s.x[nodes[a]];
    R[a] = s.q[nodes[a]].toRotationMatrix();
  }
}

void DynamicModel::initialize(const model::NodalState& state) {
  std::vector<Vec3> x;
  std::vector<Mat3> R;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const std::string& beam = beam_names_[model_.elements()[e].beam];
    // The entry naming the beam wins over one for all beams.
    const model::InitialVelocityDefinition* iv = nullptr;
    for (const auto& v : initial_)
      if (v.beam == beam || (v.beam.empty() && !iv)) iv = &v;
    InitialMotion motion;
    if (iv) {
      motion = [iv](const Vec3& X, Vec3& v, Vec3& omega, Vec3& a) {
        const Vec3 r = X - iv->center;
        omega = iv->angular_velocity;
        v = iv->velocity + omega.cross(r);
        a = omega.cross(omega.cross(r));  // rigid rotation about a fixed axis
      };
    }
    element_state(static_cast<int>(e), state, x, R);
    elements_[e].initialize(x, R, motion);
  }
}

void DynamicModel::assemble(const model::NodalState& state, double h, Eigen::VectorXd& f,
                            const model::MatrixInserter* insert) const {
  const int ne = static_cast<int>(elements_.size());
  std::vector<Eigen::VectorXd> r(ne);
  std::vector<Eigen::MatrixXd> k(insert ? ne : 0);
  model::ParallelErrors errors;
#pragma omp parallel for schedule(static) if (ne >= 32)
  for (int e = 0; e < ne; ++e) try {
    std::vector<Vec3> x;
    std::vector<Mat3> R;
    element_state(e, state, x, R);
    const int n = 6 * static_cast<int>(x.size());
    r[e].setZero(n);
    if (insert) k[e].setZero(n, n);
    Eigen::MatrixXd* K = insert ? &k[e] : nullptr;
    if (overdamped_) {
      elements_[e].add_drag(x, R, drag_[e], h, stochastic_[e].empty() ? nullptr : &stochastic_[e],
                            r[e], K);
    } else {
      elements_[e].add_inertia(x, R, mass_[e], h, ga_, r[e], K);
    }
  } catch (...) {
    errors.keep(e);
  }
  errors.rethrow();
  std::vector<int> dofs;
  for (int e = 0; e < ne; ++e) {
    const auto& nodes = model_.elements()[e].nodes;
    dofs.resize(6 * nodes.size());
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (int c = 0; c < 6; ++c) dofs[6 * a + c] = 6 * nodes[a] + c;
    for (std::size_t i = 0; i < dofs.size(); ++i) f(dofs[i]) += r[e](i);
    if (insert) (*insert)(dofs, k[e]);
  }
}

void DynamicModel::assemble_mass(const model::NodalState& state, Eigen::VectorXd& g,
                                 const model::MatrixInserter& insert) const {
  if (g.size() != model_.num_dofs()) g = Eigen::VectorXd::Zero(model_.num_dofs());
  std::vector<Vec3> x;
  std::vector<Mat3> R;
  std::vector<int> dofs;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    element_state(static_cast<int>(e), state, x, R);
    const int n = 6 * static_cast<int>(x.size());
    Eigen::VectorXd ge = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
    elements_[e].add_mass(x, R, mass_[e], ge, M);
    const auto& nodes = model_.elements()[e].nodes;
    dofs.resize(n);
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (int c = 0; c < 6; ++c) dofs[6 * a + c] = 6 * nodes[a] + c;
    for (int i = 0; i < n; ++i) g(dofs[i]) += ge(i);
    insert(dofs, M);
  }
}

void DynamicModel::set_accelerations(const model::NodalState& state, const Eigen::VectorXd& a) {
  std::vector<Vec3> x;
  std::vector<Mat3> R;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    element_state(static_cast<int>(e), state, x, R);
    const auto& nodes = model_.elements()[e].nodes;
    Eigen::VectorXd ae(6 * nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) ae.segment<6>(6 * k) = a.segment<6>(6 * nodes[k]);
    elements_[e].set_accelerations(x, R, ae);
  }
}

void DynamicModel::draw_stochastic(double h) {
  if (!overdamped_ || kT_ <= 0) return;
  for (std::size_t e = 0; e < elements_.size(); ++e)
    elements_[e].draw_stochastic(drag_[e], kT_, h, rng_, stochastic_[e]);
}

void DynamicModel::accept(const model::NodalState& state, double h) {
  std::vector<Vec3> x;
  std::vector<Mat3> R;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    element_state(static_cast<int>(e), state, x, R);
    if (overdamped_) {
      elements_[e].accept_overdamped(x, R, h);
    } else {
      elements_[e].accept(x, R, h, ga_);
    }
  }
}

double DynamicModel::error_indicator(const model::NodalState& state, double h) const {
  if (overdamped_) return 0;
  std::vector<Vec3> x;
  std::vector<Mat3> R;
  double e_max = 0;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    element_state(static_cast<int>(e), state, x, R);
    e_max = std::max(e_max, elements_[e].error_indicator(x, R, h, ga_,
                                                         model_.characteristic_length()));
  }
  return e_max;
}

double DynamicModel::kinetic_energy() const {
  if (overdamped_) return 0;
  double t = 0;
  for (std::size_t e = 0; e < elements_.size(); ++e) t += elements_[e].kinetic_energy(mass_[e]);
  return t;
}

Eigen::Vector3d DynamicModel::linear_momentum() const {
  Vec3 p = Vec3::Zero();
  if (overdamped_) return p;
  for (std::size_t e = 0; e < elements_.size(); ++e) p += elements_[e].linear_momentum(mass_[e]);
  return p;
}

Eigen::Vector3d DynamicModel::angular_momentum() const {
  Vec3 p = Vec3::Zero();
  if (overdamped_) return p;
  for (std::size_t e = 0; e < elements_.size(); ++e) p += elements_[e].angular_momentum(mass_[e]);
  return p;
}

int DynamicModel::num_points() const {
  int n = 0;
  for (const auto& e : elements_) n += e.num_points();
  return n;
}

std::vector<double> DynamicModel::history_values() const {
  std::vector<double> v;
  v.reserve(std::size_t(num_points()) * kValuesPerPoint);
  for (const auto& e : elements_)
    for (const SectionMotion& m : e.history()) {
      const Vec3* vectors[] = {&m.x, &m.v, &m.a, &m.a_alg, &m.W, &m.A, &m.A_alg};
      for (const Vec3* p : vectors) v.insert(v.end(), p->data(), p->data() + 3);
      v.insert(v.end(), m.triad.data(), m.triad.data() + 9);
    }
  return v;
}

std::string DynamicModel::generator_state() const {
  std::ostringstream o;
  o << rng_;
  return o.str();
}

void DynamicModel::restore(const std::vector<double>& values, const std::string& generator) {
  const std::size_t need = std::size_t(num_points()) * kValuesPerPoint;
  if (values.size() != need)
    throw std::invalid_argument("the saved history has " + std::to_string(values.size()) +
                                " values, the model's " + std::to_string(num_points()) +
                                " inertia points need " + std::to_string(need));
  for (double x : values)
    if (!std::isfinite(x)) throw std::invalid_argument("the saved history holds a non-finite value");
  std::istringstream in(generator);
  std::mt19937_64 rng;
  in >> rng;
  if (in.fail()) throw std::invalid_argument("the saved state of the random generator is unreadable");
  rng_ = rng;
  const double* p = values.data();
  for (auto& e : elements_)
    for (SectionMotion& m : e.history()) {
      Vec3* vectors[] = {&m.x, &m.v, &m.a, &m.a_alg, &m.W, &m.A, &m.A_alg};
      for (Vec3* q : vectors) {
        *q = Eigen::Map<const Vec3>(p);
        p += 3;
      }
      m.triad = Eigen::Map<const Mat3>(p);
      p += 9;
    }
}

double DynamicModel::history_mismatch(const model::NodalState& state) const {
  std::vector<Vec3> x;
  std::vector<Mat3> R;
  double worst = 0;
  const double L = model_.characteristic_length();
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    element_state(static_cast<int>(e), state, x, R);
    const ElementDynamics& d = elements_[e];
    for (int i = 0; i < d.num_points(); ++i) {
      Vec3 p;
      Mat3 t;
      model_.elements()[e].element.interpolate(x, R, d.xi(i), p, t);
      const SectionMotion& m = d.history()[std::size_t(i)];
      worst = std::max({worst, (p - m.x).norm() / L, (t - m.triad).norm()});
    }
  }
  return worst;
}

}  // namespace sectio::dynamics
