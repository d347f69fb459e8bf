#include "interaction/element_pair.hpp"

#include <cmath>
#include <stdexcept>

#include "potential/section_pair.hpp"

namespace sectio::interaction {

// Newton on the Legendre polynomial.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = 0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      const double dz = p0 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = -z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

namespace {

// Adds the spin stiffness of a summed moment m at a section to the rotation block of an
// element's dofs starting at `offset`.
void add_spin_stiffness(const ElementView& e, const beam::SectionKinematics& s, const Vec3& m,
                        int offset, LocalSystem& out) {
  if (m.squaredNorm() == 0.0) return;
  const Eigen::MatrixXd G = e.element->spin_stiffness(e.x, e.R, s.xi, m);
  const int n = static_cast<int>(s.N.size());
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l)
      out.tangent.block<3, 3>(offset + 6 * k + 3, offset + 6 * l + 3) += G.block<3, 3>(3 * k, 3 * l);
}
}  // namespace

std::vector<SamplePoint> element_rule(const beam::SimoReissnerElement& element, int points,
                                      int segments, double s_start) {
  if (points < 1 || points > 64 || segments < 1)
    throw std::invalid_argument("element_rule: 1..64 points and >= 1 segments");
  std::vector<double> gx, gw;
  gauss_legendre(points, gx, gw);
  // Arclength of the sample points: integrate J from -1 with an accurate rule per segment.
  std::vector<double> ax, aw;
  gauss_legendre(8, ax, aw);
  auto length = [&](double lo, double hi) {
    double L = 0;
    for (int q = 0; q < 8; ++q) {
      const double xi = 0.5 * (lo + hi) + 0.5 * (hi - lo) * ax[q];
      L += 0.5 * (hi - lo) * aw[q] * element.reference_jacobian(xi);
    }
    return L;
  };
  std::vector<SamplePoint> rule;
  rule.reserve(points * segments);
  const double h = 2.0 / segments;
  double s_seg = s_start;
  for (int sg = 0; sg < segments; ++sg) {
    const double lo = -1.0 + sg * h, hi = lo + h;
    for (int q = 0; q < points; ++q) {
      SamplePoint p;
      p.xi = 0.5 * (lo + hi) + 0.5 * h * gx[q];
      p.weight = 0.5 * h * gw[q] * element.reference_jacobian(p.xi);
      p.s = s_seg + length(lo, p.xi);
      rule.push_back(p);
    }
    s_seg += length(lo, hi);
  }
  return rule;
}

namespace {

// kPerSample: the scatter per sample point (SampleScatter); else per section pair through
// the dense reference scatter (before issue 16.3).
template <bool kPerSample>
PairIntegration integrate(const potential::SsipLaw& law, const ElementView& a,
                          const std::vector<beam::SectionKinematics>& ka, const ElementView& b,
                          const std::vector<beam::SectionKinematics>& kb,
                          const std::vector<PairTerm>& terms, double cutoff, bool want_tangent,
                          LocalSystem& out, std::vector<SampleLoad>* loads_a,
                          std::vector<SampleLoad>* loads_b) {
  // Per thread, kept between calls: no allocation per element pair once warm.
  thread_local SampleScatter scatter;
  if (kPerSample) scatter.begin(ka, kb, want_tangent);
  const int na6 = 6 * a.element->num_nodes(), nb6 = 6 * b.element->num_nodes();
  if (out.residual.size() != na6 + nb6) out.resize(na6 + nb6, want_tangent);
  std::vector<Vec3> ma(ka.size(), Vec3::Zero()), mb(kb.size(), Vec3::Zero());
  PairIntegration info;
  const double cutoff2 = std::isfinite(cutoff) ? cutoff * cutoff : INFINITY;
  for (const PairTerm& t : terms) {
    const beam::SectionKinematics& s1 = ka[t.i];
    const beam::SectionKinematics& s2 = kb[t.j];
    if ((s2.position - s1.position).squaredNorm() > cutoff2) {
      ++info.skipped;
      continue;
    }
    ++info.evaluated;
    const potential::PairResult pr =
        t.offset ? potential::evaluate_pair(OffsetLaw(law, t.R0, t.Psi0), s1.position, s1.triad,
                                            s2.position, s2.triad, want_tangent)
                 : potential::evaluate_pair(law, s1.position, s1.triad, s2.position, s2.triad,
                                            want_tangent);
    out.energy += t.weight * pr.pi;
    if (kPerSample)
      scatter.add(t.i, t.j, pr.residual, want_tangent ? &pr.tangent : nullptr, t.weight);
    else
      scatter_pair_reference(&s1, 0, &s2, na6, pr.residual,
                             want_tangent ? &pr.tangent : nullptr, t.weight, out);
    if (want_tangent) {
      ma[t.i] += t.weight * pr.m1;
      mb[t.j] += t.weight * pr.m2;
    }
    // Per unit length of the sample's own beam: divide by its own weight factor later;
    // here the partner weight is t.weight / own weight, supplied by the caller's rule.
    if (loads_a) {
      SampleLoad& l = (*loads_a)[t.i];
      l.energy += t.weight * pr.pi;
      l.force -= t.weight * pr.f1;
      l.moment -= t.weight * pr.m1;
    }
    if (loads_b) {
      SampleLoad& l = (*loads_b)[t.j];
      l.energy += t.weight * pr.pi;
      l.force -= t.weight * pr.f2;
      l.moment -= t.weight * pr.m2;
    }
  }
  if (kPerSample) scatter.finish(0, na6, out);
  if (want_tangent) {
    for (std::size_t i = 0; i < ka.size(); ++i) add_spin_stiffness(a, ka[i], ma[i], 0, out);
    for (std::size_t j = 0; j < kb.size(); ++j) add_spin_stiffness(b, kb[j], mb[j], na6, out);
  }
  return info;
}

}  // namespace

PairIntegration integrate_pairs(const potential::SsipLaw& law, const ElementView& a,
                                const std::vector<beam::SectionKinematics>& ka,
                                const ElementView& b,
                                const std::vector<beam::SectionKinematics>& kb,
                                const std::vector<PairTerm>& terms, double cutoff,
                                bool want_tangent, LocalSystem& out,
                                std::vector<SampleLoad>* loads_a,
                                std::vector<SampleLoad>* loads_b) {
  return integrate<true>(law, a, ka, b, kb, terms, cutoff, want_tangent, out, loads_a, loads_b);
}

PairIntegration integrate_pairs_reference(const potential::SsipLaw& law, const ElementView& a,
                                          const std::vector<beam::SectionKinematics>& ka,
                                          const ElementView& b,
                                          const std::vector<beam::SectionKinematics>& kb,
                                          const std::vector<PairTerm>& terms, double cutoff,
                                          bool want_tangent, LocalSystem& out,
                                          std::vector<SampleLoad>* loads_a,
                                          std::vector<SampleLoad>* loads_b) {
  return integrate<false>(law, a, ka, b, kb, terms, cutoff, want_tangent, out, loads_a, loads_b);
}

}  // namespace sectio::interaction
