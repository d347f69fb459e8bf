// Hardening, bounded work (issue 20.4): inputs that asked for unbounded work or memory are
// refused at once, before anything big is read, built or allocated, with a located message:
// non-regular and oversized model and section files, step counts and element counts above
// their caps, a 1 MB title, a sum of aliased law terms, polygon quadratures of 6.6e11
// molecule pairs, and models whose interactions do not fit into the memory limit that applies
// (MemAvailable, cgroup, RLIMIT_AS). Every test runs well under 2 s and allocates nothing big.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "app/run_command.hpp"
#include "app/section_command.hpp"
#include "app/work_estimate.hpp"
#include "io/input_limits.hpp"
#include "io/model_reader.hpp"
#include "model/beam_model.hpp"
#include "model/interactions.hpp"

using namespace sectio;
namespace fs = std::filesystem;

namespace {

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sectio_bounded_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = temp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// `sectio run FILE`: exit status and the message, timed.
struct RunResult {
  int code = 0;
  std::string out, err;
  double seconds = 0;
};
RunResult run(const std::string& file, const std::string& out_dir = "", bool quiet = true) {
  app::RunOptions o;
  o.model_file = file;
  o.out_dir = out_dir.empty() ? temp("out_unused").string() : out_dir;
  o.quiet = quiet;
  std::ostringstream out, err;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r;
  r.code = app::run_model(o, out, err);
  r.seconds = seconds_since(t0);
  r.out = out.str();
  r.err = err.str();
  return r;
}

// The reader's error for a model text: location, key and message.
struct Refusal {
  bool refused = false;
  int line = 0, column = 0;
  std::string key, message, what;
};
Refusal read(const std::string& text) {
  Refusal r;
  try {
    io::read_model_string(text, "m.yaml");
  } catch (const io::InputError& e) {
    r.refused = true;
    r.line = e.where().line;
    r.column = e.where().column;
    r.key = e.key_path();
    r.message = e.message();
    r.what = e.what();
  }
  return r;
}

const std::string kBeam =
    "beams:\n"                                                            // 1
    "  - name: b\n"                                                       // 2
    "    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}\n"      // 3
    "    elements: 2\n"                                                   // 4
    "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n"    // 5
    "supports:\n"                                                         // 6
    "  - {beam: b, at: start, fix: all}\n"                                // 7
    "loads:\n"                                                            // 8
    "  - {type: nodal, beam: b, at: end, force: [0, 0.001, 0]}\n";        // 9

void expect_refused(const Refusal& r, int line, const std::string& key, const std::string& fragment) {
  ASSERT_TRUE(r.refused) << key;
  EXPECT_EQ(r.line, line) << r.what;
  EXPECT_EQ(r.key, key) << r.what;
  EXPECT_NE(r.message.find(fragment), std::string::npos) << r.what;
}

// kBeam with a second beam 'c' (lines 6-8), for interactions between b and c.
std::string two_beams() {
  std::string text = kBeam;
  text.insert(text.find("supports:"), "  - name: c\n    geometry: {type: line, start: [0, 1, 0], end: [1, 1, 0]}\n"
                                      "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n");
  return text;
}

std::string section_error(const std::string& file) {
  std::ostringstream out, err;
  const int code = app::run_section_command(file, false, "", out, err);
  EXPECT_EQ(code, 2) << out.str();
  EXPECT_TRUE(out.str().empty());
  return err.str();
}

std::string polygon(int n, double radius) {
  std::ostringstream s;
  s << "[";
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    s << (i ? ", " : "") << "[" << radius * std::cos(a) << ", " << radius * std::sin(a) << "]";
  }
  s << "]";
  return s.str();
}

}  // namespace

// --- files -----------------------------------------------------------------------------------

TEST(BoundedFiles, ModelFileThatIsADeviceIsRefusedBeforeReading) {
  const RunResult r = run("/dev/zero");  // used to read 1.5 GB before complaining
  EXPECT_EQ(r.code, app::kBadInput);
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_NE(r.err.find("error: /dev/zero: is not a regular file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing was read"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(BoundedFiles, ModelFileAboveTheCapIsRefusedBeforeReading) {
  const fs::path p = temp("big.yaml");
  { std::ofstream(p) << "beams: []\n"; }
  fs::resize_file(p, std::uintmax_t(200) << 20);  // 200 MiB, sparse: nothing written
  const RunResult r = run(p.string());
  EXPECT_EQ(r.code, app::kBadInput);
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_NE(r.err.find("is 200 MiB: the model file is larger than the cap of 64 MiB"),
            std::string::npos)
      << r.err;
  fs::remove(p);
}

TEST(BoundedFiles, ModelPathThatIsAFolderIsNamedAsSuch) {
  const RunResult r = run(fs::temp_directory_path().string());
  EXPECT_EQ(r.code, app::kBadInput);
  EXPECT_NE(r.err.find("is a folder, not a model file"), std::string::npos) << r.err;
}

TEST(BoundedFiles, SectionFileThatIsADeviceOrTooLargeIsRefusedBeforeReading) {
  auto t0 = std::chrono::steady_clock::now();
  std::string e = section_error("/dev/zero");
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_NE(e.find("/dev/zero: is not a regular file"), std::string::npos) << e;
  const fs::path p = temp("big_section.yaml");
  { std::ofstream(p) << "section1: {shape: circle, radius: 1}\n"; }
  fs::resize_file(p, std::uintmax_t(100) << 20);
  t0 = std::chrono::steady_clock::now();
  e = section_error(p.string());
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_NE(e.find("the section file is larger than the cap of 16 MiB"), std::string::npos) << e;
  fs::remove(p);
}

// --- step and element counts ------------------------------------------------------------------

TEST(BoundedSteps, CountsAboveTheirCapsAreRefusedAtTheirKey) {
  struct Case {
    std::string extra;
    int line, column;
    std::string key, fragment;
  };
  const std::vector<Case> cases = {
      {"solver: {load_steps: 2000000000}\n", 10, 22, "solver.load_steps",
       "expected at most 1,000,000 load steps"},
      {"solver: {load_steps: 99999999999999999999999}\n", 10, 22, "solver.load_steps",
       "expected at most 1,000,000 load steps"},
      {"solver: {max_iterations: 2000000000}\n", 10, 26, "solver.max_iterations",
       "expected at most 100,000 Newton iterations per step"},
      {"solver: {method: arc_length, arc_length: {max_steps: 5000000}}\n", 10, 54,
       "solver.arc_length.max_steps", "expected at most 1,000,000 arc-length steps"},
      {"phases:\n  - {steps: 2000000, loads: {l: 1}}\n", 11, 13, "phases[0].steps",
       "expected at most 1,000,000 steps"},
      {"phases:\n  - {steps: 600000, loads: {l: 1}}\n  - {steps: 600000}\n", 12, 13,
       "phases[1].steps", "the phases up to this one have 1,200,000 steps, above the cap"},
      {"dynamics: {end_time: 1000, time_step: 0.0001}\n", 10, 39, "dynamics.time_step",
       "end_time / time_step = 10,000,000 time steps, above the cap of 1,000,000"},
      {"dynamics: {end_time: 1, time_step: 1e-300}\n", 10, 36, "dynamics.time_step",
       "above the cap of 1,000,000 steps"},
  };
  for (const Case& c : cases) {
    std::string text = kBeam;
    if (c.extra.rfind("phases", 0) == 0)  // phases ramp named loads
      text.replace(text.find("{type: nodal"), 12, "{name: l, type: nodal");
    if (c.extra.rfind("dynamics", 0) == 0)
      text.replace(text.find("    stiffness"), 0, "    mass: {per_length: 1, inertia: [1, 1, 1]}\n");
    const int shift = c.extra.rfind("dynamics", 0) == 0 ? 1 : 0;
    const Refusal r = read(text + c.extra);
    ASSERT_TRUE(r.refused) << c.extra;
    EXPECT_EQ(r.line, c.line + shift) << c.extra << r.what;
    EXPECT_EQ(r.column, c.column) << c.extra << r.what;
    EXPECT_EQ(r.key, c.key) << c.extra << r.what;
    EXPECT_NE(r.message.find(c.fragment), std::string::npos) << c.extra << r.what;
  }
  // elements: "at most", not "expected an integer >= 1"
  std::string text = kBeam;
  text.replace(text.find("elements: 2"), 11, "elements: 3000000000");
  const Refusal r = read(text);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.what,
            "m.yaml:4:15: beams[0].elements: expected at most 1,000,000,000 elements per beam (a "
            "cap on the work of one run, docs/model-file.md \"Limits\"), got 3000000000");
  // the caps themselves are accepted
  EXPECT_FALSE(read(kBeam + "solver: {load_steps: 1000000, max_iterations: 100000}\n").refused);
}

// --- title -----------------------------------------------------------------------------------

TEST(BoundedTitle, AHugeTitleIsRefusedAtItsKey) {
  const std::string title(1 << 20, 'x');  // the was 200 MB
  const auto t0 = std::chrono::steady_clock::now();
  const Refusal r = read("title: " + title + "\n" + kBeam);
  EXPECT_LT(seconds_since(t0), 1.0);
  ASSERT_TRUE(r.refused);
  EXPECT_EQ(r.line, 1);
  EXPECT_EQ(r.column, 8);
  EXPECT_EQ(r.key, "title");
  EXPECT_NE(r.message.find("expected at most 1,000 characters, got 1,048,576"), std::string::npos)
      << r.message;
  EXPECT_LT(r.what.size(), 300u);  // the message does not quote the title
}

TEST(BoundedTitle, TheRunHeaderIsOneLine) {
  const std::string title = "\"first line\\nsecond line " + std::string(900, 'y') + "\"";
  const fs::path model = write("title.yaml", "title: " + title + "\n" + kBeam +
                                                 "solver: {load_steps: 1}\noutput: {vtu: false}\n");
  const fs::path out = temp("title_out");
  fs::remove_all(out);
  const RunResult r = run(model.string(), out.string(), false);  // -q would print no header
  ASSERT_EQ(r.code, app::kConverged) << r.err;
  const std::string first = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(first, "sectio run: first line ...");
  EXPECT_EQ(r.out.find("second line"), std::string::npos);
  fs::remove_all(out);
}

// --- law terms and section quadratures ----------------------------------------------------------

TEST(BoundedLaw, ASumOfAliasedTermsIsRefusedAtTerms) {
  // 100,000 aliases of one term: a 400 kB file whose every molecule pair would sum them all
  std::string terms = "[&t {type: power, k: -1, m: 6}";
  for (int i = 1; i < 100000; ++i) terms += ", *t";
  terms += "]";
  const fs::path p = write("sum.yaml", "section1: {shape: circle, radius: 1}\n"
                                       "section2: {shape: circle, radius: 1}\n"
                                       "law: {type: sum, terms: " + terms + "}\n"
                                       "R21: [0, 3, 0]\n");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = section_error(p.string());
  EXPECT_LT(seconds_since(t0), 2.0);
  EXPECT_NE(e.find(p.string() + ":3: law.terms: expected at most 64 terms, got 100,000"),
            std::string::npos)
      << e;
  // the same in a model file, at the interaction's potential
  const Refusal m = read(two_beams() + "interactions:\n  - between: [b, c]\n"
                                "    potential: {type: sum, x_reg: 0.1, terms: " + terms + "}\n"
                                "    section: {shape: circle, radius: 0.1}\n");
  expect_refused(m, 15, "interactions[0].potential.terms", "expected at most 64 terms");
}

TEST(BoundedLaw, DensitySamplesAndPolygonVerticesAreCapped) {
  std::string samples = "[&s {point: [0, 0], value: 1}";
  for (int i = 1; i < 5000; ++i) samples += ", *s";
  samples += "]";
  const fs::path p = write("samples.yaml", "section1: {shape: circle, radius: 1, density_samples: " +
                                               samples + "}\n"
                                               "section2: {shape: circle, radius: 1}\n"
                                               "law: {type: power, k: -1, m: 6}\nR21: [0, 3, 0]\n");
  std::string e = section_error(p.string());
  EXPECT_NE(e.find(":1: section1.density_samples: expected at most 1,000 samples, got 5,000"),
            std::string::npos)
      << e;
  const fs::path q = write("vertices.yaml", "section1: {shape: polygon, points: " +
                                                polygon(5000, 1.0) + "}\n"
                                                "section2: {shape: circle, radius: 1}\n"
                                                "law: {type: power, k: -1, m: 6}\nR21: [0, 3, 0]\n");
  const auto t0 = std::chrono::steady_clock::now();
  e = section_error(q.string());
  EXPECT_LT(seconds_since(t0), 2.0);  // ear clipping of 5,000 vertices would take minutes
  EXPECT_NE(e.find(":1: section1.points: expected at most 1,000 polygon vertices, got 5,000"),
            std::string::npos)
      << e;
}

TEST(BoundedLaw, PolygonQuadratureAboveTheCapIsRefusedWithItsCost) {
  // two 200-vertex polygons at resolution 64: 811,008 points each, 6.6e11 molecule pairs
  const std::string poly = polygon(200, 1.0);
  const fs::path p = write("poly.yaml", "section1: {shape: polygon, points: " + poly + "}\n"
                                        "section2: {shape: polygon, points: " + poly + "}\n"
                                        "law: {type: power, k: -1, m: 6}\n"
                                        "R21: [0, 3, 0]\n"
                                        "resolution: 64\n");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = section_error(p.string());
  EXPECT_LT(seconds_since(t0), 1.0);
  EXPECT_NE(e.find(p.string() +
                   ":5: resolution: the section quadrature at resolution 64 needs 6.58e+11 "
                   "molecule-pair evaluations per section pair (811,008 x 811,008 points), "
                   "above the cap of 250,000,000; lower the resolution"),
            std::string::npos)
      << e;
  // two circles at resolution 64 (8,320 points each, examples/sections/disks_vdw_small_gap)
  // stay allowed, a 5-vertex polygon too (3 x 4,096 points); a 6-vertex one is over the cap
  section::CrossSection circle;
  circle.shape = section::circle(1.0);
  EXPECT_EQ(io::quadrature_work_problem(circle, circle, 64, 1), "");
  section::CrossSection pentagon, hexagon;
  pentagon.shape.kind = hexagon.shape.kind = section::ShapeKind::Polygon;
  pentagon.shape.points.resize(5);
  hexagon.shape.points.resize(6);
  EXPECT_EQ(io::quadrature_work_problem(pentagon, pentagon, 64, 1), "");
  EXPECT_NE(io::quadrature_work_problem(hexagon, hexagon, 64, 1), "");
  EXPECT_EQ(io::quadrature_points(hexagon.shape, 64), 4.0 * 4096);
  // in a model file: at the interaction's resolution
  const Refusal m = read(two_beams() + "interactions:\n  - between: [b, c]\n"
                                "    potential: {type: power, k: -1, m: 6}\n"
                                "    section: {shape: polygon, points: " + poly + "}\n"
                                "    resolution: 64\n");
  expect_refused(m, 17, "interactions[0].resolution", "needs 6.58e+11 molecule-pair evaluations");
}

// --- memory: interactions and the limit that applies ---------------------------------------------

namespace {

// n x n parallel fibres along x (spacing h in y and z), `elements` linear elements each,
// molecular vdW between all (resolution 2, 5 points), with a cutoff.
model::ModelDefinition fibre_bundle(int n, int elements, double h, double cutoff) {
  model::ModelDefinition d;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      model::BeamDefinition b;
      b.name = "f" + std::to_string(i) + "_" + std::to_string(j);
      b.geometry.start = {0, i * h, j * h};
      b.geometry.end = {1, i * h, j * h};
      b.elements = elements;
      b.section.kind = model::SectionDefinition::Kind::Circle;
      b.section.radius = 0.01;
      b.section.youngs_modulus = 1e3;
      b.section.poisson_ratio = 0.3;
      d.beams.push_back(b);
    }
  model::InteractionDefinition in;
  in.name = "vdw";
  in.pairs = model::InteractionDefinition::Pairs::All;
  in.ssip.kind = potential::SsipDefinition::Kind::Quadrature;
  in.ssip.potential = potential::MoleculePotential::power(-1e-6, 6, 0.005);
  in.ssip.resolution = 2;
  in.points = 5;
  in.cutoff = cutoff;
  d.interactions.push_back(in);
  return d;
}

}  // namespace

TEST(BoundedMemory, ElementPairsAreThoseThePairSearchFindsInTheReferenceConfiguration) {
  // 4 x 4 fibres of 6 elements at spacing 0.1, cutoffs from "no neighbour" to "two rows
  // away" and none: the estimate counts the pairs of the first assembly exactly.
  for (double cutoff : {0.05, 0.12, 0.25, 0.0}) {
    const model::ModelDefinition d = fibre_bundle(4, 6, 0.1, cutoff);
    const app::MemoryEstimate e = app::estimate_memory(d);
    const model::BeamModel fe(d);
    std::vector<model::InteractionRecord> rec;
    std::vector<model::CouplingRecord> cpl;
    fe.interaction_output(fe.reference_state(), rec, cpl);
    ASSERT_EQ(rec.size(), 1u);
    EXPECT_EQ(e.element_pairs, rec[0].element_pairs) << "cutoff " << cutoff;
    EXPECT_FALSE(e.pairs_partly_counted);
    EXPECT_EQ(e.section_pairs, 25.0 * rec[0].element_pairs);
    EXPECT_EQ(e.law_points, 2 * (2 * 6));  // a circle at resolution 2: 2 radii x 6 angles
    EXPECT_EQ(e.law_terms, e.section_pairs * 12 * 12);
    if (cutoff == 0.0) {  // no cutoff: every pair of elements of different fibres
      EXPECT_EQ(e.element_pairs, 0.5 * (96.0 * 96 - 16 * 36));
    }
    // the interaction adds its pair blocks to the tangent (2 x 12 x 12 per pair)
    EXPECT_EQ(e.tangent_nonzeros, 96 * 144 + 288.0 * e.element_pairs);
  }
}

TEST(BoundedMemory, ThreeThousandFibresBetweenAllCountTheirInteractions) {
  // The case: 3,000 beams `between: all` took 2.25 GB while the estimate had no
  // interaction term. Here 55 x 55 = 3,025 fibres of 12 elements, all within one cutoff.
  const model::ModelDefinition d = fibre_bundle(55, 12, 0.002, 0.3);
  const auto t0 = std::chrono::steady_clock::now();
  const app::MemoryEstimate e = app::estimate_memory(d, 4.0 * 1073741824.0);
  EXPECT_LT(seconds_since(t0), 2.0);
  EXPECT_GT(e.element_pairs, 1e5);
  EXPECT_GT(e.interaction_bytes, 4.0 * 1073741824.0 - e.bytes + e.interaction_bytes);
  const std::string m = app::memory_problem(d, {4.0 * 1073741824.0, "a test limit"});
  EXPECT_NE(m.find("model too large for memory"), std::string::npos) << m;
  EXPECT_NE(m.find("interacting element pairs"), std::string::npos) << m;
  EXPECT_NE(m.find("but only 4 GiB are available (a test limit)"), std::string::npos) << m;
  EXPECT_NE(m.find("shorter interaction cutoff"), std::string::npos) << m;
  // the same fibres far apart (spacing 10 x the cutoff) have no pairs and fit
  const app::MemoryEstimate apart = app::estimate_memory(fibre_bundle(55, 12, 3.0, 0.3));
  EXPECT_EQ(apart.element_pairs, 0);
  EXPECT_LT(apart.bytes, 0.5 * 1073741824.0);
}

TEST(BoundedMemory, AssembliesThatWouldNotEndAreRefused) {
  // 2,025 fibres without a cutoff at resolution 20: 2.05e6 element pairs x 25 section pairs x
  // 840^2 molecule pairs = 3.6e13 per assembly
  model::ModelDefinition d = fibre_bundle(45, 1, 0.1, 0.0);
  d.interactions[0].ssip.resolution = 20;
  const std::string m = app::memory_problem(d, {1e15, "a test limit"});
  EXPECT_NE(m.find("too much work: one assembly evaluates an estimated 3.61e+13 molecule pairs"),
            std::string::npos)
      << m;
}

TEST(BoundedMemory, RlimitAsIsTheLimitThatApplies) {
  // A model of ~4 GiB: fits into this machine's memory, but not under a 1 GiB address space.
  model::ModelDefinition d;
  model::BeamDefinition b;
  b.name = "b";
  b.elements = 500000;
  d.beams.push_back(b);
  const double need = app::estimate_memory(d).bytes;
  ASSERT_GT(need, 2.0 * 1073741824.0);
  const app::MemoryLimit free_now = app::available_memory();
  if (free_now.bytes > 0 && free_now.bytes < need) GTEST_SKIP() << "machine too full now";
  EXPECT_EQ(app::memory_problem(d), "");
  int fd[2];
  ASSERT_EQ(::pipe(fd), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // child: limit the address space to what it maps + 1 GiB, then ask
    ::close(fd[0]);
    std::ifstream status("/proc/self/status");
    std::string line;
    long vm_kb = 0;
    while (std::getline(status, line))
      if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stol(line.substr(7));
    rlimit r{};
    r.rlim_cur = r.rlim_max = rlim_t(vm_kb) * 1024 + (rlim_t(1) << 30);
    std::string msg = ::setrlimit(RLIMIT_AS, &r) == 0 ? app::memory_problem(d) : "setrlimit failed";
    std::ostringstream log;
    const app::RunOutcome o = app::run_model_definition(d, "", log, nullptr);
    msg += "\n--\n" + std::to_string(o.status) + " " + o.error;
    (void)!::write(fd[1], msg.data(), msg.size());
    ::_exit(0);
  }
  ::close(fd[1]);
  std::string got;
  char buf[4096];
  for (ssize_t k; (k = ::read(fd[0], buf, sizeof buf)) > 0;) got.append(buf, std::size_t(k));
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << got;
  EXPECT_NE(got.find("model too large for memory"), std::string::npos) << got;
  EXPECT_NE(got.find("are available (RLIMIT_AS (ulimit -v) of "), std::string::npos) << got;
  EXPECT_NE(got.find("this process already maps)"), std::string::npos) << got;
  EXPECT_NE(got.find("--\n" + std::to_string(app::kBadInput) + " model too large for memory"),
            std::string::npos)
      << got;
}

TEST(BoundedMemory, CgroupLimitsAreReadFromV2AndV1Hierarchies) {
  const fs::path root = temp("cgroup");
  fs::remove_all(root);
  // v2: /a/b limited to 1 GiB with 256 MiB in use (64 MiB of it page cache), parent 4 GiB
  fs::create_directories(root / "v2/a/b");
  std::ofstream(root / "v2/a/memory.max") << "4294967296\n";
  std::ofstream(root / "v2/a/memory.current") << "268435456\n";
  std::ofstream(root / "v2/a/b/memory.max") << "1073741824\n";
  std::ofstream(root / "v2/a/b/memory.current") << "268435456\n";
  std::ofstream(root / "v2/a/b/memory.stat") << "anon 201326592\nfile 67108864\n";
  std::string which;
  const double v2 = app::cgroup_available_bytes("0::/a/b\n", (root / "v2").string(),
                                                (root / "v1").string(), &which);
  EXPECT_EQ(v2, 1073741824.0 - 268435456.0 + 67108864.0);
  EXPECT_NE(which.find("a/b/memory.max = 1 GiB minus 0.25 GiB in use"), std::string::npos) << which;
  // "max" everywhere: no limit
  std::ofstream(root / "v2/a/memory.max") << "max\n";
  std::ofstream(root / "v2/a/b/memory.max") << "max\n";
  EXPECT_EQ(app::cgroup_available_bytes("0::/a/b\n", (root / "v2").string(), "", nullptr), 0);
  // v1 inside a container: the cgroup's own folder is not visible, the mount point is it
  fs::create_directories(root / "v1");
  std::ofstream(root / "v1/memory.limit_in_bytes") << "2147483648\n";
  std::ofstream(root / "v1/memory.usage_in_bytes") << "1073741824\n";
  std::ofstream(root / "v1/memory.stat") << "cache 5\ntotal_cache 0\n";
  EXPECT_EQ(app::cgroup_available_bytes("4:memory:/process_api/x\n0::/\n", (root / "none").string(),
                                        (root / "v1").string(), &which),
            1073741824.0);
  EXPECT_NE(which.find("memory.limit_in_bytes = 2 GiB minus 1 GiB in use"), std::string::npos)
      << which;
  // v1 without a limit reports 9223372036854771712
  std::ofstream(root / "v1/memory.limit_in_bytes") << "9223372036854771712\n";
  EXPECT_EQ(app::cgroup_available_bytes("4:memory:/\n", "", (root / "v1").string(), nullptr), 0);
  fs::remove_all(root);
}
