#include "io/representable.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

#include "section/section_stiffness.hpp"

namespace sectio::io {

namespace {

using K = model::SectionDefinition::Kind;
using G = model::GeometryDefinition::Kind;

// Largest coordinate (and length): its square must not overflow (Eigen's norm() squares).
constexpr double kMaxCoordinate = 1e150;
// Smallest node spacing: the element stiffness scales like EI / h^3.
constexpr double kMinSpacing = 1e-150;
// Smallest node spacing relative to the coordinates: 1e-12 leaves about four digits of
// the spacing above the round-off of the positions.
constexpr double kMinRelativeSpacing = 1e-12;

// The shortest text that reads back as v.
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool normal_positive(double v) {
  return std::isfinite(v) && v >= std::numeric_limits<double>::min();
}

std::string idx(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

double curve_length(const model::GeometryDefinition& g) {
  switch (g.kind) {
    case G::Line: return (g.end - g.start).stableNorm();
    case G::Arc: return g.radius * std::abs(g.angle_deg) * std::numbers::pi / 180.0;
    case G::Helix: {
      const double h = g.pitch / (2 * std::numbers::pi);
      return 2 * std::numbers::pi * g.turns * std::sqrt(g.radius * g.radius + h * h);
    }
    case G::Polyline: {
      double l = 0;
      for (std::size_t i = 1; i < g.points.size(); ++i)
        l += (g.points[i] - g.points[i - 1]).stableNorm();
      return l;
    }
  }
  return 0;
}

double node_spacing(const model::BeamDefinition& b) {
  return curve_length(b.geometry) / (double(b.elements) * double(std::max(1, b.order)));
}

}  // namespace

SizeProblem section_size_problem(const model::BeamDefinition& b) {
  const model::SectionDefinition& s = b.section;
  section::SectionStiffness c;
  bool from_material = false;
  std::string size_key;  // the shape's first size, blamed for a stiffness out of scale
  if (s.kind != K::Direct) {
    // Which size key is blamed: the one that under- or overflows.
    std::vector<std::pair<std::string, double>> sizes;
    switch (s.kind) {
      case K::Circle: sizes = {{"radius", s.radius}}; break;
      case K::Annulus: sizes = {{"radius", s.radius}, {"inner_radius", s.inner_radius}}; break;
      case K::Rectangle: sizes = {{"width", s.width}, {"height", s.height}}; break;
      case K::Ellipse: sizes = {{"a", s.a}, {"b", s.b}}; break;
      case K::Direct: break;
    }
    size_key = "section." + sizes.front().first;
    section::SectionGeometry g;
    bool ok = true;
    try {
      switch (s.kind) {
        case K::Circle: g = section::circle_geometry(s.radius); break;
        case K::Annulus:
          // an inner radius of 0 is a full circle (annulus_geometry wants it positive)
          g = s.inner_radius > 0 ? section::annulus_geometry(s.radius, s.inner_radius)
                                 : section::circle_geometry(s.radius);
          break;
        case K::Rectangle: g = section::rectangle_geometry(s.width, s.height); break;
        case K::Ellipse: g = section::ellipse_geometry(s.a, s.b); break;
        case K::Direct: break;
      }
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && normal_positive(g.area) && normal_positive(g.I2) && normal_positive(g.I3) &&
         normal_positive(g.J);
    if (!ok) {
      const bool overflow =
          !(std::isfinite(g.area) && std::isfinite(g.I2) && std::isfinite(g.I3) &&
            std::isfinite(g.J)) ||
          std::any_of(sizes.begin(), sizes.end(), [](const auto& p) { return p.second > 1; });
      // the largest size overflows; the smallest (or, for an annulus, the wall) underflows
      auto pick = sizes.begin();
      if (s.kind == K::Annulus && !overflow && s.inner_radius > 0)
        pick = sizes.begin() + 1;  // radius - inner_radius is what vanishes
      else
        for (auto it = sizes.begin(); it != sizes.end(); ++it)  // (an inner radius 0 is fine)
          if (it->second > 0 && (overflow ? it->second > pick->second : it->second < pick->second))
            pick = it;
      return {"section." + pick->first,
              pick->first + " " + num(pick->second) + " gives a section of area " + num(g.area) +
                  ", second moments " + num(g.I2) + ", " + num(g.I3) + " and torsion constant " +
                  num(g.J) + ": these must be positive normal doubles, but the size " +
                  (overflow ? "overflows" : "underflows") +
                  " double precision (rescale the unit of length)"};
    }
    if (s.youngs_modulus > 0) {
      try {
        c = section::stiffness_from_geometry(g, s.youngs_modulus, s.poisson_ratio,
                                             s.shear_factor);
        from_material = true;
      } catch (const std::exception&) {
      }
    }
  }
  const char* names[] = {"EA", "GA2", "GA3", "GIT", "EI2", "EI3"};
  const std::optional<double>* given[] = {&s.EA, &s.GA2, &s.GA3, &s.GIT, &s.EI2, &s.EI3};
  double* values[] = {&c.EA, &c.GA2, &c.GA3, &c.GIT, &c.EI2, &c.EI3};
  for (int i = 0; i < 6; ++i) {
    if (*given[i]) *values[i] = **given[i];
    if (!*given[i] && !from_material) continue;  // reported by the reader already
    if (!normal_positive(*values[i])) {
      const double v = *values[i];
      if (*given[i])
        return {std::string("stiffness.") + names[i],
                "expected a positive normal double (>= 2.2e-308), got " + num(v)};
      return {"material.youngs_modulus",
              "youngs_modulus " + num(s.youngs_modulus) + " with this section gives " + names[i] +
                  " = " + num(v) + ": the six stiffness values must be positive normal doubles, "
                  "but this one " + (std::isfinite(v) ? "underflows" : "overflows") +
                  " double precision (rescale the units)"};
    }
  }
  if (!b.internal_elasticity || !(from_material || s.kind == K::Direct)) return {};
  // The element tangent: EA/h, GA/h and EI/h, GIT/h (rotations) and the shear coupling
  // GA h, with h the node spacing; each must be representable with margin, and the bending
  // must not vanish in the round-off of the shear coupling (GA h^2 / EI <= 1e14).
  const double h = node_spacing(b);
  if (!(h > 0) || !std::isfinite(h)) return {};  // reported by geometry_size_problem
  // a given value at its key; one from the material at youngs_modulus if that is extreme,
  // else at the section's size
  const bool extreme_modulus = !(s.youngs_modulus >= 1e-100 && s.youngs_modulus <= 1e100);
  auto key_of = [&](int i, bool scale) {
    if (*given[i]) return std::string("stiffness.") + names[i];
    return scale && extreme_modulus ? std::string("material.youngs_modulus") : size_key;
  };
  for (int i = 0; i < 6; ++i) {
    const double k = *values[i] / h;
    if (!(k >= 1e-200 && k <= 1e200))
      return {key_of(i, true), std::string(names[i]) + " = " + num(*values[i]) +
                             " over the node spacing h = " + num(h) + " gives an element stiffness " +
                             names[i] + "/h = " + num(k) +
                             " outside 1e-200..1e200, which double precision cannot carry "
                             "through the tangent and its solve (rescale the units)"};
  }
  for (int ga : {1, 2})
    for (int ei : {4, 5}) {
      const double ratio = *values[ga] * h * h / *values[ei];
      if (!(ratio <= 1e14))
        return {key_of(ei, false), std::string(names[ga]) + " h^2 / " + names[ei] + " = " + num(ratio) +
                                " (node spacing h = " + num(h) + ") is above 1e14: the bending "
                                "stiffness is lost in the round-off of the shear stiffness and "
                                "the tangent is singular (use more elements or a stiffer bending "
                                "section)"};
    }
  return {};
}

SizeProblem geometry_size_problem(const model::BeamDefinition& b) {
  const model::GeometryDefinition& g = b.geometry;
  // every coordinate and size, with its key
  std::vector<std::pair<std::string, double>> values;
  auto add3 = [&](const std::string& key, const Eigen::Vector3d& v) {
    for (std::size_t i = 0; i < 3; ++i) values.emplace_back(idx(key, i), v(Eigen::Index(i)));
  };
  switch (g.kind) {
    case G::Line: add3("geometry.start", g.start); add3("geometry.end", g.end); break;
    case G::Arc:
      add3("geometry.center", g.center);
      values.emplace_back("geometry.radius", g.radius);
      break;
    case G::Helix:
      add3("geometry.center", g.center);
      values.emplace_back("geometry.radius", g.radius);
      values.emplace_back("geometry.pitch", g.pitch);
      values.emplace_back("geometry.turns", g.turns);
      break;
    case G::Polyline:
      for (std::size_t i = 0; i < g.points.size(); ++i)
        add3(idx("geometry.points", i), g.points[i]);
      break;
  }
  double scale = 0;  // largest coordinate
  for (const auto& [key, v] : values) {
    if (!(std::abs(v) <= kMaxCoordinate))
      return {key, "expected |value| <= " + num(kMaxCoordinate) +
                       " (squared lengths must be representable in double precision), got " +
                       num(v)};
    if (key != "geometry.turns") scale = std::max(scale, std::abs(v));
  }
  if (!(std::abs(g.twist_deg) <= 1e12))
    return {"geometry.twist",
            "expected |twist| <= 1e12 degrees (the angles of the sections lose all precision), "
            "got " + num(g.twist_deg)};
  // the key of what sets the length; every polyline segment above the round-off
  const std::string length_key = g.kind == G::Line    ? "geometry.end"
                                 : g.kind == G::Arc   ? "geometry.radius"
                                 : g.kind == G::Helix ? "geometry.turns"
                                                      : "geometry.points";
  for (std::size_t i = 1; i < g.points.size(); ++i) {
    const double l = (g.points[i] - g.points[i - 1]).stableNorm();
    if (!(l >= kMinSpacing) || !(l >= kMinRelativeSpacing * scale))
      return {idx("geometry.points", i),
              "the segment from the previous point has length " + num(l) + ", below " +
                  num(std::max(kMinSpacing, kMinRelativeSpacing * scale)) +
                  " (1e-150, and 1e-12 x the largest coordinate " + num(scale) +
                  "): it is lost in the round-off of the coordinates"};
  }
  const double length = curve_length(g);
  if (!(length <= kMaxCoordinate))
    return {length_key, "the beam's length " + num(length) + " is above " +
                            num(kMaxCoordinate) + " (rescale the unit of length)"};
  const double nodes = double(b.elements) * double(std::max(1, b.order));
  const double h = length / nodes;
  const double floor = std::max(kMinSpacing, kMinRelativeSpacing * scale);
  if (!(h >= floor)) {
    // too many elements for a representable length, or a length lost in round-off
    const bool mesh = length / std::max(1, b.order) >= floor;
    return {mesh ? "elements" : length_key,
            "the node spacing length / (elements x order) = " + num(length) + " / " +
                num(nodes) + " = " + num(h) + " is below " + num(floor) +
                " (1e-150, and 1e-12 x the largest coordinate " + num(scale) +
                "): the positions of the nodes would be lost in round-off" +
                (mesh ? "; give fewer elements" : "; rescale the unit of length")};
  }
  return {};
}

}  // namespace sectio::io
