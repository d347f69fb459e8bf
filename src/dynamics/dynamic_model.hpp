#pragma once
// Inertia or drag of every element of a BeamModel (issue 8), with the history of its
// integration points: the extra terms the time integrators (solve/dynamic_solver) add to the
// static model's internal forces. Interactions and couplings stay in the BeamModel and work
// unchanged.
#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "dynamics/element_dynamics.hpp"
#include "model/beam_model.hpp"
#include "model/model_definition.hpp"

namespace sectio::dynamics {

// Mass of a beam from its definition (density and shape, or given values). Throws
// model::ModelError naming the beam when it has none.
MassProperties beam_mass(const model::BeamDefinition& b);
// Drag of a beam: given values, defaults from the viscosity (2 pi eta, 4 pi eta,
// 4 pi eta r^2 with r the radius or the equal-area radius). Throws model::ModelError.
DragProperties beam_drag(const model::BeamDefinition& b, double viscosity);

class DynamicModel {
 public:
  // `definition` must be the one `model` was built from, with a dynamics block.
  DynamicModel(const model::BeamModel& model, const model::ModelDefinition& definition);

  bool overdamped() const { return overdamped_; }
  const GeneralizedAlpha& parameters() const { return ga_; }

  // History at t = 0 from the state and the initial velocities of the definition.
  void initialize(const model::NodalState& state);

  // Consistent initial accelerations (generalized-alpha): with the nodal mass matrix M and
  // gyroscopic load g of ElementDynamics::add_mass, the accelerations that satisfy the
  // equations of motion at t = 0, M a = r - g (r: the load minus the internal forces, free
  // rows), are computed by the solver; these two write M (through `insert`) and g, and take
  // the solution (num_dofs, nodal part used). g is added to (zeroed first if not num_dofs long).
  void assemble_mass(const model::NodalState& state, Eigen::VectorXd& g,
                     const model::MatrixInserter& insert) const;
  void set_accelerations(const model::NodalState& state, const Eigen::VectorXd& a);

  // Adds the inertia (or drag and stochastic) forces of a step of size h ending in `state`
  // to f (num_dofs) and, with an inserter, their tangent. Element order, so the bits do not
  // depend on the number of threads.
  void assemble(const model::NodalState& state, double h, Eigen::VectorXd& f,
                const model::MatrixInserter* insert) const;

  // Draws the stochastic forces of the coming step (Brownian dynamics; no-op otherwise).
  void draw_stochastic(double h);

  // Accepts `state` as the new time level.
  void accept(const model::NodalState& state, double h);

  // Local error indicator of a step to `state` (generalized-alpha; 0 when overdamped).
  double error_indicator(const model::NodalState& state, double h) const;

  // Of the last accepted state.
  double kinetic_energy() const;
  Eigen::Vector3d linear_momentum() const;
  Eigen::Vector3d angular_momentum() const;

  int num_points() const;  // inertia/drag integration points of all elements

  // The history of every integration point (position, triad, velocities, accelerations and
  // their algorithmic parts: kValuesPerPoint doubles each, element by element) and the
  // state of the stochastic generator: what a restart needs to repeat the run bit for bit.
  static constexpr int kValuesPerPoint = 30;
  std::vector<double> history_values() const;
  std::string generator_state() const;
  // Restores both; throws std::invalid_argument for a wrong count, non-finite values or an
  // unreadable generator state.
  void restore(const std::vector<double>& values, const std::string& generator);
  // The largest distance, over the integration points, between the stored position and the
  // one interpolated from `state` (relative to the characteristic length), and the largest
  // angle between the triads: zero for a history that belongs to the state.
  double history_mismatch(const model::NodalState& state) const;

 private:
  void element_state(int e, const model::NodalState& s, std::vector<Vec3>& x,
                     std::vector<Mat3>& R) const;

  const model::BeamModel& model_;
  bool overdamped_ = false;
  GeneralizedAlpha ga_;
  double kT_ = 0;
  std::vector<ElementDynamics> elements_;
  std::vector<MassProperties> mass_;    // per element
  std::vector<DragProperties> drag_;    // per element
  std::vector<std::vector<Vec6>> stochastic_;  // per element and point (Brownian)
  std::mt19937_64 rng_;
  std::vector<model::InitialVelocityDefinition> initial_;
  std::vector<std::string> beam_names_;
};

}  // namespace sectio::dynamics
