#pragma once
// Couplings of cross-sections (paper section 5.4): section b of one beam relative to section
// a of another (or to a fixed frame) on a chosen subset of the six material relative
// coordinates q = (R21 - R21^0, Psi21 - Psi21^0), by a penalty potential (eq. 66) or by
// Lagrange multipliers (eqs. 68-70, a saddle-point system with one multiplier per
// constrained component, in the frame of section a).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "interaction/section_pair_assembly.hpp"
#include "model/interactions.hpp"
#include "model/model_definition.hpp"

namespace sectio::model {

struct CouplingRecord {
  std::string name, method;
  // Force and moment exerted by the coupling ON section b (spatial; on a: the reaction
  // -force and -moment - (r_b - r_a) x force), and the constraint values q - q0 (6, zero
  // where not constrained).
  Eigen::Vector3d force{0, 0, 0}, moment{0, 0, 0};
  Eigen::Matrix<double, 6, 1> gap = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d position_a{0, 0, 0}, position_b{0, 0, 0};
  double energy = 0;  // penalty only
};

class Coupling {
 public:
  // `first_multiplier`: global index of this coupling's first multiplier dof (Lagrange).
  Coupling(const CouplingDefinition& definition, const std::vector<BeamPart>& beams,
           const std::vector<ModelElement>& elements, int first_multiplier);

  const std::string& name() const { return def_.name; }
  // Element of section a (owner of the coupling in a distributed run).
  int element_a() const { return a_.at.element; }
  // Element of section b, -1 for a fixed frame.
  int element_b() const { return b_.fixed ? -1 : b_.at.element; }
  int num_multipliers() const { return def_.method == CouplingDefinition::Method::Lagrange ? nc_ : 0; }

  // `multipliers`: the global unknown vector's multiplier part is read at first_multiplier.
  double assemble(const NodalState& state, bool want_tangent,
                  const std::function<void(const interaction::LocalSystem&)>& add,
                  CouplingRecord* record) const;

 private:
  struct End {
    bool fixed = false;
    SectionLocation at;
    Eigen::Vector3d r{0, 0, 0};
    Eigen::Matrix3d L = Eigen::Matrix3d::Identity();
  };
  End resolve(const SectionRef& ref, const std::vector<BeamPart>& beams) const;
  void current(const End& e, const NodalState& state, beam::SectionKinematics& k,
               interaction::ElementView& v) const;

  CouplingDefinition def_;
  const std::vector<ModelElement>* elements_;
  End a_, b_;
  Eigen::Vector3d R0_, Psi0_;
  Eigen::Matrix3d offset_rotation_ = Eigen::Matrix3d::Identity();  // exp(S(Psi21^0))^T
  int nc_ = 0;                 // constrained components
  std::array<int, 6> comp_{};  // their indices in q
  int first_multiplier_ = 0;
};

}  // namespace sectio::model
