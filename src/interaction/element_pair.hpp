#pragma once
// Double integration of an SSIP over two elements (paper eqs. 23, 50, 51):
//   Pi_e = sum_i sum_j w_i w_j pi(R21(s_i, s_j), Psi21(s_i, s_j)),
// with its residual on the positions and rotations of both elements and the consistent
// tangent (section-pair tangent mapped through the generalized shape functions, plus the
// variation of the spin shape functions under the summed moment of each section point).
#include <Eigen/Core>
#include <vector>

#include "beam/simo_reissner_element.hpp"
#include "interaction/section_pair_assembly.hpp"
#include "potential/ssip_law.hpp"

namespace sectio::interaction {

// One element in its current state.
struct ElementView {
  const beam::SimoReissnerElement* element = nullptr;
  std::vector<Vec3> x;
  std::vector<Mat3> R;
};

// A point of an integration rule on an element: parameter, weight (Gauss weight times
// segment length factor times the reference Jacobian, i.e. a length ds) and reference
// arclength along the beam.
struct SamplePoint {
  double xi = 0, weight = 0, s = 0;
};

// Gauss–Legendre points and weights on [-1, 1], n in 1..64.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w);

// `segments` equal parameter segments of [-1, 1], `points` Gauss–Legendre points each;
// s_start: reference arclength of the element start along its beam.
std::vector<SamplePoint> element_rule(const beam::SimoReissnerElement& element, int points,
                                      int segments, double s_start);

// A section pair (sample i of element a, sample j of element b) and its weight ds1 ds2,
// optionally with a reference offset (R21^0, Psi21^0) subtracted (section 5.1).
struct PairTerm {
  int i = 0, j = 0;
  double weight = 0;
  bool offset = false;
  Vec3 R0 = Vec3::Zero(), Psi0 = Vec3::Zero();
};

// Per sample point: interaction energy, force and moment per unit length acting ON the
// section (= minus the work-conjugate resultants f1/m1 or f2/m2 of eq. 53, integrated over
// the partner beam), for output.
struct SampleLoad {
  double energy = 0;
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
};

struct PairIntegration {
  int evaluated = 0;  // section pairs inside the cutoff
  int skipped = 0;    // section pairs beyond the cutoff
};

// Integrates `law` over `terms`; `out` is sized to 6 na + 6 nb (a's dofs first, then b's;
// for a self pair pass the same element twice: the two blocks then refer to the same nodes
// and must be added, which an inserter of repeated dofs does). Section pairs with centroid
// distance > cutoff are skipped. loads_a/loads_b (optional, sized like ka/kb) receive
// per-sample output, divided by nothing: energy and loads are integrated over the partner
// only (per unit length of the sample's own beam).
PairIntegration integrate_pairs(const potential::SsipLaw& law, const ElementView& a,
                                const std::vector<beam::SectionKinematics>& ka,
                                const ElementView& b,
                                const std::vector<beam::SectionKinematics>& kb,
                                const std::vector<PairTerm>& terms, double cutoff,
                                bool want_tangent, LocalSystem& out,
                                std::vector<SampleLoad>* loads_a = nullptr,
                                std::vector<SampleLoad>* loads_b = nullptr);
// The same with the scatter per section pair through scatter_pair_reference (the code
// before issue 16.3), for tests and benchmarks: equal to integrate_pairs up to round-off.
PairIntegration integrate_pairs_reference(const potential::SsipLaw& law, const ElementView& a,
                                          const std::vector<beam::SectionKinematics>& ka,
                                          const ElementView& b,
                                          const std::vector<beam::SectionKinematics>& kb,
                                          const std::vector<PairTerm>& terms, double cutoff,
                                          bool want_tangent, LocalSystem& out,
                                          std::vector<SampleLoad>* loads_a = nullptr,
                                          std::vector<SampleLoad>* loads_b = nullptr);

}  // namespace sectio::interaction
