#include "potential/molecule_potential.hpp"

#include "potential/custom_potential.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sectio::potential {

MoleculePotential::MoleculePotential(std::vector<PotentialTerm> terms, double x_reg)
    : terms_(std::move(terms)) {
  for (const auto& t : terms_) {
    if (t.kind == PotentialTerm::Kind::LennardJones && !(t.sigma > 0))
      throw std::invalid_argument("lennard_jones sigma must be positive");
    if ((t.kind == PotentialTerm::Kind::Debye || t.kind == PotentialTerm::Kind::SoftExponential) &&
        !(t.lambda > 0))
      throw std::invalid_argument("debye_length / length must be positive");
    if (t.kind == PotentialTerm::Kind::Power && !std::isfinite(t.m))
      throw std::invalid_argument("power exponent m must be finite");
    if ((t.kind == PotentialTerm::Kind::Formula || t.kind == PotentialTerm::Kind::Table) &&
        !t.custom)
      throw std::invalid_argument("a formula or table term needs its Phi(x)");
  }
  set_regularization(x_reg);
}

void MoleculePotential::set_regularization(double x_reg) {
  if (!(x_reg >= 0) || !std::isfinite(x_reg))
    throw std::invalid_argument("x_reg must be >= 0 and finite");
  // A table is not defined below its first sample: the regularization takes over there.
  if (const double x0 = domain_start(); x0 > 0 && !(x_reg >= x0)) {
    std::ostringstream m;
    m << "a table law starts at its first sample x = " << x0
      << ": give x_reg >= " << x0 << " (below x_reg the potential is continued by the "
      << "regularization; got x_reg = " << x_reg << ")";
    throw std::invalid_argument(m.str());
  }
  x_reg_ = x_reg;
  if (x_reg_ > 0) {
    const PhiValue r = raw(x_reg_);
    // dPhi/ds = Phi'/(2x), d2Phi/ds2 = (Phi'' - Phi'/x)/(4 x^2)
    P0_ = r.phi;
    P1_ = 0.5 * r.g;
    P2_ = 0.25 * r.h;
  }
}

MoleculePotential MoleculePotential::power(double k, double m, double x_reg) {
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Power;
  t.k = k;
  t.m = m;
  return MoleculePotential({t}, x_reg);
}
MoleculePotential MoleculePotential::lennard_jones(double epsilon, double sigma, double x_reg) {
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::LennardJones;
  t.epsilon = epsilon;
  t.sigma = sigma;
  return MoleculePotential({t}, x_reg);
}
MoleculePotential MoleculePotential::coulomb(double k, double x_reg) { return power(k, 1.0, x_reg); }
MoleculePotential MoleculePotential::debye(double k, double debye_length, double x_reg) {
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::Debye;
  t.k = k;
  t.lambda = debye_length;
  return MoleculePotential({t}, x_reg);
}
MoleculePotential MoleculePotential::steric_power(double k, double x_reg) {
  return power(k, 12.0, x_reg);
}
MoleculePotential MoleculePotential::soft_exponential(double k, double length) {
  PotentialTerm t;
  t.kind = PotentialTerm::Kind::SoftExponential;
  t.k = k;
  t.lambda = length;
  return MoleculePotential({t}, 0.0);
}

PhiValue MoleculePotential::raw(double x) const {
  PhiValue v;
  for (const auto& t : terms_) {
    double p = 0, d1 = 0, d2 = 0;
    switch (t.kind) {
      case PotentialTerm::Kind::Power: {
        // integer exponents (vdW 6, steric 12, Coulomb 1) by multiplication: pow is the
        // dominant cost of the quadrature law otherwise
        const int mi = static_cast<int>(t.m);
        if (mi == t.m && mi >= 1 && mi <= 24) {
          const double ix = 1.0 / x;
          double q = 1.0, b = ix;
          for (int e = mi; e > 0; e >>= 1, b *= b)
            if (e & 1) q *= b;
          p = t.k * q;
        } else {
          p = t.k * std::pow(x, -t.m);
        }
        d1 = -t.m * p / x;
        d2 = t.m * (t.m + 1.0) * p / (x * x);
        break;
      }
      case PotentialTerm::Kind::LennardJones: {
        const double s2 = (t.sigma / x) * (t.sigma / x), s6 = s2 * s2 * s2, s12 = s6 * s6;
        p = 4.0 * t.epsilon * (s12 - s6);
        d1 = 4.0 * t.epsilon * (-12.0 * s12 + 6.0 * s6) / x;
        d2 = 4.0 * t.epsilon * (156.0 * s12 - 42.0 * s6) / (x * x);
        break;
      }
      case PotentialTerm::Kind::Debye: {
        const double e = std::exp(-x / t.lambda);
        p = t.k * e / x;
        d1 = -p * (1.0 / t.lambda + 1.0 / x);
        d2 = p * ((1.0 / t.lambda + 1.0 / x) * (1.0 / t.lambda + 1.0 / x) + 1.0 / (x * x));
        break;
      }
      case PotentialTerm::Kind::SoftExponential: {
        p = t.k * std::exp(-x / t.lambda);
        d1 = -p / t.lambda;
        d2 = p / (t.lambda * t.lambda);
        break;
      }
      case PotentialTerm::Kind::Formula:
      case PotentialTerm::Kind::Table: t.custom->evaluate(x, p, d1, d2); break;
    }
    v.phi += p;
    v.d1 += d1;
    v.d2 += d2;
  }
  v.g = v.d1 / x;
  v.h = (v.d2 - v.g) / (x * x);
  return v;
}

PhiValue MoleculePotential::evaluate(double x) const {
  if (x_reg_ > 0 && x < x_reg_) {
    const double ds = x * x - x_reg_ * x_reg_;
    PhiValue v;
    v.phi = P0_ + P1_ * ds + 0.5 * P2_ * ds * ds;
    const double dphids = P1_ + P2_ * ds;
    v.g = 2.0 * dphids;
    v.h = 4.0 * P2_;
    v.d1 = v.g * x;
    v.d2 = v.g + v.h * x * x;
    return v;
  }
  return raw(x);
}

PhiValue MoleculePotential::evaluate_squared(double s) const {
  if (x_reg_ > 0 && s < x_reg_ * x_reg_) return evaluate(std::sqrt(s));
  return raw(std::sqrt(s));
}

double MoleculePotential::domain_start() const {
  double x0 = 0;
  for (const auto& t : terms_)
    if (t.custom) x0 = std::max(x0, t.custom->domain_start());
  return x0;
}

bool MoleculePotential::single_power(double& k, double& m) const {
  if (terms_.size() != 1 || terms_[0].kind != PotentialTerm::Kind::Power) return false;
  k = terms_[0].k;
  m = terms_[0].m;
  return true;
}

std::string MoleculePotential::describe() const {
  std::ostringstream os;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const auto& t = terms_[i];
    if (i) os << " + ";
    switch (t.kind) {
      case PotentialTerm::Kind::Power: os << t.k << " x^-" << t.m; break;
      case PotentialTerm::Kind::LennardJones:
        os << "LJ(eps=" << t.epsilon << ", sigma=" << t.sigma << ")";
        break;
      case PotentialTerm::Kind::Debye: os << t.k << " exp(-x/" << t.lambda << ")/x"; break;
      case PotentialTerm::Kind::SoftExponential: os << t.k << " exp(-x/" << t.lambda << ")"; break;
      case PotentialTerm::Kind::Formula:
      case PotentialTerm::Kind::Table: os << t.custom->describe(); break;
    }
  }
  if (x_reg_ > 0) os << " [regularized below " << x_reg_ << "]";
  return os.str();
}

}  // namespace sectio::potential
