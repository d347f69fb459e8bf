#include "model/couplings.hpp"

#include <sstream>

#include "model/beam_model.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/section_pair.hpp"
#include "so3/so3.hpp"

namespace sectio::model {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using potential::Vec6;

std::string where_text(const SourceLocation& w) {
  if (w.file.empty()) return "";
  std::ostringstream s;
  s << w.file;
  if (w.line > 0) s << ":" << w.line;
  if (w.column > 0) s << ":" << w.column;
  s << ": ";
  return s.str();
}

// Penalty potential on a subset of the relative coordinates (eq. 66 with zero parameters
// for the free components): pi = 1/2 sum_i eps_i (q_i - q0_i)^2.
class SubsetPenaltyLaw : public potential::SsipLaw {
 public:
  SubsetPenaltyLaw(const Vec6& eps, const Vec3& R0, const Vec3& Psi0) : eps_(eps) {
    q0_ << R0, Psi0;
  }
  std::string name() const override { return "penalty"; }
  potential::LawValue evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const override {
    Vec6 q;
    q << R21, Psi21;
    const Vec6 d = q - q0_;
    potential::LawValue v;
    v.pi = 0.5 * d.dot(eps_.cwiseProduct(d));
    v.gradient = eps_.cwiseProduct(d);
    if (want_hessian) v.hessian = eps_.asDiagonal();
    return v;
  }

 private:
  Vec6 eps_, q0_;
};

}  // namespace

Coupling::End Coupling::resolve(const SectionRef& ref, const std::vector<BeamPart>& beams) const {
  const std::string where = where_text(ref.where.file.empty() ? def_.where : ref.where) +
                            "coupling '" + def_.name + "': ";
  const BeamPart* part = nullptr;
  for (const auto& b : beams)
    if (b.name == ref.beam) part = &b;
  if (!part) throw ModelError(where + "no beam named '" + ref.beam + "'");
  End e;
  switch (ref.kind) {
    case SectionRef::Kind::Start: e.at = {part->first_element, -1.0}; break;
    case SectionRef::Kind::End: e.at = {part->first_element + part->num_elements - 1, 1.0}; break;
    case SectionRef::Kind::Node: {
      if (ref.node < 0 || ref.node >= part->num_nodes)
        throw ModelError(where + "beam '" + ref.beam + "' has nodes 0.." +
                         std::to_string(part->num_nodes - 1) + ", not " + std::to_string(ref.node));
      const int el = std::min(ref.node / part->order, part->num_elements - 1);
      const int local = ref.node - el * part->order;
      e.at = {part->first_element + el, -1.0 + 2.0 * local / part->order};
      break;
    }
    case SectionRef::Kind::Arclength: {
      const double L = element_starts(*part, *elements_).back();
      if (ref.s < -1e-12 * L || ref.s > L * (1 + 1e-12))
        throw ModelError(where + "s = " + std::to_string(ref.s) + " is outside beam '" + ref.beam +
                         "' (length " + std::to_string(L) + ")");
      e.at = locate_arclength(*part, *elements_, ref.s);
      break;
    }
  }
  (*elements_)[e.at.element].element.reference_section(e.at.xi, e.r, e.L);
  return e;
}

Coupling::Coupling(const CouplingDefinition& d, const std::vector<BeamPart>& beams,
                   const std::vector<ModelElement>& elements, int first_multiplier)
    : def_(d), elements_(&elements), first_multiplier_(first_multiplier) {
  const std::string where = where_text(d.where) + "coupling '" + d.name + "': ";
  a_ = resolve(d.a, beams);
  if (d.b) {
    b_ = resolve(*d.b, beams);
  } else {
    b_ = a_;
    b_.fixed = true;
    if (d.frame_position) b_.r = *d.frame_position;
    if (d.frame_rotation) b_.L = so3::exp<double>(*d.frame_rotation);
  }
  if (!b_.fixed && a_.at.element == b_.at.element && a_.at.xi == b_.at.xi)
    throw ModelError(where + "a and b are the same section");
  // Offsets from the reference configuration (section 5.1) unless given.
  R0_ = d.R0 ? *d.R0 : Vec3(a_.L.transpose() * (b_.r - a_.r));
  // The rotational offset is applied multiplicatively, to b's triad from the right:
  // Lambda_b' = Lambda_b exp(S(Psi0))^T, so Psi21' = rv(Lambda21 Lambda21^0T) is zero in the
  // reference and its components stay in the frame of a. At the constraint this is the
  // paper's Psi21 = Psi21^0 (section 5.1); unlike the additive Psi21 - Psi21^0 it has no
  // branch jump of the rotation vector when |Psi21^0| is near pi (a right-angle joint
  // between two default triads can be close to a half turn).
  const Vec3 Psi0 = d.Psi0 ? *d.Psi0 : so3::log<double>(Mat3(a_.L.transpose() * b_.L));
  offset_rotation_ = so3::exp<double>(Psi0).transpose();
  Psi0_.setZero();
  for (int c = 0; c < 6; ++c)
    if (d.components[c]) comp_[nc_++] = c;
  if (nc_ == 0) throw ModelError(where + "no component is constrained");
  if (d.method == CouplingDefinition::Method::Penalty) {
    bool any = false;
    for (int i = 0; i < nc_; ++i) any |= (comp_[i] < 3 ? d.eps_r : d.eps_psi) > 0;
    if (!(d.eps_r >= 0 && d.eps_psi >= 0) || !any)
      throw ModelError(where + "penalty parameters must be >= 0 and act on a constrained component");
  }
}

void Coupling::current(const End& e, const NodalState& state, beam::SectionKinematics& k,
                       interaction::ElementView& v) const {
  const ModelElement& me = (*elements_)[e.at.element];
  v.element = &me.element;
  v.x.clear();
  v.R.clear();
  for (int n : me.nodes) {
    v.x.push_back(state.x[n]);
    v.R.push_back(state.q[n].toRotationMatrix());
  }
  k = me.element.section(v.x, v.R, e.at.xi);
}

double Coupling::assemble(const NodalState& state, bool want_tangent,
                          const std::function<void(const interaction::LocalSystem&)>& add,
                          CouplingRecord* record) const {
  beam::SectionKinematics ka, kb;
  interaction::ElementView va, vb;
  current(a_, state, ka, va);
  if (!b_.fixed) {
    current(b_, state, kb, vb);
  } else {
    kb.position = b_.r;
    kb.triad = b_.L;
  }
  const Mat3 Lb = kb.triad * offset_rotation_;
  const int na6 = 6 * va.element->num_nodes();
  const int nb6 = b_.fixed ? 0 : 6 * vb.element->num_nodes();
  const bool lagrange = def_.method == CouplingDefinition::Method::Lagrange;
  const int nm = lagrange ? nc_ : 0;
  interaction::LocalSystem out;
  out.resize(na6 + nb6 + nm, want_tangent);
  for (int k = 0; k < na6 / 6; ++k)
    for (int c = 0; c < 6; ++c) out.dofs[6 * k + c] = 6 * (*elements_)[a_.at.element].nodes[k] + c;
  for (int k = 0; k < nb6 / 6; ++k)
    for (int c = 0; c < 6; ++c)
      out.dofs[na6 + 6 * k + c] = 6 * (*elements_)[b_.at.element].nodes[k] + c;
  for (int i = 0; i < nm; ++i) out.dofs[na6 + nb6 + i] = first_multiplier_ + i;

  potential::Vec12 rs;
  potential::Mat12 Ks;
  Vec6 gap;
  double energy = 0;
  if (!lagrange) {
    Vec6 eps = Vec6::Zero();
    for (int i = 0; i < nc_; ++i) eps(comp_[i]) = comp_[i] < 3 ? def_.eps_r : def_.eps_psi;
    const SubsetPenaltyLaw law(eps, R0_, Psi0_);
    const potential::PairResult pr = potential::evaluate_pair(law, ka.position, ka.triad, kb.position,
                                                              Lb, want_tangent);
    rs = pr.residual;
    Ks = pr.tangent;
    energy = pr.pi;
    gap << pr.q.R21 - R0_, pr.q.Psi21 - Psi0_;
  } else {
    Vec3 lR = Vec3::Zero(), lP = Vec3::Zero();
    for (int i = 0; i < nc_; ++i) {
      const double l = state.lambda(first_multiplier_ - 6 * int(state.x.size()) + i);
      (comp_[i] < 3 ? lR(comp_[i]) : lP(comp_[i] - 3)) = l;
    }
    const potential::LagrangeLaw law(lR, lP, R0_, Psi0_);
    const potential::LagrangeCoupling lc =
        potential::evaluate_lagrange_coupling(law, ka.position, ka.triad, kb.position, Lb);
    rs = lc.residual;
    Ks = lc.stiffness;
    gap = lc.constraint;
    // Constraint rows g_i and, in the tangent, dg/du (rows) and its transpose (columns).
    for (int i = 0; i < nc_; ++i) out.residual(na6 + nb6 + i) = gap(comp_[i]);
    if (want_tangent) {
      const Eigen::MatrixXd Ba = interaction::section_variation(ka);
      Eigen::MatrixXd Ja(nc_, na6), Jb(nc_, nb6);
      for (int i = 0; i < nc_; ++i) {
        Ja.row(i) = lc.jacobian.row(comp_[i]).head<6>() * Ba;
        if (nb6) Jb.row(i) = lc.jacobian.row(comp_[i]).tail<6>() * interaction::section_variation(kb);
      }
      out.tangent.block(na6 + nb6, 0, nc_, na6) = Ja;
      out.tangent.block(0, na6 + nb6, na6, nc_) = Ja.transpose();
      if (nb6) {
        out.tangent.block(na6 + nb6, na6, nc_, nb6) = Jb;
        out.tangent.block(na6, na6 + nb6, nb6, nc_) = Jb.transpose();
      }
    }
  }
  interaction::scatter_pair(&ka, 0, b_.fixed ? nullptr : &kb, na6, rs, want_tangent ? &Ks : nullptr,
                            1.0, out);
  if (want_tangent) {
    auto spin = [&](const interaction::ElementView& v, const beam::SectionKinematics& k,
                    const Vec3& m, int offset) {
      if (m.squaredNorm() == 0.0) return;
      const Eigen::MatrixXd G = v.element->spin_stiffness(v.x, v.R, k.xi, m);
      const int n = v.element->num_nodes();
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q)
          out.tangent.block<3, 3>(offset + 6 * p + 3, offset + 6 * q + 3) += G.block<3, 3>(3 * p, 3 * q);
    };
    spin(va, ka, rs.segment<3>(3), 0);
    if (!b_.fixed) spin(vb, kb, rs.segment<3>(9), na6);
  }
  out.energy = energy;
  if (!out.residual.allFinite() || (want_tangent && !out.tangent.allFinite()))
    throw std::domain_error("non-finite coupling '" + def_.name + "'");
  add(out);
  if (record) {
    record->name = def_.name;
    record->method = lagrange ? "lagrange" : "penalty";
    record->force = -rs.segment<3>(6);
    record->moment = -rs.segment<3>(9);
    record->gap.setZero();
    for (int i = 0; i < nc_; ++i) record->gap(comp_[i]) = gap(comp_[i]);
    record->position_a = ka.position;
    record->position_b = kb.position;
    record->energy = energy;
  }
  return energy;
}

}  // namespace sectio::model
