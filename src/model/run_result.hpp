#pragma once
// What a static run produces: the load-step history and, per written step, a snapshot
// of every beam. Filled by solve/, written by io/ (result.json, .pvd + .vtu).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "beam/simo_reissner_element.hpp"
#include "model/couplings.hpp"  // CouplingRecord (and InteractionRecord)

namespace sectio::model {

struct Reaction {
  std::string beam;
  int node = 0;
  Eigen::Vector3d force{0, 0, 0}, moment{0, 0, 0};
};

// Per load step, the few numbers of an interaction and of a coupling (the full records,
// with the loads at every integration point, are kept for the final state only).
struct InteractionStep {
  std::string name;
  double energy = 0;
  int element_pairs = 0, section_pairs = 0;
};
struct CouplingStep {
  std::string name;
  Eigen::Vector3d force{0, 0, 0}, moment{0, 0, 0};  // ON section b (CouplingRecord)
  Eigen::Matrix<double, 6, 1> gap = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d position_a{0, 0, 0}, position_b{0, 0, 0};
  double energy = 0;
};

// Per time step of a dynamic run (issue 8). Energies: kinetic, internal (elastic +
// interaction + penalty), work of the external loads (trapezoidal in time) and of the drag;
// momenta about the origin (spatial).
struct DynamicStep {
  double time = 0, step = 0;
  double kinetic_energy = 0, internal_energy = 0, external_work = 0;
  double total_energy() const { return kinetic_energy + internal_energy - external_work; }
  Eigen::Vector3d linear_momentum{0, 0, 0}, angular_momentum{0, 0, 0};
  double error_indicator = 0;  // local error indicator of the step (0 if not computed)
  int rejected = 0;            // steps rejected before this one was accepted
  std::vector<Eigen::Vector3d> tracked;  // displacements of OutputDefinition::track nodes
};

struct StepRecord {
  int step = 0;
  double load_factor = 0;  // of the step's phase (the whole run without phases)
  std::string phase;       // name of the phase (empty: the run has no phases)
  std::string method;      // "load_stepping" or "arc_length" (static runs)
  // Arc length with displacement control: the controlled dof's displacement.
  std::optional<double> control;
  int iterations = 0;
  std::vector<double> residual_norms;   // per Newton iteration, before the update
  std::vector<double> increment_norms;  // per Newton iteration
  double energy = 0;                    // total potential energy at the converged state
  // Its elastic part: the strain energy of the beams (eq. 19 summed over the elements),
  // set by the step recorder; energy - elastic = interactions + penalty couplings.
  std::optional<double> elastic_energy;
  double seconds = 0;
  // Support reactions at the converged state (as RunResult::reactions), so that a
  // force-displacement curve of a prescribed end needs result.json only.
  std::vector<Reaction> reactions;
  std::vector<InteractionStep> interactions;  // empty unless the model has interactions
  std::vector<CouplingStep> couplings;        // empty unless the model has couplings
  std::optional<DynamicStep> dynamics;        // dynamic runs only (load_factor = lambda(t))
  // The full records of the step's state, valid only while a step observer runs (so that
  // output needs no second assembly); null when not computed.
  const std::vector<InteractionRecord>* interaction_records = nullptr;
  const std::vector<CouplingRecord>* coupling_records = nullptr;
};

struct BeamSnapshot {
  std::string name;
  std::vector<Eigen::Vector3d> X;             // reference nodal positions
  std::vector<Eigen::Vector3d> x;             // current nodal positions
  std::vector<Eigen::Matrix3d> R;             // current nodal triads
  std::vector<std::vector<int>> elements;     // beam-local node indices, in element order
  std::vector<beam::GaussPointOutput> gauss;  // all Gauss points, element by element
  std::vector<int> gauss_element;             // element index of each Gauss point
  std::vector<Eigen::Vector3d> curve;         // smooth centerline, subdivided
  std::vector<Eigen::Matrix3d> curve_triads;  // triads along it
  // Half extents of the section along e2, e3 (circle/annulus: radius; rectangle: half width
  // and height; ellipse: semi-axes; stiffness-only sections: the ellipse with the same EA,
  // EI2, EI3). Output only: tubes and ribbons that show twist.
  Eigen::Vector2d section_semi_axes{0, 0};
};

struct RunResult {
  std::string title;
  std::string status = "converged";  // or "failed"
  std::string message;
  std::vector<StepRecord> steps;           // converged steps only
  std::vector<BeamSnapshot> final_state;   // last converged state
  std::vector<Reaction> reactions;         // at supports, last converged state
  // Interactions and couplings at the last converged state (empty without them).
  std::vector<InteractionRecord> interactions;
  std::vector<CouplingRecord> couplings;
  // Dynamic runs: labels of the tracked nodes ("beam 'b' end"), in DynamicStep::tracked order.
  std::vector<std::string> tracked_labels;
};

// The per-step summary of full records.
inline InteractionStep step_summary(const InteractionRecord& r) {
  return {r.name, r.energy, r.element_pairs, r.section_pairs};
}
inline CouplingStep step_summary(const CouplingRecord& r) {
  return {r.name, r.force, r.moment, r.gap, r.position_a, r.position_b, r.energy};
}

}  // namespace sectio::model
