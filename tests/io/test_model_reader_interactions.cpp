// Model reader, issue 4 blocks: `interactions` and `couplings` (and the beams'
// `internal_elasticity`) in good files, mapped field by field onto the definition structs.
// The malformed inputs are in tests/hardening/test_model_inputs.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "io/model_reader.hpp"
#include "io/safe_file.hpp"
#include "potential/tabulated_law.hpp"

using sectio::io::InputError;
using sectio::io::read_model_file;
using sectio::io::read_model_string;
namespace io = sectio::io;
namespace model = sectio::model;
namespace potential = sectio::potential;
namespace section = sectio::section;
using Pairs = model::InteractionDefinition::Pairs;
using Kind = potential::SsipDefinition::Kind;
using Ref = model::SectionRef::Kind;

namespace {

// Beams for every case: two circular fibers, an arc whose elasticity comes from an SSIP, an
// ellipse and a stiffness-only beam.
const std::string kBeams = R"(beams:
  - name: fiberA
    geometry: {type: line, start: [0, 0, 0], end: [4, 0, 0]}
    elements: 4
    order: 2
    section: {shape: circle, radius: 0.1}
    material: {youngs_modulus: 1.0e3, poisson_ratio: 0.3}
  - name: fiberB
    geometry: {type: line, start: [0, 0.3, 0], end: [4, 0.3, 0]}
    elements: 2
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 1.0e3, poisson_ratio: 0.3}
  - name: rod
    internal_elasticity: false
    geometry: {type: arc, radius: 2, angle: 90}
    elements: 3
    section: {shape: circle, radius: 0.02}
    material: {youngs_modulus: 1.0e3, poisson_ratio: 0.3}
  - name: plate
    geometry: {type: line, start: [0, 0, 1], end: [1, 0, 1]}
    section: {shape: ellipse, a: 0.2, b: 0.05}
    material: {youngs_modulus: 1.0e3, poisson_ratio: 0.3}
  - name: stiff
    geometry: {type: helix, radius: 1, pitch: 0.5, turns: 2}
    elements: 5
    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}
)";

const std::string kInteractions = R"(interactions:
  - name: vdw
    between: [fiberA, fiberB]
    potential: {type: power, k: -1, m: 6}
    ssip: quadrature
    resolution: 3
    density: [2, 3]
    points: 4
    segments: 2
    cutoff: 1.5
  - between: all
    potential: {type: lennard_jones, epsilon: 1, sigma: 0.01, x_reg: 0.005}
    section: {shape: circle, radius: 0.05}
    density: 0.5
  - within: rod
    range: 0.05
    ssip: elastic_limit
  - within: fiberA
    range: 0.5
    exclusion: 0.1
    ssip: {type: quadratic, C_R: [1, 2, 3], C_Psi: [[4, 0, 0], [0, 5, 0], [0, 0, 6]]}
    points: 32
    segments: 64
  - between: [fiberB, fiberA]
    ssip: {type: large_separation, terms: 0}
    potential: {type: coulomb, k: 2}
  - between: [fiberA, fiberB]
    ssip: small_gap
    potential: {type: power, k: -3, m: 6}
    reference_offset: true
  - between: [plate, stiff]
    potential: {type: debye, k: 1, debye_length: 0.2}
    section: [{shape: rectangle, width: 0.2, height: 0.1}, {shape: annulus, radius: 0.1, inner_radius: 0.05}]
)";

const std::string kCouplings = R"(couplings:
  - name: joint
    a: {beam: fiberA, at: end}
    b: {beam: fiberB, at: start}
    penalty: {translational: 1.0e6, rotational: 1.0e4}
  - a: {beam: rod, at: {s: 0.25}}
    b: fixed
    method: lagrange
    components: [x, rz]
  - a: {beam: fiberA, at: {node: 3}}
    b: {position: [1, 2, 3], rotation: [0, 0, 0.5]}
    method: penalty
    penalty: {translational: 0, rotational: 10}
    offset: {R0: [0.1, 0, 0], Psi0: [0, 0.2, 0]}
  - a: {beam: rod, at: start}
    b: {beam: rod, at: {s: 3.141592653589793}}
    penalty: {translational: 5, rotational: 0}
    components: [y, z]
  - a: {beam: stiff, at: {s: 0}}
    b: {rotation: [0.1, 0, 0]}
    method: lagrange
)";

int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

}  // namespace

TEST(ModelReaderInteractions, EveryInteractionKindMapsOntoTheDefinition) {
  const std::string text = kBeams + kInteractions;
  const model::ModelDefinition m = read_model_string(text, "fibers.yaml");
  ASSERT_EQ(m.beams.size(), 5u);
  EXPECT_TRUE(m.beams[0].internal_elasticity);  // default
  EXPECT_FALSE(m.beams[2].internal_elasticity);
  ASSERT_EQ(m.interactions.size(), 7u);

  const auto& vdw = m.interactions[0];
  EXPECT_EQ(vdw.name, "vdw");
  EXPECT_EQ(vdw.where.line, line_of(text, "  - name: vdw"));
  EXPECT_EQ(vdw.where.file, "fibers.yaml");
  EXPECT_EQ(vdw.pairs, Pairs::Between);
  EXPECT_EQ(vdw.beam_a, "fiberA");
  EXPECT_EQ(vdw.beam_b, "fiberB");
  EXPECT_EQ(vdw.ssip.kind, Kind::Quadrature);
  EXPECT_EQ(vdw.ssip.resolution, 3);
  double k = 0, mm = 0;
  ASSERT_TRUE(vdw.ssip.potential.single_power(k, mm));
  EXPECT_EQ(k, -1);
  EXPECT_EQ(mm, 6);
  EXPECT_EQ(vdw.density_a, 2);
  EXPECT_EQ(vdw.density_b, 3);
  EXPECT_FALSE(vdw.shape_a.has_value());  // the beams' own sections
  EXPECT_EQ(vdw.points, 4);
  EXPECT_EQ(vdw.segments, 2);
  EXPECT_EQ(vdw.cutoff, 1.5);
  EXPECT_FALSE(vdw.reference_offset);
  EXPECT_FALSE(vdw.elastic_limit);
  EXPECT_EQ(vdw.range, 0);
  EXPECT_EQ(vdw.exclusion, 0);

  const auto& all = m.interactions[1];
  EXPECT_EQ(all.name, "interaction_1");
  EXPECT_EQ(all.pairs, Pairs::All);
  EXPECT_TRUE(all.beam_a.empty());
  EXPECT_EQ(all.ssip.kind, Kind::Quadrature);
  EXPECT_EQ(all.ssip.resolution, 4);  // model-file default
  EXPECT_EQ(all.ssip.potential.regularization(), 0.005);
  // Lennard-Jones 4 eps ((s/x)^12 - (s/x)^6) at its minimum x = 2^(1/6) sigma: -eps
  EXPECT_NEAR(all.ssip.potential.raw(std::pow(2.0, 1.0 / 6.0) * 0.01).phi, -1.0, 1e-12);
  ASSERT_TRUE(all.shape_a && all.shape_b);  // given: the stiffness-only beam needs it
  EXPECT_EQ(all.shape_a->kind, section::ShapeKind::Circle);
  EXPECT_EQ(all.shape_b->radius, 0.05);
  EXPECT_EQ(all.density_a, 0.5);
  EXPECT_EQ(all.density_b, 0.5);
  EXPECT_EQ(all.points, 5);  // defaults
  EXPECT_EQ(all.segments, 1);
  EXPECT_EQ(all.cutoff, 0);

  const auto& limit = m.interactions[2];
  EXPECT_EQ(limit.pairs, Pairs::Within);
  EXPECT_EQ(limit.beam_a, "rod");
  EXPECT_TRUE(limit.elastic_limit);
  EXPECT_EQ(limit.ssip.kind, Kind::Quadratic);
  EXPECT_TRUE(limit.ssip.C_R.isZero(0.0));  // from the beam's stiffness, in the model
  EXPECT_TRUE(limit.ssip.C_Psi.isZero(0.0));
  EXPECT_EQ(limit.range, 0.05);
  EXPECT_TRUE(limit.reference_offset);  // default for the elastic limit (eq. 58)

  const auto& quad = m.interactions[3];
  EXPECT_EQ(quad.ssip.kind, Kind::Quadratic);
  EXPECT_FALSE(quad.elastic_limit);
  EXPECT_EQ(quad.ssip.C_R, Eigen::Vector3d(1, 2, 3).asDiagonal().toDenseMatrix());
  EXPECT_EQ(quad.ssip.C_Psi, Eigen::Vector3d(4, 5, 6).asDiagonal().toDenseMatrix());
  EXPECT_EQ(quad.range, 0.5);
  EXPECT_EQ(quad.exclusion, 0.1);
  EXPECT_TRUE(quad.reference_offset);  // default for quadratic laws
  EXPECT_EQ(quad.points, 32);
  EXPECT_EQ(quad.segments, 64);

  const auto& far = m.interactions[4];
  EXPECT_EQ(far.beam_a, "fiberB");  // the order as written
  EXPECT_EQ(far.beam_b, "fiberA");
  EXPECT_EQ(far.ssip.kind, Kind::LargeSeparation);
  EXPECT_EQ(far.ssip.terms, 0);
  ASSERT_TRUE(far.ssip.potential.single_power(k, mm));
  EXPECT_EQ(k, 2);
  EXPECT_EQ(mm, 1);
  EXPECT_FALSE(far.reference_offset);

  const auto& gap = m.interactions[5];
  EXPECT_EQ(gap.ssip.kind, Kind::SmallGap);
  EXPECT_TRUE(gap.reference_offset);  // given

  const auto& two = m.interactions[6];
  ASSERT_TRUE(two.shape_a && two.shape_b);
  EXPECT_EQ(two.shape_a->kind, section::ShapeKind::Rectangle);
  EXPECT_EQ(two.shape_a->width, 0.2);
  EXPECT_EQ(two.shape_b->kind, section::ShapeKind::Annulus);
  EXPECT_EQ(two.shape_b->inner_radius, 0.05);
}

TEST(ModelReaderInteractions, CouplingsMapOntoTheDefinition) {
  const std::string text = kBeams + kCouplings;
  const model::ModelDefinition m = read_model_string(text, "joints.yaml");
  ASSERT_EQ(m.couplings.size(), 5u);
  using M = model::CouplingDefinition::Method;
  const std::array<bool, 6> all{true, true, true, true, true, true};

  const auto& joint = m.couplings[0];
  EXPECT_EQ(joint.name, "joint");
  EXPECT_EQ(joint.where.line, line_of(text, "  - name: joint"));
  EXPECT_EQ(joint.a.beam, "fiberA");
  EXPECT_EQ(joint.a.kind, Ref::End);
  EXPECT_EQ(joint.a.node, 8);  // elements * order
  EXPECT_DOUBLE_EQ(joint.a.s, 4.0);
  EXPECT_EQ(joint.a.where.line, line_of(text, "a: {beam: fiberA, at: end}"));
  ASSERT_TRUE(joint.b.has_value());
  EXPECT_EQ(joint.b->beam, "fiberB");
  EXPECT_EQ(joint.b->kind, Ref::Start);
  EXPECT_EQ(joint.b->node, 0);
  EXPECT_EQ(joint.b->s, 0);
  EXPECT_EQ(joint.method, M::Penalty);  // default
  EXPECT_EQ(joint.eps_r, 1e6);
  EXPECT_EQ(joint.eps_psi, 1e4);
  EXPECT_EQ(joint.components, all);
  EXPECT_FALSE(joint.R0 || joint.Psi0 || joint.frame_position || joint.frame_rotation);

  const auto& ground = m.couplings[1];
  EXPECT_EQ(ground.name, "coupling_1");
  EXPECT_EQ(ground.a.kind, Ref::Arclength);
  EXPECT_EQ(ground.a.s, 0.25);
  EXPECT_FALSE(ground.b.has_value());  // fixed: the reference pose of a
  EXPECT_FALSE(ground.frame_position || ground.frame_rotation);
  EXPECT_EQ(ground.method, M::Lagrange);
  EXPECT_EQ(ground.eps_r, 0);
  EXPECT_EQ(ground.components, (std::array<bool, 6>{true, false, false, false, false, true}));

  const auto& frame = m.couplings[2];
  EXPECT_EQ(frame.a.kind, Ref::Node);
  EXPECT_EQ(frame.a.node, 3);
  EXPECT_DOUBLE_EQ(frame.a.s, 1.5);  // node 3 of 0..8 on a length 4
  EXPECT_FALSE(frame.b.has_value());
  ASSERT_TRUE(frame.frame_position && frame.frame_rotation);
  EXPECT_EQ(*frame.frame_position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(*frame.frame_rotation, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(frame.eps_r, 0);
  EXPECT_EQ(frame.eps_psi, 10);
  // translational parameter 0 switches the translational group off
  EXPECT_EQ(frame.components, (std::array<bool, 6>{false, false, false, true, true, true}));
  ASSERT_TRUE(frame.R0 && frame.Psi0);
  EXPECT_EQ(*frame.R0, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(*frame.Psi0, Eigen::Vector3d(0, 0.2, 0));

  // a ring closure on one beam: the arc's length is R * pi/2 = pi, given to the last digit
  const auto& ring = m.couplings[3];
  EXPECT_EQ(ring.a.beam, "rod");
  EXPECT_EQ(ring.b->beam, "rod");
  EXPECT_EQ(ring.b->kind, Ref::Arclength);
  EXPECT_DOUBLE_EQ(ring.b->s, std::numbers::pi);
  EXPECT_EQ(ring.components, (std::array<bool, 6>{false, true, true, false, false, false}));

  const auto& rot = m.couplings[4];
  EXPECT_EQ(rot.a.beam, "stiff");
  EXPECT_EQ(rot.a.s, 0);
  EXPECT_FALSE(rot.frame_position.has_value());  // only the rotation of the frame given
  EXPECT_EQ(*rot.frame_rotation, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(rot.components, all);
}

TEST(ModelReaderInteractions, ArclengthIsCheckedAgainstEveryGeometryLength) {
  // helix: 2 pi turns sqrt(R^2 + (pitch/2pi)^2); polyline: sum of segments; arc: R angle
  const double h = 0.5 / (2 * std::numbers::pi);
  const double helix = 2 * std::numbers::pi * 2 * std::sqrt(1 + h * h);
  auto with_s = [](const std::string& beam, double s) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", s);
    return kBeams +
           "  - name: poly\n"
           "    geometry: {type: polyline, points: [[0, 0, 0], [3, 0, 0], [3, 4, 0]]}\n"
           "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n"
           "couplings:\n  - a: {beam: " +
           beam + ", at: {s: " + buf +
           "}}\n    b: fixed\n"
           "    method: lagrange\n";
  };
  for (const auto& [beam, length] : std::vector<std::pair<std::string, double>>{
           {"stiff", helix}, {"poly", 7.0}, {"rod", std::numbers::pi}, {"fiberB", 4.0}}) {
    SCOPED_TRACE(beam);
    EXPECT_DOUBLE_EQ(read_model_string(with_s(beam, length), "s.yaml").couplings[0].a.s, length);
    EXPECT_EQ(read_model_string(with_s(beam, 0.5 * length), "s.yaml").couplings[0].a.s,
              0.5 * length);
    try {
      read_model_string(with_s(beam, length * (1 + 1e-9)), "s.yaml");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key_path(), "couplings[0].a.at.s");
      EXPECT_NE(e.message().find("(the length of beam '" + beam + "')"), std::string::npos)
          << e.what();
    }
  }
}

TEST(ModelReaderInteractions, TableFileIsTakenFromTheModelFolderAndChecked) {
  // a small table (4 nodes per axis, order-2 samples): only its loading is tested here
  const auto dir = std::filesystem::temp_directory_path() / "sectio_io_interactions_table";
  std::filesystem::create_directories(dir);
  section::CrossSection s1, s2;
  s1.shape = section::circle(0.1);
  s2.shape = section::circle(0.05);
  potential::TableOptions o;
  o.n_d = o.n_a = o.n_b = o.n_w = 4;
  o.order = 2;
  const auto phi = potential::MoleculePotential::power(-1, 6);
  io::write_file_atomically((dir / "vdw_table.json").string(),
                            potential::TabulatedLaw::build(s1, s2, phi, o).to_json_text());
  const std::string file = (dir / "model.yaml").string();
  std::ofstream(file) << kBeams
                      << "interactions:\n  - between: [fiberA, fiberB]\n"
                         "    ssip: {type: table, file: vdw_table.json}\n";
  const model::ModelDefinition m = read_model_file(file);
  const int ssip_line = static_cast<int>(std::count(kBeams.begin(), kBeams.end(), '\n')) + 3;
  ASSERT_EQ(m.interactions.size(), 1u);
  EXPECT_EQ(m.interactions[0].ssip.kind, Kind::Table);
  EXPECT_EQ(std::filesystem::path(m.interactions[0].ssip.table_file), dir / "vdw_table.json");
  EXPECT_FALSE(m.interactions[0].reference_offset);

  // a missing table is an error at the file key of the ssip line (issue 20.3)
  std::filesystem::remove(dir / "vdw_table.json");
  try {
    read_model_file(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, ssip_line) << e.what();
    EXPECT_EQ(e.where().column, 31) << e.what();  // the value of `file:`
    EXPECT_EQ(e.key_path(), "interactions[0].ssip.file") << e.what();
    EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("vdw_table.json"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ModelReaderInteractions, JsonIsReadTheSameWay) {
  const auto m = read_model_string(R"({
  "beams": [
    {"name": "a", "geometry": {"type": "line", "start": [0, 0, 0], "end": [1, 0, 0]},
     "section": {"shape": "circle", "radius": 0.1},
     "material": {"youngs_modulus": 1, "poisson_ratio": 0.3}, "internal_elasticity": false},
    {"name": "b", "geometry": {"type": "line", "start": [0, 1, 0], "end": [1, 1, 0]},
     "section": {"shape": "circle", "radius": 0.1},
     "material": {"youngs_modulus": 1, "poisson_ratio": 0.3}}],
  "interactions": [
    {"within": "a", "range": 0.1, "ssip": "elastic_limit"},
    {"between": "all", "potential": {"type": "power", "k": -1, "m": 6}, "ssip": "quadrature"}],
  "couplings": [
    {"a": {"beam": "a", "at": "end"}, "b": "fixed", "method": "lagrange",
     "components": ["x", "y", "z"]}]
})",
                                   "m.json");
  EXPECT_FALSE(m.beams[0].internal_elasticity);
  EXPECT_TRUE(m.interactions[0].elastic_limit);
  EXPECT_EQ(m.interactions[1].pairs, Pairs::All);
  EXPECT_FALSE(m.couplings[0].b.has_value());
  EXPECT_EQ(m.couplings[0].components,
            (std::array<bool, 6>{true, true, true, false, false, false}));
}

TEST(ModelReaderInteractions, LawErrorsKeepFileLineColumnAndTheFullKeyPath) {
  // errors found by the shared law reader (io/ssip_input) come out as the model reader's
  const std::string text = kBeams +
                           "interactions:\n"
                           "  - between: [fiberA, fiberB]\n"
                           "    potential: {type: lennard_jones, epsilon: 1, sigma: 0}\n";
  const int line = line_of(text, "sigma: 0");
  try {
    read_model_string(text, "law.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "law.yaml");
    EXPECT_EQ(e.where().line, line);
    EXPECT_EQ(e.where().column, 57);  // the value 0 of sigma
    EXPECT_EQ(e.key_path(), "interactions[0].potential.sigma");
    EXPECT_EQ(std::string(e.what()), "law.yaml:" + std::to_string(line) +
                                         ":57: interactions[0].potential.sigma: must be positive");
  }
}
