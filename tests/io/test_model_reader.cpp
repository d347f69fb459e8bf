// Model reader: a good file that sets every key, and a battery of malformed inputs, each
// checked for the exact line, key path and wording of the error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/model_reader.hpp"
#include "solve/linear_solver.hpp"  // have_petsc

using sectio::io::InputError;
using sectio::io::read_model_file;
using sectio::io::read_model_string;
namespace model = sectio::model;

namespace {

// Every key of the format, with non-default values.
const char* kFull = R"(title: Every key
beams:
  - name: a
    geometry: {type: line, start: [0, 0, 0], end: [10, 0, 0], e2: [0, 1, 0]}
    elements: 4
    order: 2
    gauss_points: 3
    section: {shape: circle, radius: 0.1}
    material: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, shear_factor: 0.75}
    stiffness: {GIT: 123.5}
  - name: b
    geometry:
      type: arc
      center: [1, 2, 3]
      radius: 100
      normal: [0, 1, 0]
      start_direction: [0, 0, 1]
      angle: 45
    elements: 3
    order: 3
    section: {shape: rectangle, width: 0.2, height: 0.4}
    material: {youngs_modulus: 2.0e5, poisson_ratio: 0.25}
  - name: c
    geometry: {type: helix, center: [0, 0, 1], axis: [1, 0, 0], radius: 2, pitch: 0.5, turns: 1.5}
    elements: 2
    order: 4
    section: {shape: ellipse, a: 0.3, b: 0.1}
    material: {youngs_modulus: 3, poisson_ratio: 0}
  - name: d
    geometry: {type: polyline, points: [[0, 0, 0], [1, 0, 0], [1, 1, 0]], e2: [0, 0, 1]}
    section: {shape: annulus, radius: 0.5, inner_radius: 0.4}
    material: {youngs_modulus: 7, poisson_ratio: 0.5}
  - name: e
    geometry: {type: line, start: [0, 0, 5], end: [0, 0, 6]}
    stiffness: {EA: 1, GA2: 2, GA3: 3, GIT: 4, EI2: 5, EI3: 6}
supports:
  - {beam: a, at: start, fix: all}
  - {beam: b, at: 3, fix: [ux, rz]}
  - {beam: c, at: end, fix: displacements}
  - {beam: d, at: start, fix: rotations}
  - {beam: e, at: end, fix: uy}
prescribed:
  - {beam: a, at: end, dof: uz, value: 1.5}
loads:
  - {type: nodal, beam: a, at: 4, force: [1, 2, 3], moment: [0, 0, 6.283]}
  - {type: line, beam: b, q: [0, 0, -1.0]}
solver: {load_steps: 7, max_iterations: 30, residual_tolerance: 1.0e-9,
         increment_tolerance: 1.0e-11, max_cutbacks: 4, min_step: 1.0e-5,
         linear_solver: dense_lu, factorization_threads: 2}
output: {vtu: false, every: 2, subdivisions: 5}
)";

}  // namespace

TEST(ModelReader, FullFileRoundTripsEveryKey) {
  const model::ModelDefinition m = read_model_string(kFull, "full.yaml");
  EXPECT_EQ(m.title, "Every key");
  ASSERT_EQ(m.beams.size(), 5u);
  const auto& a = m.beams[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.where.line, 3);
  EXPECT_EQ(a.where.file, "full.yaml");
  EXPECT_EQ(a.geometry.kind, model::GeometryDefinition::Kind::Line);
  EXPECT_EQ(a.geometry.end, Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(a.geometry.e2, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(a.elements, 4);
  EXPECT_EQ(a.order, 2);
  EXPECT_EQ(a.gauss_points, 3);
  EXPECT_EQ(a.section.kind, model::SectionDefinition::Kind::Circle);
  EXPECT_EQ(a.section.radius, 0.1);
  EXPECT_EQ(a.section.youngs_modulus, 1.0e7);
  EXPECT_EQ(a.section.poisson_ratio, 0.3);
  EXPECT_EQ(a.section.shear_factor, 0.75);
  EXPECT_EQ(a.section.GIT, 123.5);
  EXPECT_FALSE(a.section.EA.has_value());

  const auto& b = m.beams[1];
  EXPECT_EQ(b.geometry.kind, model::GeometryDefinition::Kind::Arc);
  EXPECT_EQ(b.geometry.center, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(b.geometry.radius, 100);
  EXPECT_EQ(b.geometry.normal, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(b.geometry.start_direction, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(b.geometry.angle_deg, 45);  // degrees, as in the file
  EXPECT_EQ(b.gauss_points, 0);         // default: the element's own (order)
  EXPECT_EQ(b.section.kind, model::SectionDefinition::Kind::Rectangle);
  EXPECT_EQ(b.section.width, 0.2);
  EXPECT_EQ(b.section.height, 0.4);
  EXPECT_NEAR(b.section.shear_factor, 5.0 / 6.0, 1e-15);  // default

  const auto& c = m.beams[2];
  EXPECT_EQ(c.geometry.kind, model::GeometryDefinition::Kind::Helix);
  EXPECT_EQ(c.geometry.axis, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(c.geometry.center, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.geometry.radius, 2);
  EXPECT_EQ(c.geometry.pitch, 0.5);
  EXPECT_EQ(c.geometry.turns, 1.5);
  EXPECT_EQ(c.order, 4);
  EXPECT_EQ(c.section.kind, model::SectionDefinition::Kind::Ellipse);
  EXPECT_EQ(c.section.a, 0.3);
  EXPECT_EQ(c.section.b, 0.1);

  const auto& d = m.beams[3];
  EXPECT_EQ(d.geometry.kind, model::GeometryDefinition::Kind::Polyline);
  ASSERT_EQ(d.geometry.points.size(), 3u);
  EXPECT_EQ(d.geometry.points[2], Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(d.geometry.e2, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(d.elements, 1);  // defaults
  EXPECT_EQ(d.order, 1);
  EXPECT_EQ(d.section.kind, model::SectionDefinition::Kind::Annulus);
  EXPECT_EQ(d.section.inner_radius, 0.4);

  const auto& e = m.beams[4];
  EXPECT_EQ(e.section.kind, model::SectionDefinition::Kind::Direct);
  EXPECT_EQ(*e.section.EA, 1);
  EXPECT_EQ(*e.section.GA2, 2);
  EXPECT_EQ(*e.section.GA3, 3);
  EXPECT_EQ(*e.section.GIT, 4);
  EXPECT_EQ(*e.section.EI2, 5);
  EXPECT_EQ(*e.section.EI3, 6);

  ASSERT_EQ(m.supports.size(), 5u);
  EXPECT_EQ(m.supports[0].at.kind, model::NodeRef::Kind::Start);
  EXPECT_EQ(m.supports[0].at.node, 0);
  EXPECT_EQ(m.supports[0].fixed, (std::array<bool, 6>{1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(m.supports[1].at.kind, model::NodeRef::Kind::Node);
  EXPECT_EQ(m.supports[1].at.node, 3);
  EXPECT_EQ(m.supports[1].at.where.line, 38);
  EXPECT_EQ(m.supports[1].fixed, (std::array<bool, 6>{1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(m.supports[2].at.kind, model::NodeRef::Kind::End);
  EXPECT_EQ(m.supports[2].at.node, 2 * 4);  // elements * order
  EXPECT_EQ(m.supports[2].fixed, (std::array<bool, 6>{1, 1, 1, 0, 0, 0}));
  EXPECT_EQ(m.supports[3].fixed, (std::array<bool, 6>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(m.supports[4].fixed, (std::array<bool, 6>{0, 1, 0, 0, 0, 0}));
  EXPECT_EQ(m.supports[4].at.node, 1);

  ASSERT_EQ(m.prescribed.size(), 1u);
  EXPECT_EQ(m.prescribed[0].at.beam, "a");
  EXPECT_EQ(m.prescribed[0].at.node, 8);
  EXPECT_EQ(m.prescribed[0].dof, 2);
  EXPECT_EQ(m.prescribed[0].value, 1.5);

  ASSERT_EQ(m.nodal_loads.size(), 1u);
  EXPECT_EQ(m.nodal_loads[0].at.node, 4);
  EXPECT_EQ(m.nodal_loads[0].force, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.nodal_loads[0].moment, Eigen::Vector3d(0, 0, 6.283));
  ASSERT_EQ(m.line_loads.size(), 1u);
  EXPECT_EQ(m.line_loads[0].beam, "b");
  EXPECT_EQ(m.line_loads[0].q, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(m.line_loads[0].where.line, 46);

  EXPECT_EQ(m.solver.load_steps, 7);
  EXPECT_EQ(m.solver.max_iterations, 30);
  EXPECT_EQ(m.solver.residual_tolerance, 1e-9);
  EXPECT_EQ(m.solver.increment_tolerance, 1e-11);
  EXPECT_EQ(m.solver.max_cutbacks, 4);
  EXPECT_EQ(m.solver.min_step, 1e-5);
  EXPECT_EQ(m.solver.linear_solver, "dense_lu");
  EXPECT_EQ(m.solver.factorization_threads, 2);
  EXPECT_FALSE(m.output.vtu);
  EXPECT_EQ(m.output.every, 2);
  EXPECT_EQ(m.output.subdivisions, 5);
}

TEST(ModelReader, DefaultsOfAMinimalFile) {
  const auto m = read_model_string(R"(beams:
  - name: x
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}
    section: {shape: circle, radius: 1}
    material: {youngs_modulus: 1, poisson_ratio: 0.3}
)",
                                   "min.yaml");
  const model::SolverDefinition s0;
  const model::OutputDefinition o0;
  EXPECT_EQ(m.title, "");
  EXPECT_EQ(m.solver.load_steps, s0.load_steps);
  EXPECT_EQ(m.solver.linear_solver, s0.linear_solver);
  EXPECT_EQ(m.output.subdivisions, o0.subdivisions);
  EXPECT_EQ(m.output.vtu_format, model::OutputDefinition::VtuFormat::Zlib);
  EXPECT_TRUE(m.supports.empty());
  EXPECT_EQ(m.beams[0].geometry.e2, Eigen::Vector3d::Zero());
}

TEST(ModelReader, JsonIsReadTheSameWay) {
  const auto m = read_model_string(R"({
  "title": "json",
  "beams": [
    {"name": "x", "elements": 2, "order": 2,
     "geometry": {"type": "line", "start": [0, 0, 0], "end": [2, 0, 0]},
     "section": {"shape": "circle", "radius": 0.5},
     "material": {"youngs_modulus": 100, "poisson_ratio": 0.2}}
  ],
  "supports": [{"beam": "x", "at": "start", "fix": "all"}],
  "loads": [{"type": "nodal", "beam": "x", "at": "end", "force": [0, 0, -1e-3]}]
})",
                                   "m.json");
  EXPECT_EQ(m.title, "json");
  EXPECT_EQ(m.beams[0].elements, 2);
  EXPECT_EQ(m.nodal_loads[0].at.node, 4);
  EXPECT_EQ(m.nodal_loads[0].force.z(), -1e-3);
  // a JSON error is located as well
  try {
    read_model_string("{\n \"beams\": [\n  {\"name\": \"x\",\n   \"geometry\": {\"type\": \"line\", "
                      "\"start\": [0, 0, 0], \"end\": [1, 0, 0]},\n   \"elements\": \"two\"}\n ]\n}\n",
                      "bad.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 5) << e.what();
    EXPECT_EQ(e.key_path(), "beams[0].elements") << e.what();
    EXPECT_NE(std::string(e.what()).find("expected an integer, got string \"two\""), std::string::npos)
        << e.what();
  }
}

TEST(ModelReader, FileNotFoundAndFileOnDisk) {
  try {
    read_model_file("/nonexistent/dir/model.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/model.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  const auto path = std::filesystem::temp_directory_path() / "sectio_io_reader_test.yaml";
  {
    std::ofstream f(path);
    f << "beams:\n  - name: x\n    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}\n"
         "    section: {shape: circle, radius: -2}\n";
  }
  try {
    read_model_file(path.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string expected = path.string() +
                                 ":4:38: beams[0].section.radius: expected a positive number, got -2";
    EXPECT_EQ(std::string(e.what()), expected);
    EXPECT_EQ(e.where().file, path.string());
    EXPECT_EQ(e.where().column, 38);
  }
  std::filesystem::remove(path);
}

// ---- the battery of malformed inputs -------------------------------------------------

namespace {

struct Bad {
  const char* name;
  std::string text;
  int line;              // expected 1-based line
  const char* key;       // expected key path (exact)
  const char* message;   // expected substring of what()
};

// A valid single-beam model; `extra` is appended, `beam_extra` goes into the beam.
std::string model_with(const std::string& beam_extra, const std::string& extra = "") {
  return "title: t\n"                                                      // 1
         "beams:\n"                                                        // 2
         "  - name: cantilever\n"                                          // 3
         "    geometry: {type: line, start: [0, 0, 0], end: [10, 0, 0]}\n"  // 4
         "    elements: 10\n"                                              // 5
         "    order: 2\n"                                                  // 6
         "    section: {shape: circle, radius: 0.1}\n"                     // 7
         "    material: {youngs_modulus: 1.0e7, poisson_ratio: 0.3}\n"     // 8
         + beam_extra + extra;                                             // 9..
}

std::vector<Bad> battery() {
  const std::string geo_head =
      "beams:\n  - name: b\n    section: {shape: circle, radius: 1}\n"
      "    material: {youngs_modulus: 1, poisson_ratio: 0}\n";  // geometry at line 5
  std::vector<Bad> cases = {
      {"empty_file", "", 1, "", "empty model file"},
      {"only_comments", "# nothing\n\n", 1, "", "empty model file"},
      {"binary_garbage", std::string("beams:\n  - \x01\x02\xff\x00zz", 14), 2, "",
       "not a text file"},
      {"yaml_syntax_error", "beams:\n  - name: [a, b\n  - name: c\n", 3, "", "YAML syntax error"},
      {"bad_indentation", "title: x\n beams: 3\n", 2, "", "YAML syntax error"},
      {"top_level_list", "- a\n- b\n", 1, "", "expected a mapping with 'beams'"},
      {"unknown_top_key", model_with("", "solvr: {load_steps: 3}\n"), 9, "solvr",
       "unknown key 'solvr' (did you mean 'solver'?)"},
      {"unknown_beam_key", model_with("    elemnts: 3\n"), 9, "beams[0].elemnts",
       "did you mean 'elements'?"},
      {"unknown_key_far", model_with("    colour: red\n"), 9, "beams[0].colour",
       "allowed keys: name, geometry"},
      {"missing_beams", "title: x\n", 1, "beams", "missing required key 'beams'"},
      {"missing_name", "beams:\n  - geometry: {type: line, start: [0,0,0], end: [1,0,0]}\n", 2,
       "beams[0].name", "missing required key 'name'"},
      {"missing_radius",
       model_with("").replace(model_with("").find(", radius: 0.1"), 13, ""), 7,
       "beams[0].section.radius", "missing required key 'radius' (expected a positive number)"},
      {"misspelt_radius",
       model_with("").replace(model_with("").find("radius: 0.1"), 11, "radus: 1"), 7,
       "beams[0].section.radus", "unknown key 'radus' (did you mean 'radius'?)"},
      {"missing_material",
       "beams:\n  - name: b\n    geometry: {type: line, start: [0,0,0], end: [1,0,0]}\n"
       "    section: {shape: circle, radius: 1}\n",
       2, "beams[0].material", "missing required key 'material'"},
      {"negative_radius",
       model_with("").replace(model_with("").find("radius: 0.1"), 11, "radius: -1"), 7,
       "beams[0].section.radius", "expected a positive number, got -1"},
      {"string_for_number",
       model_with("").replace(model_with("").find("1.0e7"), 5, "stiff"), 8,
       "beams[0].material.youngs_modulus", "expected a number, got stiff"},
      {"quoted_number",
       model_with("").replace(model_with("").find("1.0e7"), 5, "\"1e7\""), 8,
       "beams[0].material.youngs_modulus", "expected a number, got string \"1e7\""},
      {"nan_value", model_with("").replace(model_with("").find("0.3}"), 3, ".nan"), 8,
       "beams[0].material.poisson_ratio", "expected a finite number, got .nan"},
      {"inf_value", model_with("", "loads:\n  - {type: line, beam: cantilever, q: [0, .inf, 0]}\n"),
       10, "loads[0].q[1]", "expected a finite number"},
      {"scalar_for_vec3",
       model_with("", "loads:\n  - {type: nodal, beam: cantilever, at: end, force: 5}\n"), 10,
       "loads[0].force", "expected a list of 3 numbers, got 5"},
      {"vec3_too_short",
       model_with("", "loads:\n  - {type: nodal, beam: cantilever, at: end,\n"
                      "     moment: [1, 2]}\n"),
       11, "loads[0].moment", "expected a list of 3 numbers, got a list of 2 items"},
      {"zero_elements", model_with("").replace(model_with("").find("elements: 10"), 12,
                                               "elements: 0"),
       5, "beams[0].elements", "expected an integer >= 1, got 0"},
      {"fractional_elements", model_with("").replace(model_with("").find("elements: 10"), 12,
                                                     "elements: 2.5"),
       5, "beams[0].elements", "expected an integer, got 2.5"},
      {"order_too_high", model_with("").replace(model_with("").find("order: 2"), 8, "order: 5"),
       6, "beams[0].order", "expected an integer in 1..4, got 5"},
      {"order_zero", model_with("").replace(model_with("").find("order: 2"), 8, "order: 0"), 6,
       "beams[0].order", "expected an integer in 1..4, got 0"},
      {"gauss_points_11", model_with("    gauss_points: 11\n"), 9, "beams[0].gauss_points",
       "expected an integer in 1..10, got 11"},
      {"duplicated_beam",
       model_with("  - name: cantilever\n    geometry: {type: line, start: [0,0,0], end: [1,0,0]}\n"
                  "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n"),
       9, "beams[1].name", "duplicated beam name 'cantilever' (first defined at line 3)"},
      {"missing_beam_ref", model_with("", "supports:\n  - {beam: cantilver, at: start, fix: all}\n"),
       10, "supports[0].beam", "unknown beam 'cantilver' (did you mean 'cantilever'?)"},
      {"node_beyond_count", model_with("", "supports:\n  - {beam: cantilever, at: 21, fix: all}\n"),
       10, "supports[0].at", "node index 21 is beyond the last node of beam 'cantilever' (it has elements*order + 1 = 21 nodes: 0..20)"},
      {"node_negative", model_with("", "prescribed:\n  - {beam: cantilever, at: -1, dof: uz, value: 1}\n"),
       10, "prescribed[0].at", "node index >= 0"},
      {"at_word", model_with("", "prescribed:\n  - {beam: cantilever, at: tip, dof: uz, value: 1}\n"),
       10, "prescribed[0].at", "expected start, end or a node index, got tip"},
      {"unknown_dof", model_with("", "prescribed:\n  - {beam: cantilever, at: end, dof: uw, value: 1}\n"),
       10, "prescribed[0].dof", "unknown dof 'uw'"},
      {"unknown_dof_in_fix",
       model_with("", "supports:\n  - beam: cantilever\n    at: start\n    fix: [ux, uy, rq]\n"),
       12, "supports[0].fix[2]", "unknown dof 'rq'"},
      {"fix_word", model_with("", "supports:\n  - {beam: cantilever, at: start, fix: everything}\n"),
       10, "supports[0].fix", "unknown value 'everything'"},
      {"fixed_and_prescribed",
       model_with("", "supports:\n  - {beam: cantilever, at: end, fix: all}\n"
                      "prescribed:\n  - {beam: cantilever, at: 20, dof: rz, value: 1}\n"),
       12, "prescribed[0].dof", "already fixed by a support"},
      {"unknown_geometry_type", geo_head + "    geometry: {type: circle, radius: 1}\n", 5,
       "beams[0].geometry.type", "unknown value 'circle'"},
      {"zero_length_line", geo_head + "    geometry: {type: line, start: [1, 1, 1], end: [1, 1, 1]}\n",
       5, "beams[0].geometry.end", "zero length"},
      {"e2_parallel", geo_head + "    geometry: {type: line, start: [0,0,0], end: [2,0,0], e2: [3,0,0]}\n",
       5, "beams[0].geometry.e2", "parallel to the beam axis"},
      {"arc_missing_angle", geo_head + "    geometry: {type: arc, radius: 2}\n", 5,
       "beams[0].geometry.angle", "missing required key 'angle'"},
      {"arc_zero_radius", geo_head + "    geometry: {type: arc, radius: 0, angle: 30}\n", 5,
       "beams[0].geometry.radius", "expected a positive number, got 0"},
      {"arc_key_of_helix", geo_head + "    geometry: {type: arc, radius: 1, angle: 30, pitch: 1}\n",
       5, "beams[0].geometry.pitch", "unknown key 'pitch'"},
      {"helix_negative_turns",
       geo_head + "    geometry:\n      type: helix\n      radius: 1\n      pitch: 1\n      turns: -2\n",
       9, "beams[0].geometry.turns", "expected a positive number, got -2"},
      {"polyline_one_point", geo_head + "    geometry: {type: polyline, points: [[0, 0, 0]]}\n", 5,
       "beams[0].geometry.points", "at least 2 points"},
      {"unknown_shape",
       model_with("").replace(model_with("").find("shape: circle"), 13, "shape: cirle"), 7,
       "beams[0].section.shape", "did you mean 'circle'?"},
      {"annulus_inner_too_big",
       model_with("").replace(model_with("").find("shape: circle, radius: 0.1"), 26,
                              "shape: annulus, radius: 0.1, inner_radius: 0.2"),
       7, "beams[0].section.inner_radius", "smaller than radius"},
      {"poisson_out_of_range",
       model_with("").replace(model_with("").find("0.3}"), 3, "0.7"), 8,
       "beams[0].material.poisson_ratio", "expected a number in (-1, 0.5], got 0.7"},
      {"negative_stiffness", model_with("    stiffness: {GIT: -5}\n"), 9,
       "beams[0].stiffness.GIT", "expected a positive number, got -5"},
      {"empty_value_located_at_key",
       model_with("").replace(model_with("").find("    section: {shape: circle, radius: 0.1}"), 41,
                              "    section:\n      shape: circle\n      radius:"),
       9, "beams[0].section.radius", "expected a number, got nothing (null)"},
      {"beams_not_list", "beams: {name: x}\n", 1, "beams", "expected a non-empty list of beams"},
      {"solver_negative_steps", model_with("", "solver:\n  load_steps: -3\n"), 10,
       "solver.load_steps", "expected an integer >= 1, got -3"},
      {"unknown_linear_solver", model_with("", "solver: {linear_solver: sparse_lu2}\n"), 9,
       "solver.linear_solver", "did you mean 'sparse_lu'?"},
      {"unknown_linear_solver_umfpak", model_with("", "solver: {linear_solver: umfpak}\n"), 9,
       "solver.linear_solver", "did you mean 'umfpack'?"},
      {"petsc_block_without_petsc_solver",
       model_with("", "solver:\n  linear_solver: umfpack\n  petsc: {pc: ilu}\n"), 11,
       "solver.petsc", "used by 'linear_solver: petsc' only (linear_solver is umfpack)"},
      {"min_step_above_one", model_with("", "solver: {min_step: 2}\n"), 9, "solver.min_step",
       "expected a number in (0, 1]"},
      {"output_vtu_not_bool", model_with("", "output: {vtu: maybe}\n"), 9, "output.vtu",
       "expected true or false, got maybe"},
      {"output_vtu_format_unknown", model_with("", "output: {vtu_format: binary}\n"), 9,
       "output.vtu_format", "unknown value 'binary'; expected one of zlib, raw, ascii"},
      {"output_vtu_format_not_a_string", model_with("", "output:\n  vtu_format: [zlib]\n"), 10,
       "output.vtu_format", "expected a string, got a list"},
      {"duplicated_key", model_with("    order: 3\n"), 9, "beams[0].order", "duplicated key 'order'"},
      {"load_without_type", model_with("", "loads:\n  - {beam: cantilever, q: [0, 0, 1]}\n"), 10,
       "loads[0].type", "missing required key 'type'"},
      {"nodal_load_empty", model_with("", "loads:\n  - {type: nodal, beam: cantilever, at: end}\n"),
       10, "loads[0]", "needs 'force' or 'moment'"},
  };
  // solver.petsc: its keys are read in a build with PETSc; without, 'petsc' is refused.
  std::vector<Bad> petsc = {
      {"petsc_unknown_key", model_with("", "solver:\n  linear_solver: petsc\n  petsc: {prec: ilu}\n"),
       11, "solver.petsc.prec", "unknown key 'prec'"},
      {"petsc_unknown_pc", model_with("", "solver:\n  linear_solver: petsc\n  petsc: {pc: ilu0}\n"),
       11, "solver.petsc.pc", "did you mean 'ilu'?"},
      {"petsc_unknown_ksp",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc:\n    ksp: gmress\n"), 12,
       "solver.petsc.ksp", "did you mean 'gmres'?"},
      {"petsc_rtol_one", model_with("", "solver:\n  linear_solver: petsc\n  petsc: {rtol: 1}\n"),
       11, "solver.petsc.rtol", "expected a number in (0, 1), got 1"},
      {"petsc_negative_atol",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc: {atol: -1e-9}\n"), 11,
       "solver.petsc.atol", "expected a number >= 0, got -1e-9"},
      {"petsc_zero_iterations",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc: {max_iterations: 0}\n"), 11,
       "solver.petsc.max_iterations", "expected an integer >= 1, got 0"},
      {"petsc_restart_fraction",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc: {restart: 30.5}\n"), 11,
       "solver.petsc.restart", "expected an integer, got 30.5"},
      {"petsc_levels_too_many",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc: {levels: 21}\n"), 11,
       "solver.petsc.levels", "expected an integer in 0..20, got 21"},
      {"petsc_unknown_factor_solver",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc: {pc: lu, factor_solver: mump}\n"),
       11, "solver.petsc.factor_solver", "did you mean 'mumps'?"},
      {"petsc_options_not_string",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc: {options: [-ksp_monitor]}\n"), 11,
       "solver.petsc.options", "expected a string, got a list of 1 items"},
      {"petsc_preonly_without_lu",
       model_with("", "solver:\n  linear_solver: petsc\n  petsc:\n    ksp: preonly\n    pc: ilu\n"),
       13, "solver.petsc.pc", "ksp preonly (no Krylov iterations) needs pc lu"},
      {"petsc_not_a_mapping", model_with("", "solver:\n  linear_solver: petsc\n  petsc: gamg\n"),
       11, "solver.petsc", "expected a mapping, got gamg"},
      {"factorization_threads_negative", model_with("", "solver: {factorization_threads: -1}\n"),
       9, "solver.factorization_threads", "expected an integer in 0..1024, got -1"},
      {"factorization_threads_word", model_with("", "solver:\n  factorization_threads: all\n"),
       10, "solver.factorization_threads", "expected an integer, got all"},
  };
  if (!sectio::solve::have_petsc())
    petsc = {{"petsc_not_in_this_build",
              model_with("", "solver:\n  linear_solver: petsc\n  petsc: {pc: ilu}\n"), 10,
              "solver.linear_solver", "this build has no PETSc"}};
  cases.insert(cases.end(), petsc.begin(), petsc.end());
  return cases;
}

}  // namespace

TEST(ModelReader, MalformedInputsNameLineKeyAndExpectation) {
  const auto cases = battery();
  ASSERT_GE(cases.size(), 25u);
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      read_model_string(c.text, "model.yaml");
      ADD_FAILURE() << c.name << ": no error thrown";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.where().file, "model.yaml") << what;
      EXPECT_EQ(e.where().line, c.line) << what;
      EXPECT_EQ(e.key_path(), c.key) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      // the text starts with file:line: and names the key
      EXPECT_EQ(what.rfind("model.yaml:" + std::to_string(c.line) + ":", 0), 0u) << what;
      if (*c.key) EXPECT_NE(what.find(std::string(c.key) + ": "), std::string::npos) << what;
      EXPECT_GT(e.where().column, 0) << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": wrong exception type: " << e.what();
    }
  }
}

TEST(ModelReader, OutputVtuFormatValuesAndTheLocatedError) {
  using F = model::OutputDefinition::VtuFormat;
  for (const auto& [text, format] : std::vector<std::pair<std::string, F>>{
           {"ascii", F::Ascii}, {"raw", F::Raw}, {"zlib", F::Zlib}})
    EXPECT_EQ(read_model_string(model_with("", "output: {vtu_format: " + text + "}\n"), "m.yaml")
                  .output.vtu_format,
              format)
        << text;
  try {
    read_model_string(model_with("", "output: {vtu: true, vtu_format: Zlib}\n"), "model.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "model.yaml:9:33: output.vtu_format: unknown value 'Zlib' (did you "
                           "mean 'zlib'?); expected one of zlib, raw, ascii");
  }
}

TEST(ModelReader, MessageFormatMatchesTheSpecification) {
  // the example of the specification: file:line:column: key path: expectation, got value
  std::string text = model_with("");
  text.replace(text.find("radius: 0.1"), 11, "radius: -1");
  try {
    read_model_string(text, "model.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "model.yaml:7:38: beams[0].section.radius: expected a positive number, got -1");
    EXPECT_EQ(e.message(), "expected a positive number, got -1");
  }
}
