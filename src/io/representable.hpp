#pragma once
// Physical sizes of a beam that double precision cannot carry through the solve (issue 20.6):
// a radius of 1e-300 whose area underflows to 0, coordinates of +-1e308 whose differences
// overflow, a node spacing that is lost in the round-off of its coordinates. The model
// reader asks these checks at the beam's keys, so the message names FILE:LINE:COL and the
// key instead of an element's or a section's message found only when the model is built.
#include <string>

#include "model/model_definition.hpp"

namespace sectio::io {

// A problem and the key of the beam it is at, relative to the beam ("section.radius",
// "geometry.end", "material.youngs_modulus", "stiffness.EA"); empty message: none.
struct SizeProblem {
  std::string key;
  std::string message;
  bool empty() const { return message.empty(); }
};

// The section's area, second moments and torsion constant, and the six stiffness values
// (from the material or given), must be positive normal doubles.
SizeProblem section_size_problem(const model::BeamDefinition& b);

// Coordinates, their differences and the curve's length must be finite with squares that
// do not overflow (|x| <= 1e150), and the node spacing length / (elements x order) must be
// at least 1e-150 and well above the round-off of the coordinates (1e-12 max |x|).
SizeProblem geometry_size_problem(const model::BeamDefinition& b);

}  // namespace sectio::io
