#include "potential/disk_closed_form_law.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace sectio::potential {

namespace {
constexpr const char* kOverlap = "disk small-gap law: sections overlap";
LawValue from_jet(const Jet& j, bool want_hessian) {
  LawValue v;
  v.pi = j.v;
  v.gradient = j.g;
  if (want_hessian) v.hessian = 0.5 * (j.H + j.H.transpose());
  return v;
}
void require_disk(const section::CrossSection& s) {
  using section::ShapeKind;
  if ((s.shape.kind != ShapeKind::Circle && s.shape.kind != ShapeKind::Annulus) ||
      !s.density.is_uniform())
    throw std::invalid_argument("closed-form disk law needs homogeneous circular sections");
}
}  // namespace

DiskLargeSeparationLaw::DiskLargeSeparationLaw(double k, double m, double rho1, double area1,
                                               double beta1, double rho2, double area2,
                                               double beta2, int terms)
    : C_(k * rho1 * rho2 * area1 * area2), m_(m), b1_(beta1), b2_(beta2), terms_(terms) {
  if (terms != 0 && terms != 2) throw std::invalid_argument("terms must be 0 or 2");
}

DiskLargeSeparationLaw DiskLargeSeparationLaw::from_sections(const section::CrossSection& s1,
                                                             const section::CrossSection& s2,
                                                             const MoleculePotential& phi,
                                                             int terms) {
  require_disk(s1);
  require_disk(s2);
  double k, m;
  if (!phi.single_power(k, m))
    throw std::invalid_argument("closed-form disk law needs a single power law k x^-m");
  auto beta = [](const section::Shape& s) {
    return (s.radius * s.radius + s.inner_radius * s.inner_radius) / 4.0;
  };
  const auto m1 = section::exact_moments(s1.shape), m2 = section::exact_moments(s2.shape);
  return DiskLargeSeparationLaw(k, m, s1.density.value, m1.area, beta(s1.shape), s2.density.value,
                                m2.area, beta(s2.shape), terms);
}

// The law as one formula over J = double (value), Jet1 (gradient) or Jet (Hessian).
template <class J>
J DiskLargeSeparationLaw::pi_as(const Vec3& R21, const Vec3& Psi21) const {
  const std::array<J, 3> R = jet_R_as<J>(R21);
  const J d2 = jet_dot(R, R);
  J pi = jet_pow(d2, -0.5 * m_);  // d^-m
  if (terms_ == 2) {
    const std::array<J, 3> n2 = jet_axis2_as<J>(Psi21);
    const J a2 = jet_dot(n2, R);
    const J q = b1_ * (R[0] * R[0]) + b2_ * (a2 * a2);
    pi = pi + (0.5 * m_ * m_ * (b1_ + b2_)) * jet_pow(d2, -0.5 * m_ - 1.0) -
         (0.5 * m_ * (m_ + 2.0)) * (jet_pow(d2, -0.5 * m_ - 2.0) * q);
  }
  return C_ * pi;
}

LawValue DiskLargeSeparationLaw::evaluate(const Vec3& R21, const Vec3& Psi21,
                                          bool want_hessian) const {
  return evaluate(R21, Psi21, want_hessian ? Order::hessian : Order::gradient);
}

LawValue DiskLargeSeparationLaw::evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const {
  LawValue v;
  if (order == Order::value) {
    v.pi = pi_as<double>(R21, Psi21);
  } else if (order == Order::gradient) {
    const Jet1 j = pi_as<Jet1>(R21, Psi21);
    v.pi = j.v;
    v.gradient = j.g;
  } else {
    v = from_jet(pi_as<Jet>(R21, Psi21), true);
  }
  return v;
}

// The reference: the second-order jet on every path (the code before the order paths).
LawValue DiskLargeSeparationLaw::evaluate_reference(const Vec3& R21, const Vec3& Psi21,
                                                    bool want_hessian) const {
  return from_jet(pi_as<Jet>(R21, Psi21), want_hessian);
}

double DiskSmallGapLaw::gamma_factor(double m) {
  if (m == 6) return 3.0 * std::numbers::pi / 32.0;  // exact, keeps the vdW law as it was
  // Through lgamma: tgamma overflows for m > ~170; every argument is > 0 for m > 3.5.
  return std::exp(std::lgamma(m - 3.5) + std::lgamma(0.5 * (m - 1)) - std::lgamma(m - 2) -
                  std::lgamma(0.5 * m - 1));
}

double DiskSmallGapLaw::prefactor(double k, double m, double rho1, double radius1, double rho2,
                                  double radius2) {
  if (!(m > 3.5)) throw std::invalid_argument("disk small-gap law needs m > 3.5");
  const double Reff = radius1 * radius2 / (radius1 + radius2), base = k * rho1 * rho2;
  if (m == 6)  // 2 pi/16 C_6 = 3 pi^2/256, in the historical order of operations (bit for bit)
    return base * 3.0 * std::numbers::pi * std::numbers::pi / 256.0 * std::sqrt(2.0 * Reff);
  return base * (2.0 * std::numbers::pi / ((m - 2) * (m - 2))) * gamma_factor(m) *
         std::sqrt(2.0 * Reff);
}

std::vector<DiskSmallGapLaw::Term> DiskSmallGapLaw::power_terms(const MoleculePotential& phi) {
  std::vector<Term> out;
  for (const PotentialTerm& t : phi.terms()) {
    switch (t.kind) {
      case PotentialTerm::Kind::Power:
        if (!(t.m > 3.5)) {
          std::ostringstream m;
          m << "the small-gap disk law exists for power terms with m > 3.5 only (got m = " << t.m
            << "; coulomb is m = 1): the disk-disk integral is then not dominated by the gap";
          throw std::invalid_argument(m.str());
        }
        out.push_back({t.k, t.m});
        break;
      case PotentialTerm::Kind::LennardJones: {
        const double s6 = std::pow(t.sigma, 6);
        out.push_back({4.0 * t.epsilon * s6 * s6, 12.0});
        out.push_back({-4.0 * t.epsilon * s6, 6.0});
        break;
      }
      case PotentialTerm::Kind::Debye:
      case PotentialTerm::Kind::SoftExponential:
        throw std::invalid_argument(
            "the small-gap disk law needs power terms k x^-m (m > 3.5) and Lennard-Jones terms "
            "only; debye and soft_exponential have no small-gap closed form (use quadrature)");
      case PotentialTerm::Kind::Formula:
      case PotentialTerm::Kind::Table:
        throw std::invalid_argument(
            "the small-gap disk law needs power terms k x^-m (m > 3.5) and Lennard-Jones terms "
            "only; a formula or table law has no closed form (use quadrature)");
    }
  }
  if (out.empty()) throw std::invalid_argument("the small-gap disk law needs a molecule law");
  return out;
}

DiskSmallGapLaw::DiskSmallGapLaw(const std::vector<Term>& terms, double rho1, double radius1,
                                 double rho2, double radius2,
                                 const GapRegularization& regularization)
    : Rsum_(radius1 + radius2) {
  if (!(radius1 > 0 && radius2 > 0))
    throw std::invalid_argument("disk small-gap law needs positive radii");
  for (const Term& t : terms)
    sum_.powers.push_back({prefactor(t.k, t.m, rho1, radius1, rho2, radius2), 3.5 - t.m});
  if (regularization.kind == GapRegularization::Kind::None) return;
  sum_.regularize(regularization);
  // Core below d_core: quadratic in s = d^2 matching pi(d) to second order at d_core
  // (dpi/ds = pi'/(2d), d2pi/ds2 = (pi'' - pi'/d)/(4 d^2)).
  d_core_ = 0.01 * Rsum_;
  const GapValue c = of_gap(d_core_ - Rsum_);
  P0_ = c.pi;
  P1_ = c.d1 / (2.0 * d_core_);
  P2_ = (c.d2 - c.d1 / d_core_) / (4.0 * d_core_ * d_core_);
}

void GapPowerSum::regularize(const GapRegularization& r) {
  reg = r;
  if (reg.kind == GapRegularization::Kind::None) return;
  if (!(reg.g_reg > 0) || !std::isfinite(reg.g_reg))
    throw std::invalid_argument("gap regularization needs a finite g_reg > 0");
  at_reg = unregularized(reg.g_reg);
}

GapPowerSum::Value GapPowerSum::unregularized(double g, Order order) const {
  Value v;
  if (order == Order::value) {
    for (const Power& p : powers) v.pi += p.c * std::pow(g, p.e);
  } else if (order == Order::gradient) {
    for (const Power& p : powers) {
      const double t = p.c * std::pow(g, p.e);
      v.pi += t;
      v.d1 += p.e * t / g;
    }
  } else {
    for (const Power& p : powers) {
      const double t = p.c * std::pow(g, p.e);
      v.pi += t;
      v.d1 += p.e * t / g;
      v.d2 += p.e * (p.e - 1.0) * t / (g * g);
    }
  }
  return v;
}

GapPowerSum::Value GapPowerSum::of_gap(double g, const char* overlap, Order order) const {
  using K = GapRegularization::Kind;
  if (reg.kind == K::None) {
    if (!(g > 0)) {
      std::ostringstream m;
      m << overlap << " (gap " << g << " <= 0); a gap regularization g_reg continues the law there";
      throw std::domain_error(m.str());
    }
    return unregularized(g, order);
  }
  if (g >= reg.g_reg) return unregularized(g, order);
  // Taylor continuation from g_reg: constant force (pi linear) or linear force (quadratic).
  const double dg = g - reg.g_reg;
  const Value& r = at_reg;
  if (reg.kind == K::ConstantForce) return {r.pi + r.d1 * dg, r.d1, 0.0};
  return {r.pi + r.d1 * dg + 0.5 * r.d2 * dg * dg, r.d1 + r.d2 * dg, r.d2};
}

DiskSmallGapLaw::GapValue DiskSmallGapLaw::of_gap(double g) const {
  return sum_.of_gap(g, kOverlap);
}

DiskSmallGapLaw::GapValue DiskSmallGapLaw::of_distance(double d) const {
  if (d < d_core_) {
    const double ds = d * d - d_core_ * d_core_, dpds = P1_ + P2_ * ds;
    return {P0_ + P1_ * ds + 0.5 * P2_ * ds * ds, 2.0 * d * dpds, 2.0 * dpds + 4.0 * P2_ * d * d};
  }
  return of_gap(d - Rsum_);
}

LawValue DiskSmallGapLaw::evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const {
  return evaluate(R21, Psi21, want_hessian ? Order::hessian : Order::gradient);
}

LawValue DiskSmallGapLaw::evaluate(const Vec3& R21, const Vec3&, Order order) const {
  LawValue v;
  const bool want_hessian = order == Order::hessian;
  const double d = R21.norm();
  if (d < d_core_) {  // polynomial in R21: no direction needed, finite at R21 = 0
    const double ds = d * d - d_core_ * d_core_, dpds = P1_ + P2_ * ds;
    v.pi = P0_ + P1_ * ds + 0.5 * P2_ * ds * ds;
    if (order == Order::value) return v;
    v.gradient.head<3>() = 2.0 * dpds * R21;
    if (want_hessian)
      v.hessian.block<3, 3>(0, 0) =
          2.0 * dpds * Mat3::Identity() + 4.0 * P2_ * R21 * R21.transpose();
    return v;
  }
  const GapValue f = sum_.of_gap(d - Rsum_, kOverlap, order);
  v.pi = f.pi;
  if (order == Order::value) return v;
  const Vec3 n = R21 / d;
  v.gradient.head<3>() = f.d1 * n;
  if (want_hessian) {
    const Mat3 nn = n * n.transpose();
    v.hessian.block<3, 3>(0, 0) = f.d2 * nn + (f.d1 / d) * (Mat3::Identity() - nn);
  }
  return v;
}

double DiskSmallGapVdwLaw::prefactor(double k, double rho1, double radius1, double rho2,
                                     double radius2) {
  return DiskSmallGapLaw::prefactor(k, 6.0, rho1, radius1, rho2, radius2);
}

DiskSmallGapVdwLaw::DiskSmallGapVdwLaw(double k, double rho1, double radius1, double rho2,
                                       double radius2, const GapRegularization& regularization)
    : DiskSmallGapLaw({{k, 6.0}}, rho1, radius1, rho2, radius2, regularization) {}

}  // namespace sectio::potential
