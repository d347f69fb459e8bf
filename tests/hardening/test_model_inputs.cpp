// Hardening, input: a battery of malformed `interactions`, `couplings` and
// `internal_elasticity` entries of model files (`sectio run FILE`), and one of the dynamics
// keys (`dynamics`, the beams' `mass` and `drag`, `output.track`). Every one must fail in
// the reader: an InputError with the exact line and key path, and through the command exit
// status 2, nothing on stdout, no output directory, and one message
// "error: FILE:LINE:COL: key: what". (The battery of the older blocks is
// tests/io/test_model_reader.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "app/run_command.hpp"
#include "io/model_reader.hpp"
#include "solve/linear_solver.hpp"  // have_petsc

using namespace sectio;

namespace {

// A valid file, one key per line so that every error has its own line number.
const std::string kGood =
    "beams:\n"                                                            // 1
    "  - name: A\n"                                                       // 2
    "    geometry: {type: line, start: [0, 0, 0], end: [2, 0, 0]}\n"      // 3
    "    elements: 2\n"                                                   // 4
    "    order: 2\n"                                                      // 5
    "    section: {shape: circle, radius: 0.1}\n"                         // 6
    "    material: {youngs_modulus: 1000, poisson_ratio: 0.3}\n"          // 7
    "  - name: B\n"                                                       // 8
    "    geometry: {type: line, start: [0, 0.5, 0], end: [2, 0.5, 0]}\n"  // 9
    "    section: {shape: circle, radius: 0.1}\n"                         // 10
    "    material: {youngs_modulus: 1000, poisson_ratio: 0.3}\n"          // 11
    "  - name: S\n"                                                       // 12
    "    internal_elasticity: false\n"                                    // 13
    "    geometry: {type: line, start: [0, 0, 1], end: [2, 0, 1]}\n"      // 14
    "    elements: 4\n"                                                   // 15
    "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n"    // 16
    "supports:\n"                                                         // 17
    "  - {beam: A, at: start, fix: all}\n"                                // 18
    "interactions:\n"                                                     // 19
    "  - name: vdw\n"                                                     // 20
    "    between: [A, B]\n"                                               // 21
    "    potential: {type: power, k: -1, m: 6}\n"                         // 22
    "    ssip: quadrature\n"                                              // 23
    "    resolution: 3\n"                                                 // 24
    "    density: 1\n"                                                    // 25
    "    points: 4\n"                                                     // 26
    "    segments: 1\n"                                                   // 27
    "    cutoff: 1.5\n"                                                   // 28
    "  - within: S\n"                                                     // 29
    "    range: 0.1\n"                                                    // 30
    "    ssip: elastic_limit\n"                                           // 31
    "couplings:\n"                                                        // 32
    "  - name: joint\n"                                                   // 33
    "    a: {beam: A, at: end}\n"                                         // 34
    "    b: {beam: B, at: start}\n"                                       // 35
    "    method: penalty\n"                                               // 36
    "    penalty: {translational: 1.0e6, rotational: 1.0e4}\n"            // 37
    "    components: [x, y, z, rx, ry, rz]\n";                            // 38

// `base` with lines first..last (1-based) replaced by `text` (one or more lines, or none);
// last = first - 1 inserts before line `first` (or at the end).
std::string edit_lines(const std::string& base, int first, int last, const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(base);
  for (std::string l; std::getline(in, l);) lines.push_back(l + "\n");
  lines.erase(lines.begin() + (first - 1), lines.begin() + last);
  if (!text.empty()) lines.insert(lines.begin() + (first - 1), text + "\n");
  std::string out;
  for (const auto& l : lines) out += l;
  return out;
}
std::string with_lines(int first, int last, const std::string& text) {
  return edit_lines(kGood, first, last, text);
}
std::string with_line(int line, const std::string& text) { return with_lines(line, line, text); }
std::string insert_at(int line, const std::string& text) {
  return with_lines(line, line - 1, text);
}

struct Case {
  std::string name, text;
  int line;             // expected line
  std::string key;      // expected key path (exact)
  std::string message;  // expected fragment of the message
};

std::vector<Case> battery() {
  return {
      // --- interactions: which pairs --------------------------------------------------
      {"between one beam", with_line(21, "    between: [A]"), 21, "interactions[0].between",
       "expected all or a list of two beam names, got a list of 1 items"},
      {"between a number", with_line(21, "    between: 3"), 21, "interactions[0].between",
       "expected all or a list of two beam names"},
      {"between the same beam", with_line(21, "    between: [A, A]"), 21,
       "interactions[0].between[1]",
       "the two beams must differ (a beam with itself is 'within: A')"},
      {"between unknown beam", with_line(21, "    between: [A, b]"), 21,
       "interactions[0].between[1]", "unknown beam 'b' (did you mean 'B'?)"},
      {"between and within", insert_at(22, "    within: A"), 22, "interactions[0].within",
       "either 'between' or 'within', not both"},
      {"neither between nor within", with_line(21, ""), 20, "interactions[0].between",
       "missing required key 'between'"},
      {"within unknown beam", with_line(29, "  - within: T"), 29, "interactions[1].within",
       "unknown beam 'T'"},
      {"range with between", insert_at(22, "    range: 0.1"), 22, "interactions[0].range",
       "only for an interaction within one beam"},
      {"range negative", with_line(30, "    range: -0.1"), 30, "interactions[1].range",
       "expected a positive number, got -0.1"},
      {"exclusion not below range", insert_at(31, "    exclusion: 0.1"), 31,
       "interactions[1].exclusion", "expected a number smaller than range 0.1, got 0.1"},
      {"exclusion beyond the beam", with_line(30, "    exclusion: 2"), 30,
       "interactions[1].exclusion", "smaller than the length 2 of beam 'S'"},
      {"exclusion with elastic_limit", insert_at(31, "    exclusion: 0.05"), 31,
       "interactions[1].exclusion", "exclusion must be 0"},
      // --- interactions: the law ------------------------------------------------------
      {"unknown ssip", with_line(23, "    ssip: quadratur"), 23, "interactions[0].ssip",
       "unknown ssip law 'quadratur' (did you mean 'quadrature'?)"},
      {"ssip empty", with_line(23, "    ssip:"), 23, "interactions[0].ssip", "expected a law name"},
      {"ssip table without file", with_line(23, "    ssip: table"), 23, "interactions[0].ssip",
       "a table needs a file"},
      {"ssip unknown type", with_line(23, "    ssip: {type: exact}"), 23,
       "interactions[0].ssip.type", "unknown ssip law 'exact'"},
      {"elastic_limit between beams", with_line(23, "    ssip: elastic_limit"), 23,
       "interactions[0].ssip", "it needs 'within: BEAM' and 'range'"},
      {"elastic_limit without range", with_line(30, ""), 30, "interactions[1].ssip",
       "it needs 'within: BEAM' and 'range'"},
      {"elastic_limit without offset", insert_at(32, "    reference_offset: false"), 32,
       "interactions[1].reference_offset", "reference_offset must be true"},
      {"elastic_limit with potential", insert_at(32, "    potential: {type: power, k: 1, m: 6}"),
       32, "interactions[1].potential", "'potential' is not used by ssip elastic_limit"},
      {"potential missing", with_line(22, ""), 20, "interactions[0].potential",
       "missing required key 'potential'"},
      {"potential sigma zero",
       with_line(22, "    potential: {type: lennard_jones, epsilon: 1, sigma: 0}"), 22,
       "interactions[0].potential.sigma", "must be positive"},
      {"potential unknown type", with_line(22, "    potential: {type: pwer, k: -1, m: 6}"), 22,
       "interactions[0].potential.type", "unknown law type 'pwer'"},
      {"potential empty value",
       with_line(22, "    potential:\n      type: power\n      k:\n      m: 6"), 24,
       "interactions[0].potential.k", "missing (a number is required)"},
      {"potential nan", with_line(22, "    potential: {type: power, k: .nan, m: 6}"), 22,
       "interactions[0].potential.k", "finite number"},
      {"potential with quadratic",
       with_line(23, "    ssip: {type: quadratic, C_R: [1, 1, 1], C_Psi: [1, 1, 1]}"), 22,
       "interactions[0].potential", "'potential' is not used by ssip quadratic"},
      {"quadratic not positive definite",
       with_lines(22, 25, "    ssip: {type: quadratic, C_R: [1, -1, 1], C_Psi: [1, 1, 1]}"), 22,
       "interactions[0].ssip", "positive definite"},
      {"resolution with large_separation", with_line(23, "    ssip: large_separation"), 24,
       "interactions[0].resolution", "ssip large_separation has none"},
      {"resolution zero", with_line(24, "    resolution: 0"), 24, "interactions[0].resolution",
       "expected an integer in 1..64, got 0"},
      {"resolution huge", with_line(24, "    resolution: 100000"), 24, "interactions[0].resolution",
       "expected an integer in 1..64"},
      {"large_separation with an ellipse",
       with_lines(23, 24,
                  "    ssip: large_separation\n    section: {shape: ellipse, a: 0.1, b: 0.05}"),
       23, "interactions[0].ssip", "circular sections (circle or annulus) (beams 'A' and 'B')"},
      {"small_gap with coulomb",
       with_lines(22, 24, "    potential: {type: coulomb, k: 1}\n    ssip: small_gap"), 23,
       "interactions[0].ssip", "small_gap"},
      // --- interactions: densities, sections, integration ------------------------------
      {"density zero", with_line(25, "    density: 0"), 25, "interactions[0].density",
       "expected a positive number, got 0"},
      {"density three values", with_line(25, "    density: [1, 2, 3]"), 25,
       "interactions[0].density", "or a list [rho_a, rho_b], got a list of 3 items"},
      {"density list negative", with_line(25, "    density: [1, -2]"), 25,
       "interactions[0].density[1]", "expected a positive number, got -2"},
      {"density text", with_line(25, "    density: thick"), 25, "interactions[0].density",
       "expected a number, got thick"},
      {"section with a density",
       insert_at(26, "    section: {shape: circle, radius: 0.1, density: 2}"), 26,
       "interactions[0].section.density", "its own key 'interactions[0].density'"},
      {"section negative radius", insert_at(26, "    section: {shape: circle, radius: -1}"), 26,
       "interactions[0].section.radius", "must be positive"},
      {"section list within one beam",
       with_lines(29, 31,
                  "  - within: A\n    potential: {type: power, k: -1, m: 6}\n"
                  "    section: [{shape: circle, radius: 1}, {shape: circle, radius: 1}]"),
       31, "interactions[1].section", "(a list [a, b] needs 'between' two beams)"},
      {"stiffness-only beam", with_line(21, "    between: [A, S]"), 20, "interactions[0].section",
       "beam 'S' has a stiffness-only section (no shape)"},
      {"points zero", with_line(26, "    points: 0"), 26, "interactions[0].points",
       "expected an integer in 1..32, got 0"},
      {"points 33", with_line(26, "    points: 33"), 26, "interactions[0].points",
       "expected an integer in 1..32, got 33"},
      {"segments 65", with_line(27, "    segments: 65"), 27, "interactions[0].segments",
       "expected an integer in 1..64, got 65"},
      {"segments fractional", with_line(27, "    segments: 1.5"), 27, "interactions[0].segments",
       "expected an integer, got 1.5"},
      {"cutoff zero", with_line(28, "    cutoff: 0"), 28, "interactions[0].cutoff",
       "expected a positive number, got 0"},
      {"cutoff inf", with_line(28, "    cutoff: .inf"), 28, "interactions[0].cutoff",
       "expected a finite number"},
      {"reference_offset not bool", insert_at(29, "    reference_offset: sometimes"), 29,
       "interactions[0].reference_offset", "expected true or false"},
      {"duplicated interaction name", insert_at(30, "    name: vdw"), 30, "interactions[1].name",
       "duplicated interaction name 'vdw' (first defined at line 20)"},
      {"name equal to a default", with_line(20, "  - name: interaction_1"), 29,
       "interactions[1].name", "duplicated interaction name 'interaction_1'"},
      {"unknown interaction key", insert_at(29, "    colour: red"), 29, "interactions[0].colour",
       "unknown key 'colour'"},
      {"duplicated interaction key", insert_at(27, "    points: 4"), 27, "interactions[0].points",
       "duplicated key 'points'"},
      {"interactions not a list", with_lines(19, 31, "interactions: {vdw: 1}"), 19, "interactions",
       "expected a list"},
      {"internal_elasticity not bool", with_line(13, "    internal_elasticity: maybe"), 13,
       "beams[2].internal_elasticity", "expected true or false, got maybe"},
      // --- couplings: sections and frames ----------------------------------------------
      {"at a bare number", with_line(34, "    a: {beam: A, at: 3}"), 34, "couplings[0].a.at",
       "(a node is written {node: 3}, an arclength {s: 3})"},
      {"at a word", with_line(34, "    a: {beam: A, at: tip}"), 34, "couplings[0].a.at",
       "expected start, end, {node: k} or {s: arclength}, got tip"},
      {"node beyond the beam", with_line(34, "    a: {beam: A, at: {node: 5}}"), 34,
       "couplings[0].a.at.node",
       "node index 5 is beyond the last node of beam 'A' (it has elements*order + 1 = 5 nodes"},
      {"node negative", with_line(34, "    a: {beam: A, at: {node: -1}}"), 34,
       "couplings[0].a.at.node", "expected a node index >= 0, got -1"},
      {"s beyond the length", with_line(35, "    b: {beam: B, at: {s: 2.5}}"), 35,
       "couplings[0].b.at.s",
       "expected a reference arclength in [0, 2] (the length of beam 'B'), got 2.5"},
      {"s negative", with_line(35, "    b: {beam: B, at: {s: -0.1}}"), 35, "couplings[0].b.at.s",
       "in [0, 2]"},
      {"node and s", with_line(34, "    a: {beam: A, at: {node: 1, s: 0.5}}"), 34,
       "couplings[0].a.at", "expected exactly one of 'node' and 's', got 2 keys"},
      {"a unknown beam", with_line(34, "    a: {beam: C, at: end}"), 34, "couplings[0].a.beam",
       "unknown beam 'C'"},
      {"a missing", with_line(34, ""), 33, "couplings[0].a", "missing required key 'a'"},
      {"b section and frame", with_line(35, "    b: {beam: B, at: start, position: [0, 0, 0]}"), 35,
       "couplings[0].b.position", "not both"},
      {"b is a", with_line(35, "    b: {beam: A, at: {node: 4}}"), 35, "couplings[0].b.at",
       "section b is section a (beam 'A' at s = 2)"},
      {"b a word", with_line(35, "    b: ground"), 35, "couplings[0].b",
       "fixed or a fixed frame {position, rotation}, got ground"},
      {"b empty frame", with_line(35, "    b: {}"), 35, "couplings[0].b", "got an empty mapping"},
      {"b rotation too short", with_line(35, "    b: {rotation: [0, 1]}"), 35,
       "couplings[0].b.rotation", "expected a list of 3 numbers, got a list of 2 items"},
      {"b typo", with_line(35, "    b: {bem: B, at: start}"), 35, "couplings[0].b.bem",
       "unknown key 'bem' (did you mean 'beam'?)"},
      // --- couplings: method, parameters, components, offset ---------------------------
      {"unknown method", with_line(36, "    method: lagrang"), 36, "couplings[0].method",
       "unknown value 'lagrang' (did you mean 'lagrange'?)"},
      {"penalty with lagrange", with_line(36, "    method: lagrange"), 37, "couplings[0].penalty",
       "'penalty' is not used by method lagrange"},
      {"penalty missing", with_line(37, ""), 33, "couplings[0].penalty",
       "missing required key 'penalty'"},
      {"penalty both zero", with_line(37, "    penalty: {translational: 0, rotational: 0}"), 37,
       "couplings[0].penalty", "both 0"},
      {"penalty negative", with_line(37, "    penalty: {translational: 1, rotational: -1}"), 37,
       "couplings[0].penalty.rotational", "expected a number >= 0, got -1"},
      {"penalty one value", with_line(37, "    penalty: {translational: 1}"), 37,
       "couplings[0].penalty.rotational", "missing required key 'rotational'"},
      {"penalty a number", with_line(37, "    penalty: 1.0e6"), 37, "couplings[0].penalty",
       "expected a mapping, got 1.0e6"},
      {"components empty", with_line(38, "    components: []"), 38, "couplings[0].components",
       "expected a non-empty list of x, y, z, rx, ry, rz"},
      {"components repeated", with_line(38, "    components: [x, y, x]"), 38,
       "couplings[0].components[2]", "component 'x' listed twice"},
      {"components unknown", with_line(38, "    components: [x, ux]"), 38,
       "couplings[0].components[1]", "unknown value 'ux'"},
      {"component of a switched-off group",
       with_lines(37, 38,
                  "    penalty: {translational: 1, rotational: 0}\n    components: [x, rz]"),
       38, "couplings[0].components[1]", "component 'rz' is selected but penalty.rotational is 0"},
      {"offset Psi0 nan", insert_at(39, "    offset: {Psi0: [0, .nan, 0]}"), 39,
       "couplings[0].offset.Psi0[1]", "expected a finite number, got .nan"},
      {"offset empty", insert_at(39, "    offset: {}"), 39, "couplings[0].offset",
       "expected R0 and/or Psi0"},
      {"offset unknown key", insert_at(39, "    offset: {R00: [0, 0, 0]}"), 39,
       "couplings[0].offset.R00", "unknown key 'R00' (did you mean 'R0'?)"},
      {"duplicated coupling name",
       insert_at(39, "  - {name: joint, a: {beam: B, at: end}, b: fixed, method: lagrange}"), 39,
       "couplings[1].name", "duplicated coupling name 'joint' (first defined at line 33)"},
      {"coupling not a mapping", insert_at(39, "  - joint2"), 39, "couplings[1]",
       "expected a mapping, got joint2"},
  };
}

// A valid file, one key per line: a generalized-alpha run of two beams (a circle with a
// density, a stiffness-only beam with its mass given directly) with every dynamics key.
const std::string kDynamics =
    "beams:\n"                                                          // 1
    "  - name: arm\n"                                                   // 2
    "    geometry: {type: line, start: [0, 0, 0], end: [2, 0, 0]}\n"    // 3
    "    elements: 2\n"                                                 // 4
    "    section: {shape: circle, radius: 0.1}\n"                       // 5
    "    material: {youngs_modulus: 1000, poisson_ratio: 0.3}\n"        // 6
    "    mass: {density: 7.8e-9}\n"                                     // 7
    "    drag: {parallel: 6.28, perpendicular: 12.57}\n"                // 8
    "  - name: rod\n"                                                   // 9
    "    geometry: {type: line, start: [0, 1, 0], end: [2, 1, 0]}\n"    // 10
    "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n"  // 11
    "    mass: {per_length: 1, inertia: [20, 10, 10]}\n"                // 12
    "    drag: {rotational: 0.01}\n"                                    // 13
    "supports:\n"                                                       // 14
    "  - {beam: arm, at: start, fix: all}\n"                            // 15
    "dynamics:\n"                                                       // 16
    "  integrator: generalized_alpha\n"                                 // 17
    "  end_time: 30\n"                                                  // 18
    "  time_step: 0.25\n"                                               // 19
    "  rho_inf: 1.0\n"                                                  // 20
    "  adaptive: true\n"                                                // 21
    "  min_step: 1e-4\n"                                                // 22
    "  max_step: 0.5\n"                                                 // 23
    "  error_tolerance: 1e-4\n"                                         // 24
    "  load_curve: [[0, 0], [1, 50], [2, 0]]\n"                         // 25
    "  inertia_points: 3\n"                                             // 26
    "  initial_velocity:\n"                                             // 27
    "    - {beam: arm, velocity: [0, 0, 1], angular_velocity: [0, 0, 2], center: [0, 0, 0]}\n"
    "output:\n"                                                 // 29
    "  track: [{beam: arm, at: end}, {beam: rod, node: 1}]\n";  // 30

// The same beams in a Brownian run (lines 1..15 as in kDynamics).
const std::string kBrownian = edit_lines(kDynamics, 16, 30,
                                         "dynamics:\n"                        // 16
                                         "  integrator: brownian\n"           // 17
                                         "  end_time: 1\n"                    // 18
                                         "  time_step: 0.01\n"                // 19
                                         "  temperature: 4.1e-3\n"            // 20
                                         "  viscosity: 1e-3\n"                // 21
                                         "  seed: 7\n"                        // 22
                                         "output:\n"                          // 23
                                         "  track: [{beam: arm, at: end}]");  // 24

std::string dyn_line(int line, const std::string& text) {
  return edit_lines(kDynamics, line, line, text);
}
std::string dyn_insert(int line, const std::string& text) {
  return edit_lines(kDynamics, line, line - 1, text);
}
std::string brown_line(int line, const std::string& text) {
  return edit_lines(kBrownian, line, line, text);
}

std::vector<Case> dynamics_battery() {
  return {
      // --- the dynamics block: time ---------------------------------------------------
      {"dynamics unknown key", dyn_insert(27, "  dampng: 1"), 27, "dynamics.dampng",
       "unknown key 'dampng'"},
      {"dynamics duplicated key", dyn_insert(20, "  time_step: 0.1"), 20, "dynamics.time_step",
       "duplicated key 'time_step'"},
      {"dynamics not a mapping", edit_lines(kDynamics, 16, 28, "dynamics: 5"), 16, "dynamics",
       "expected a mapping, got 5"},
      {"integrator unknown", dyn_line(17, "  integrator: newmark"), 17, "dynamics.integrator",
       "unknown value 'newmark'; expected one of generalized_alpha, brownian"},
      {"end_time missing", dyn_line(18, ""), 17, "dynamics.end_time",
       "missing required key 'end_time'"},
      {"end_time zero", dyn_line(18, "  end_time: 0"), 18, "dynamics.end_time",
       "expected a positive number, got 0"},
      {"end_time nan", dyn_line(18, "  end_time: .nan"), 18, "dynamics.end_time",
       "expected a finite number, got .nan"},
      {"end_time quoted", dyn_line(18, "  end_time: \"30\""), 18, "dynamics.end_time",
       "expected a number, got string \"30\""},
      {"time_step missing", dyn_line(19, ""), 17, "dynamics.time_step",
       "missing required key 'time_step'"},
      {"time_step negative", dyn_line(19, "  time_step: -0.25"), 19, "dynamics.time_step",
       "expected a positive number, got -0.25"},
      {"time_step beyond end_time", dyn_line(19, "  time_step: 40"), 19, "dynamics.time_step",
       "expected a number in (0, end_time = 30], got 40"},
      {"rho_inf above 1", dyn_line(20, "  rho_inf: 1.5"), 20, "dynamics.rho_inf",
       "expected a number in [0, 1], got 1.5"},
      {"rho_inf negative", dyn_line(20, "  rho_inf: -0.1"), 20, "dynamics.rho_inf",
       "expected a number in [0, 1], got -0.1"},
      // --- adaptive steps -------------------------------------------------------------
      {"adaptive not bool", dyn_line(21, "  adaptive: sometimes"), 21, "dynamics.adaptive",
       "expected true or false, got sometimes"},
      {"min_step without adaptive", dyn_line(21, "  adaptive: false"), 22, "dynamics.min_step",
       "'min_step' is only used with adaptive: true"},
      {"error_tolerance without adaptive", edit_lines(kDynamics, 21, 23, ""), 21,
       "dynamics.error_tolerance", "'error_tolerance' is only used with adaptive: true"},
      {"min_step zero", dyn_line(22, "  min_step: 0"), 22, "dynamics.min_step",
       "expected a positive number, got 0"},
      {"min_step above time_step", dyn_line(22, "  min_step: 0.5"), 22, "dynamics.min_step",
       "expected a number <= time_step 0.25, got 0.5"},
      {"max_step below time_step", dyn_line(23, "  max_step: 0.1"), 23, "dynamics.max_step",
       "expected a number >= time_step 0.25, got 0.1"},
      {"error_tolerance negative", dyn_line(24, "  error_tolerance: -1"), 24,
       "dynamics.error_tolerance", "expected a number >= 0, got -1"},
      // --- load curve, integration points -------------------------------------------
      {"load_curve empty", dyn_line(25, "  load_curve: []"), 25, "dynamics.load_curve",
       "expected a non-empty list of [t, factor] pairs, got a list of 0 items"},
      {"load_curve a number", dyn_line(25, "  load_curve: 1"), 25, "dynamics.load_curve",
       "expected a non-empty list of [t, factor] pairs, got 1"},
      {"load_curve triple", dyn_line(25, "  load_curve: [[0, 0, 1]]"), 25, "dynamics.load_curve[0]",
       "expected a pair [t, factor], got a list of 3 items"},
      {"load_curve time repeated", dyn_line(25, "  load_curve: [[0, 0], [1, 50], [1, 0]]"), 25,
       "dynamics.load_curve[2][0]", "expected a time larger than the previous 1"},
      {"load_curve time decreasing", dyn_line(25, "  load_curve: [[0, 0], [-1, 50]]"), 25,
       "dynamics.load_curve[1][0]", "(times strictly increasing), got -1"},
      {"load_curve factor inf", dyn_line(25, "  load_curve: [[0, .inf]]"), 25,
       "dynamics.load_curve[0][1]", "expected a finite number, got .inf"},
      {"load_curve factor text", dyn_line(25, "  load_curve: [[0, big]]"), 25,
       "dynamics.load_curve[0][1]", "expected a number, got big"},
      {"inertia_points zero", dyn_line(26, "  inertia_points: 0"), 26, "dynamics.inertia_points",
       "expected an integer in 1..10, got 0"},
      {"inertia_points 11", dyn_line(26, "  inertia_points: 11"), 26, "dynamics.inertia_points",
       "expected an integer in 1..10, got 11"},
      // --- initial velocity -----------------------------------------------------------
      {"initial_velocity unknown beam", dyn_line(28, "    - {beam: arn, velocity: [0, 0, 1]}"), 28,
       "dynamics.initial_velocity[0].beam", "unknown beam 'arn' (did you mean 'arm'?)"},
      {"initial_velocity unknown key", dyn_line(28, "    - {beam: arm, omega: [0, 0, 1]}"), 28,
       "dynamics.initial_velocity[0].omega", "unknown key 'omega'"},
      {"initial_velocity without velocity", dyn_line(28, "    - {beam: arm, center: [1, 0, 0]}"),
       28, "dynamics.initial_velocity[0]",
       "expected 'velocity' and/or 'angular_velocity' (lists of 3 numbers)"},
      {"initial_velocity short vector", dyn_line(28, "    - {velocity: [0, 1]}"), 28,
       "dynamics.initial_velocity[0].velocity",
       "expected a list of 3 numbers, got a list of 2 items"},
      {"initial_velocity twice for a beam",
       dyn_insert(29, "    - {beam: arm, velocity: [1, 0, 0]}"), 29, "dynamics.initial_velocity[1]",
       "an initial velocity of beam 'arm' is already given (dynamics.initial_velocity[0])"},
      {"initial_velocity twice for all beams",
       edit_lines(kDynamics, 28, 28, "    - {velocity: [1, 0, 0]}\n    - {velocity: [0, 1, 0]}"),
       29, "dynamics.initial_velocity[1]",
       "an initial velocity for all beams is already given (dynamics.initial_velocity[0])"},
      {"initial_velocity not a list",
       edit_lines(kDynamics, 27, 28, "  initial_velocity: {beam: arm}"), 27,
       "dynamics.initial_velocity",
       "expected a list of {beam, velocity, angular_velocity, center}"},
      // --- keys of the other integrator -----------------------------------------------
      {"temperature with generalized_alpha", dyn_insert(27, "  temperature: 1"), 27,
       "dynamics.temperature", "'temperature' is for integrator brownian"},
      {"seed with generalized_alpha", dyn_insert(27, "  seed: 3"), 27, "dynamics.seed",
       "'seed' is for integrator brownian"},
      {"rho_inf with brownian", edit_lines(kBrownian, 20, 19, "  rho_inf: 0.5"), 20,
       "dynamics.rho_inf", "'rho_inf' is for integrator generalized_alpha"},
      {"initial_velocity with brownian",
       edit_lines(kBrownian, 23, 22, "  initial_velocity: [{velocity: [1, 0, 0]}]"), 23,
       "dynamics.initial_velocity", "integrator brownian is overdamped"},
      // --- Brownian parameters --------------------------------------------------------
      {"temperature negative", brown_line(20, "  temperature: -1"), 20, "dynamics.temperature",
       "expected a number >= 0, got -1"},
      {"viscosity text", brown_line(21, "  viscosity: water"), 21, "dynamics.viscosity",
       "expected a number, got water"},
      {"seed negative", brown_line(22, "  seed: -1"), 22, "dynamics.seed",
       "expected an integer >= 0, got -1"},
      {"seed fractional", brown_line(22, "  seed: 1.5"), 22, "dynamics.seed",
       "expected an integer >= 0, got 1.5"},
      {"seed beyond uint64", brown_line(22, "  seed: 18446744073709551616"), 22, "dynamics.seed",
       "expected an integer in 0..18446744073709551615, got 18446744073709551616 (out of range)"},
      // --- what the integrator needs of the beams -------------------------------------
      {"generalized_alpha beam without mass", dyn_line(12, ""), 9, "beams[1].mass",
       "missing required key 'mass' of beam 'rod' (integrator generalized_alpha needs"},
      {"brownian drag incomplete without viscosity", brown_line(21, ""), 8, "beams[0].drag",
       "integrator brownian needs the drag of beam 'arm': dynamics.viscosity > 0 "
       "(slender-body defaults) or drag rotational"},
      {"brownian beam without drag or viscosity",
       edit_lines(edit_lines(kBrownian, 21, 21, ""), 8, 8, ""), 2, "beams[0].drag",
       "or drag parallel, perpendicular, rotational"},
      {"brownian stiffness-only beam without rotational drag", brown_line(13, ""), 9,
       "beams[1].drag",
       "beam 'rod' has a stiffness-only section (no radius r for the default rotational drag "
       "4 pi eta r^2): give drag rotational"},
      {"load_steps with dynamics", dyn_insert(16, "solver: {load_steps: 10}"), 16,
       "solver.load_steps", "'load_steps' is for static runs"},
      // --- mass and drag of a beam ----------------------------------------------------
      {"mass not a mapping", dyn_line(7, "    mass: 7.8e-9"), 7, "beams[0].mass",
       "expected a mapping, got 7.8e-9"},
      {"mass empty", dyn_line(7, "    mass: {}"), 7, "beams[0].mass",
       "expected density and/or per_length and inertia"},
      {"mass unknown key", dyn_line(7, "    mass: {densty: 1}"), 7, "beams[0].mass.densty",
       "unknown key 'densty' (did you mean 'density'?)"},
      {"mass density zero", dyn_line(7, "    mass: {density: 0}"), 7, "beams[0].mass.density",
       "expected a positive number, got 0"},
      {"mass per_length zero", dyn_line(12, "    mass: {per_length: 0, inertia: [20, 10, 10]}"), 12,
       "beams[1].mass.per_length", "expected a positive number, got 0"},
      {"mass inertia negative", dyn_line(12, "    mass: {per_length: 1, inertia: [20, -10, 10]}"),
       12, "beams[1].mass.inertia[1]", "expected a positive number, got -10"},
      {"mass inertia two values", dyn_line(12, "    mass: {per_length: 1, inertia: [20, 10]}"), 12,
       "beams[1].mass.inertia", "expected a list of 3 numbers, got a list of 2 items"},
      {"mass density of a stiffness-only beam", dyn_line(12, "    mass: {density: 7800}"), 12,
       "beams[1].mass",
       "beam 'rod' has a stiffness-only section (no shape), so its mass cannot be derived from a "
       "density: give per_length (rho A), inertia [J1, J2, J3]"},
      {"mass density and per_length of a stiffness-only beam",
       dyn_line(12, "    mass: {density: 7800, per_length: 1}"), 12, "beams[1].mass",
       "cannot be derived from a density: give inertia [J1, J2, J3]"},
      {"mass per_length only", dyn_line(7, "    mass: {per_length: 1}"), 7, "beams[0].mass",
       "beam 'arm': give 'density' (the mass from the section shape) or inertia [J1, J2, J3]"},
      {"drag zero", dyn_line(8, "    drag: {parallel: 0}"), 8, "beams[0].drag.parallel",
       "expected a positive number, got 0"},
      {"drag unknown key", dyn_line(8, "    drag: {axial: 1}"), 8, "beams[0].drag.axial",
       "unknown key 'axial'; allowed keys: parallel, perpendicular, rotational, "
       "rotational_perpendicular"},
      {"drag empty", dyn_line(8, "    drag: {}"), 8, "beams[0].drag",
       "expected parallel, perpendicular, rotational and/or rotational_perpendicular"},
      {"drag rotational_perpendicular negative",
       dyn_line(8, "    drag: {rotational_perpendicular: -1}"), 8,
       "beams[0].drag.rotational_perpendicular", "expected a number >= 0, got -1"},
      // --- tracked nodes --------------------------------------------------------------
      {"track unknown beam", dyn_line(30, "  track: [{beam: arn, at: end}]"), 30,
       "output.track[0].beam", "unknown beam 'arn' (did you mean 'arm'?)"},
      {"track node beyond the beam",
       dyn_line(30, "  track: [{beam: arm, at: end}, {beam: rod, node: 2}]"), 30,
       "output.track[1].node",
       "node index 2 is beyond the last node of beam 'rod' (it has elements*order + 1 = 2 nodes"},
      {"track at and node", dyn_line(30, "  track: [{beam: arm, at: end, node: 1}]"), 30,
       "output.track[0].at", "give either 'at' or 'node', not both"},
      {"track at a word", dyn_line(30, "  track: [{beam: arm, at: tip}]"), 30, "output.track[0].at",
       "expected start, end or a node index, got tip"},
      {"track without a node", dyn_line(30, "  track: [{beam: arm}]"), 30, "output.track[0].at",
       "missing required key 'at'"},
      {"track twice", dyn_line(30, "  track: [{beam: arm, at: end}, {beam: arm, at: 2}]"), 30,
       "output.track[1]", "node 2 of beam 'arm' is already tracked (output.track[0])"},
      {"track not a list", dyn_line(30, "  track: {beam: arm}"), 30, "output.track",
       "expected a list of nodes"},
      {"track without dynamics", edit_lines(kDynamics, 16, 28, ""), 17, "output.track",
       "'track' records displacements per time step in history.csv; the model has no "
       "'dynamics' block"},
  };
}

// Every case must fail in the reader with its line, key and message, and through
// `sectio run` with exit 2, nothing on stdout, no output directory and one error line.
void expect_battery_fails(const std::string& good, const std::vector<Case>& cases,
                          const std::string& folder,
                          const std::function<void(const model::ModelDefinition&)>& check_good) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The valid base file is read (else every case would fail for a trivial reason).
  {
    const std::string file = (dir / "good.yaml").string();
    std::ofstream(file) << good;
    check_good(io::read_model_file(file));
  }
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    SCOPED_TRACE(c.name);
    const std::string file = (dir / ("case" + std::to_string(i) + ".yaml")).string();
    std::ofstream(file, std::ios::binary) << c.text;
    // the reader: exact line and key path
    try {
      io::read_model_file(file);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.where().line, c.line) << e.what();
      EXPECT_GT(e.where().column, 0) << e.what();
      EXPECT_EQ(e.key_path(), c.key) << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": not an InputError: " << e.what();
    }
    // the command: exit 2, no output, one line "error: FILE:LINE:COL: key: message"
    app::RunOptions o;
    o.model_file = file;
    o.out_dir = (dir / ("out" + std::to_string(i))).string();
    o.quiet = true;
    std::ostringstream out, err;
    int code = -1;
    ASSERT_NO_THROW(code = app::run_model(o, out, err)) << c.name;
    const std::string e = err.str();
    EXPECT_EQ(code, app::kBadInput) << e;
    EXPECT_TRUE(out.str().empty()) << "partial output " << out.str();
    EXPECT_FALSE(std::filesystem::exists(o.out_dir));
    const std::string prefix = "error: " + file + ":" + std::to_string(c.line) + ":";
    EXPECT_EQ(e.rfind(prefix, 0), 0u) << "expected '" << prefix << "' in " << e;
    EXPECT_NE(e.find(": " + c.key + ": "), std::string::npos)
        << "no key '" << c.key << "' in " << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << "one line expected: " << e;
  }
  std::filesystem::remove_all(dir);
}

// solver.linear_solver and solver.petsc (issue 5), appended after the couplings (line 39).
std::vector<Case> linear_solver_cases() {
  std::vector<Case> c = {
      {"petsc block with another linear solver",
       insert_at(39, "solver: {linear_solver: umfpack, petsc: {pc: ilu}}"), 39, "solver.petsc",
       "used by 'linear_solver: petsc' only"},
  };
  if (solve::have_petsc()) {
    c.push_back({"petsc pc misspelled",
                 insert_at(39, "solver: {linear_solver: petsc, petsc: {pc: gamgg}}"), 39,
                 "solver.petsc.pc", "did you mean 'gamg'?"});
    c.push_back({"petsc levels negative",
                 insert_at(39, "solver: {linear_solver: petsc, petsc: {levels: -1}}"), 39,
                 "solver.petsc.levels", "expected an integer in 0..20, got -1"});
  } else {
    c.push_back({"petsc in a build without PETSc",
                 insert_at(39, "solver: {linear_solver: petsc}"), 39, "solver.linear_solver",
                 "this build has no PETSc"});
  }
  return c;
}

}  // namespace

TEST(ModelInputBattery, EveryMalformedInteractionOrCouplingFailsCleanlyWithFileLineKeyAndMessage) {
  std::vector<Case> cases = battery();
  for (const Case& c : linear_solver_cases()) cases.push_back(c);
  ASSERT_GE(cases.size(), 25u);
  expect_battery_fails(kGood, cases, "sectio_hardening_model_inputs",
                       [](const model::ModelDefinition& m) {
                         ASSERT_EQ(m.interactions.size(), 2u);
                         ASSERT_EQ(m.couplings.size(), 1u);
                       });
}

TEST(ModelInputBattery,
     EveryMalformedDynamicsMassDragOrTrackFailsCleanlyWithFileLineKeyAndMessage) {
  const std::vector<Case> cases = dynamics_battery();
  ASSERT_GE(cases.size(), 50u);
  expect_battery_fails(kDynamics, cases, "sectio_hardening_model_inputs_dynamics",
                       [](const model::ModelDefinition& m) {
                         ASSERT_TRUE(m.dynamics.has_value());
                         ASSERT_EQ(m.dynamics->initial_velocities.size(), 1u);
                         ASSERT_EQ(m.output.track.size(), 2u);
                       });
  // the Brownian base file is valid too
  const model::ModelDefinition b = io::read_model_string(kBrownian, "brownian.yaml");
  ASSERT_TRUE(b.dynamics.has_value());
  EXPECT_EQ(b.dynamics->integrator, model::DynamicsDefinition::Integrator::Brownian);
  EXPECT_EQ(b.dynamics->seed, 7u);
}
