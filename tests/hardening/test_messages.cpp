// Hardening, messages (issue 20.6): hostile numbers that used to be reported without a
// location or with a wrong cause. Each model-file case must fail in the reader at its own
// line and key (FILE:LINE:COL: key: message, one line, exit 2 through `sectio run`), not
// as a message of a section, a curve or an element found only when the model is built
// ("section area must be positive", "SimoReissnerElement: degenerate reference geometry"),
// nor as a failed solve ("non-finite residual", exit 3). What is found only when the model
// is built carries the beam's location and key. A section pair that does not overlap is
// not blamed on overlap.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/run_command.hpp"
#include "app/section_command.hpp"
#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/network_generator.hpp"
#include "solve/linear_solver.hpp"  // have_petsc

using namespace sectio;

namespace {

// One beam, one key per line; {GEOMETRY}, {ELEMENTS}, {SECTION}, {MATERIAL} and {EXTRA}
// (lines after the loads) are replaced by each case.
const std::string kLine = "{type: line, start: [0, 0, 0], end: [1, 0, 0]}";
const std::string kCircle = "{shape: circle, radius: 0.1}";
const std::string kSteel = "{youngs_modulus: 1000, poisson_ratio: 0.3}";

std::string beam_file(const std::string& geometry = kLine, const std::string& section = kCircle,
                      const std::string& material = kSteel, const std::string& extra = "",
                      const std::string& elements = "4") {
  return "beams:\n"                                              // 1
         "  - name: A\n"                                         // 2
         "    geometry: " + geometry + "\n"                      // 3
         "    elements: " + elements + "\n"                      // 4
         "    section: " + section + "\n"                        // 5
         "    material: " + material + "\n"                      // 6
         "    mass: {density: 1}\n"                              // 7
         "supports:\n"                                           // 8
         "  - {beam: A, at: start, fix: all}\n"                  // 9
         "loads:\n"                                              // 10
         "  - {type: nodal, beam: A, at: end, force: [0, -1, 0]}\n"  // 11
         + extra;                                                // 12...
}
std::string stiffness_model(const std::string& stiffness) {
  return "beams:\n"
         "  - name: A\n"
         "    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}\n"
         "    elements: 4\n"
         "    stiffness: " + stiffness + "\n"                    // 5
         "supports:\n"
         "  - {beam: A, at: start, fix: all}\n";
}
std::string dynamics(const std::string& end_time, const std::string& time_step) {
  return beam_file(kLine, kCircle, kSteel, "dynamics:\n  integrator: generalized_alpha\n  end_time: " + end_time +
                               "\n  time_step: " + time_step + "\n");  // 14, 15
}

struct Case {
  std::string name, text;
  int line;
  std::string key, message;
};

std::vector<Case> cases() {
  const std::string &line = kLine, &circle = kCircle, &steel = kSteel;
  std::vector<Case> c = {
      // sizes whose area and moments underflow or overflow (was: "section area must be
      // positive", no file, no key; or a solve that fails)
      {"radius 1e-300", beam_file(line, "{shape: circle, radius: 1e-300}"), 5,
       "beams[0].section.radius", "radius 1e-300 gives a section of area 0"},
      {"radius 1e200", beam_file(line, "{shape: circle, radius: 1e200}"), 5,
       "beams[0].section.radius", "overflows double precision"},
      {"rectangle height 1e-200", beam_file(line, "{shape: rectangle, width: 1, height: 1e-200}"), 5,
       "beams[0].section.height", "underflows double precision"},
      {"ellipse a 1e-160", beam_file(line, "{shape: ellipse, a: 1e-160, b: 1}"), 5,
       "beams[0].section.a", "underflows"},
      {"annulus radius 1e-300", beam_file(line, "{shape: annulus, radius: 1e-300, inner_radius: 0}"), 5,
       "beams[0].section.radius", "underflows"},
      {"youngs modulus 1e308", beam_file(line, circle, "{youngs_modulus: 1e308, poisson_ratio: 0.3}"),
       6, "beams[0].material.youngs_modulus", "outside 1e-200..1e200"},
      {"youngs modulus 1e-300", beam_file(line, circle, "{youngs_modulus: 1e-300, poisson_ratio: 0.3}"),
       6, "beams[0].material.youngs_modulus", "outside 1e-200..1e200"},
      {"radius 1e-40: bending lost in round-off", beam_file(line, "{shape: circle, radius: 1e-40}"), 5,
       "beams[0].section.radius", "the bending stiffness is lost in the round-off"},
      {"radius 1e-70: stiffness out of scale", beam_file(line, "{shape: circle, radius: 1e-70}"), 5,
       "beams[0].section.radius", "outside 1e-200..1e200"},
      {"stiffness EA denormal",
       stiffness_model("{EA: 1e-310, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}"), 5,
       "beams[0].stiffness.EA", "expected a positive normal double"},
      {"stiffness EI2 1e250",
       stiffness_model("{EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1e250, EI3: 1}"), 5,
       "beams[0].stiffness.EI2", "outside 1e-200..1e200"},
      // coordinates that are not representable (was: "SimoReissnerElement: degenerate
      // reference geometry" / "reference triad is not a rotation", no file, no key)
      {"start -1e308", beam_file("{type: line, start: [-1e308, 0, 0], end: [1e308, 0, 0]}"), 3,
       "beams[0].geometry.start[0]", "expected |value| <= 1e+150 (squared lengths must be "
                                     "representable in double precision), got -1e+308"},
      {"end 1e308 near start 1e308",
       beam_file("{type: line, start: [1e308, 0, 0], end: [1e308, 1e293, 0]}"), 3,
       "beams[0].geometry.start[0]", "squared lengths must be representable"},
      {"end 1e-200 (was: zero length)", beam_file("{type: line, start: [0, 0, 0], end: [1e-200, 0, 0]}"),
       3, "beams[0].geometry.end", "= 1e-200 / 4 = 2.5e-201 is below 1e-150"},
      {"length lost in the round-off of the coordinates",
       beam_file("{type: line, start: [1e6, 0, 0], end: [1000000.0000001, 0, 0]}"), 3,
       "beams[0].geometry.end", "lost in round-off"},
      {"arc radius 1e200", beam_file("{type: arc, radius: 1e200, angle: 90}"), 3,
       "beams[0].geometry.radius", "expected |value| <= 1e+150"},
      {"helix turns 1e300", beam_file("{type: helix, radius: 1, pitch: 1, turns: 1e300}"), 3,
       "beams[0].geometry.turns", "expected |value| <= 1e+150"},
      {"polyline point 1e-200 apart",
       beam_file("{type: polyline, points: [[0, 0, 0], [1, 0, 0], [1, 1e-200, 0]]}"), 3,
       "beams[0].geometry.points[2]", "lost in the round-off"},
      {"twist 1e300", beam_file("{type: line, start: [0, 0, 0], end: [1, 0, 0], twist: 1e300}"), 3,
       "beams[0].geometry.twist", "expected |twist| <= 1e12 degrees"},
      {"e2 1e-200 (was: parallel to the axis)",
       beam_file("{type: line, start: [0, 0, 0], end: [1, 0, 0], e2: [0, 1e-200, 0]}"), 3,
       "beams[0].geometry.e2", "squared length neither underflows nor overflows"},
      {"arc normal 1e200", beam_file("{type: arc, radius: 1, angle: 90, normal: [0, 0, 1e200]}"), 3,
       "beams[0].geometry.normal", "squared length neither underflows nor overflows"},
      {"elements far too many for the length",
       beam_file("{type: line, start: [0, 0, 0], end: [1e-145, 0, 0]}", circle, steel, "", "1000000"),
       4, "beams[0].elements", "give fewer elements"},
      // integers beyond a long: the range, not just "expected an integer"
      {"output every beyond an int (was: expected an integer >= 1)",
       beam_file(line, circle, steel, "output: {every: 3000000000}\n"), 12, "output.every",
       "expected an integer in 1..2147483647, got 3000000000"},
      {"output every beyond a long", beam_file(line, circle, steel, "output: {every: 99999999999999999999}\n"),
       12, "output.every", "99999999999999999999 (out of range)"},
      // times whose square the integrators cannot divide by (was: "non-finite residual",
      // exit 3)
      {"time_step 1e-200", dynamics("1e-200", "1e-200"), 14, "dynamics.end_time",
       "expected a time in 1e-100..1e100"},
      {"time_step 1e-101 of end_time 1e-95", dynamics("1e-95", "1e-101"), 15,
       "dynamics.time_step", "expected a time in 1e-100..1e100"},
      {"end_time 1e300", dynamics("1e300", "1e300"), 14, "dynamics.end_time",
       "expected a time in 1e-100..1e100"},
  };
  if (solve::have_petsc()) {
    // was: logged as "singular tangent", the run went on with another solver, exit 0
    const std::string petsc = "solver: {linear_solver: petsc, petsc: {options: \"";
    c.push_back({"petsc -pc_type bogus", beam_file(line, circle, steel, petsc + "-pc_type bogus\"}}\n"),
                 12, "solver.petsc.options", "Unable to find requested PC type bogus"});
    c.push_back({"petsc option misspelled",
                 beam_file(line, circle, steel, petsc + "-ksp_rtoll 1e-3\"}}\n"), 12,
                 "solver.petsc.options", "PETSc did not use the option -ksp_rtoll"});
  }
  return c;
}

// `sectio run FILE --out DIR --quiet`; -1 if it threw.
int run_quietly(const std::string& file, const std::string& out_dir, std::ostream& out,
                std::ostream& err) {
  app::RunOptions options;
  options.model_file = file;
  options.out_dir = out_dir;
  options.quiet = true;
  try {
    return app::run_model(options, out, err);
  } catch (...) {
    return -1;
  }
}

// The message of building the FE model of `d` ("" if it builds).
std::string build_error(const model::ModelDefinition& d) {
  try {
    model::BeamModel m(d);
  } catch (const model::ModelError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(HostileMessages, EveryHostileNumberIsRefusedAtItsKeyWithATrueMessage) {
  const auto dir = std::filesystem::temp_directory_path() / "sectio_hardening_messages";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // the base files are valid
  io::read_model_string(beam_file(), "base.yaml");
  io::read_model_string(stiffness_model("{EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}"), "s");
  io::read_model_string(dynamics("1", "0.1"), "dynamics.yaml");
  const std::vector<Case> all = cases();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    SCOPED_TRACE(c.name);
    const std::string file = (dir / ("m" + std::to_string(i) + ".yaml")).string();
    std::ofstream(file) << c.text;
    const std::string out_dir = (dir / ("out" + std::to_string(i))).string();
    std::ostringstream out, err;
    const int code = run_quietly(file, out_dir, out, err);
    const std::string e = err.str();
    EXPECT_EQ(code, app::kBadInput) << e;
    EXPECT_TRUE(out.str().empty()) << out.str();
    EXPECT_FALSE(std::filesystem::exists(out_dir));
    const std::string where = "error: " + file + ":" + std::to_string(c.line) + ":";
    EXPECT_EQ(e.rfind(where, 0), 0u) << "expected '" << where << "' in " << e;
    EXPECT_NE(e.find(": " + c.key + ": "), std::string::npos) << "no key " << c.key << " in " << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  }
  std::filesystem::remove_all(dir);
}

// What only the model build finds (a definition not from the reader, or a check the reader
// does not make) carries the beam's location and key, once.
TEST(HostileMessages, BuildErrorsOfABeamNameItsFileLineAndKey) {
  model::ModelDefinition d = io::read_model_string(beam_file(), "base.yaml");
  d.beams[0].section.radius = 1e-300;  // bypasses the reader's check
  const std::string tiny = build_error(d);
  EXPECT_EQ(tiny.rfind("base.yaml:2:5: beams[0]: beam 'A': ", 0), 0u) << tiny;
  EXPECT_NE(tiny.find("must be positive"), std::string::npos) << tiny;
  d = io::read_model_string(beam_file(), "base.yaml");
  d.beams[0].geometry.start = Eigen::Vector3d(-1e308, 0, 0);
  d.beams[0].geometry.end = Eigen::Vector3d(1e308, 0, 0);
  const std::string huge = build_error(d);
  EXPECT_EQ(huge.rfind("base.yaml:2:5: beams[0]: beam 'A': ", 0), 0u) << huge;
}

// `sectio section` on a pair far apart whose numbers overflow: not blamed on overlap.
TEST(HostileMessages, NonFiniteSectionPairSaysWhatHappened) {
  auto message = [](const std::string& text) -> std::string {
    try {
      app::evaluate_section_text(text, "pair.yaml", false, "");
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  const std::string far =
      "section1: {shape: circle, radius: 1e200}\n"
      "section2: {shape: circle, radius: 0.5}\n"
      "law: {type: power, k: -1, m: 6}\n"
      "R21: [1e201, 0, 0]\n"
      "resolution: 3\n";
  const std::string f = message(far);
  EXPECT_EQ(f.rfind("pair.yaml:3: law: ", 0), 0u) << f;
  EXPECT_NE(f.find("the sections do not overlap"), std::string::npos) << f;
  EXPECT_NE(f.find("|R21| = 1e+201"), std::string::npos) << f;  // was |R21| = inf
  EXPECT_EQ(f.find("give the regularization x_reg"), std::string::npos) << f;
  // coincident sections: overlap is the cause, and the message says so
  std::string coincident = far;
  coincident.replace(coincident.find("1e200"), 5, "0.5");
  coincident.replace(coincident.find("1e201"), 5, "1e-300");
  const std::string c = message(coincident);
  EXPECT_NE(c.find("overlapping sections); give the regularization x_reg"), std::string::npos)
      << c;
  // regularized, but below x_reg = 1e-300 the numbers overflow: not blamed on a missing x_reg
  std::string regularized = coincident;
  regularized.replace(regularized.find("m: 6}"), 5, "m: 6, x_reg: 1e-300}");
  const std::string g = message(regularized);
  EXPECT_NE(g.find("the law is regularized (x_reg = 1e-300), but the numbers overflow"),
            std::string::npos) << g;
  // a rotation vector of 1e300 rad (was: a NaN blamed on the law) at its own key
  std::string turned = far;
  turned.replace(turned.find("resolution"), 0, "Psi21: [1e300, 0, 0]\n");
  const std::string t = message(turned);
  EXPECT_EQ(t.rfind("pair.yaml:5: Psi21: expected a rotation vector with |Psi21| <= 1e8 rad", 0),
            0u) << t;
}

// `generate --fibres 100000000` blamed `--max-draws: ... got -1474835480`, an option not
// given (the default 200 N + 1000 overflowed an int): now the fibres' own cap.
TEST(HostileMessages, ManyFibresAreRefusedAtFibresNotAtMaxDraws) {
  model::NetworkParameters p;
  p.fibres = 100000000;
  try {
    model::resolved(p);
    FAIL() << "no error";
  } catch (const model::NetworkParameterError& e) {
    const std::string w = e.what();
    EXPECT_EQ(w.rfind("fibres: expected at most 50,000 fibres", 0), 0u) << w;
  }
  p.fibres = 50000;
  EXPECT_EQ(model::resolved(p).max_draws, 200 * 50000 + 1000);
}
