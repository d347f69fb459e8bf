// Hardening, issue 20.3: no exception escapes a command of `sectio` (app/command_guard.hpp:
// one located line, exit 2 or 4, never std::terminate), and table files are checked (a
// regular file of bounded size, an overflow-checked grid, finite entries) with the message
// at the section or model file's `ssip.file` line.
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ios>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "app/command_guard.hpp"
#include "child_process.hpp"
#include "potential/tabulated_law.hpp"

using namespace sectio;
namespace fs = std::filesystem;

namespace {

// One folder per test and process: ctest runs the tests of this file in parallel, and they
// write files of the same names (s.yaml, m.yaml).
fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("sectio_hardening_uncaught_" + std::to_string(::getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

// A well-formed table file text of a 4 x 4 x 4 x 4 grid (256 node values); `values` replaces
// the list of values if given.
std::string table_text(const std::string& n = "[4, 4, 4, 4]", const std::string& values = "") {
  std::string v = "[";
  for (int i = 0; i < 256; ++i) v += (i ? ", " : "") + std::to_string(-1.0 / (1 + i));
  v += "]";
  return "{\"format\": \"sectio-ssip-table-1\", \"lo\": [0.0, 0.0, 0.0, -1.0], "
         "\"hi\": [1.5, 3.14159, 3.14159, 1.0], \"n\": " + n + ", \"power\": 6.0, \"values\": " +
         (values.empty() ? v : values) + "}\n";
}

struct Result {
  int status = -1;
  std::string err;
};

// Runs the sectio executable in `dir`; stderr captured.
Result run_sectio(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" SECTIO_BINARY "' " + args +
                          " > /dev/null 2> '" + err.string() + "'";
  const int raw = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  std::ifstream in(err);
  std::ostringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

// `sectio section` of a section file whose ssip is a table file `table` (line 6).
Result section_with_table(const std::string& table) {
  const fs::path d = temp_dir();
  write(d / "s.yaml",
        "section1: {shape: circle, radius: 0.5}\n"
        "section2: {shape: circle, radius: 0.4}\n"
        "law: {type: power, k: -1.0, m: 6}\n"
        "R21: [0.3, 1.6, 0.5]\n"
        "resolution: 4\n"
        "ssip: {type: table, file: " + table + "}\n");
  return run_sectio(d, "section s.yaml");
}

void expect_one_located_line(const Result& r, const std::string& prefix, const std::string& what) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
}

}  // namespace

// ---- the wrapper: every exception type, one line, exit 2 or 4 ---------------------------

TEST(CommandGuard, BadAllocIsOutOfMemoryWithTheActivityAndExit2) {
  std::ostringstream err;
  const int status = app::run_guarded(err, [] {
    const app::Activity doing("m.yaml", "solving the model (40000 elements)");
    throw std::bad_alloc();
    return 0;
  });
  EXPECT_EQ(status, 2);
  EXPECT_EQ(err.str().rfind("error: m.yaml: out of memory while solving the model (40000 elements)", 0),
            0u)
      << err.str();
  EXPECT_EQ(err.str().find('\n'), err.str().size() - 1);
}

TEST(CommandGuard, InnermostActivityNamesTheFailureAndOutputGivesExit4) {
  std::ostringstream err;
  const int status = app::run_guarded(err, [] {
    const app::Activity outer("m.yaml", "running the model");
    {  // an exception handled inside an activity leaves no trace
      try {
        const app::Activity inner("x.json", "reading x");
        throw std::runtime_error("handled");
      } catch (const std::exception&) {
      }
    }
    const app::Activity writing("out/net.yaml", "writing the model", app::Activity::Kind::Output);
    throw std::ios_base::failure("basic_filebuf::xsputn error writing the file");
    return 0;
  });
  EXPECT_EQ(status, 4);
  EXPECT_EQ(err.str().rfind("error: out/net.yaml: read/write error while writing the model: "
                            "basic_filebuf::xsputn error writing the file",
                            0),
            0u)
      << err.str();
  EXPECT_EQ(err.str().find('\n'), err.str().size() - 1);
}

TEST(CommandGuard, FilesystemLengthJsonYamlUnknown) {
  struct Case {
    std::function<void()> thrower;
    std::string fragment;
    int status;
  };
  const std::vector<Case> cases = {
      {[] {
         throw fs::filesystem_error("cannot create directories", fs::path("/proc/x"),
                                    std::make_error_code(std::errc::permission_denied));
       },
       "error: a.yaml: file system error while doing it '/proc/x': Permission denied", 2},
      {[] { std::string().reserve(std::string().max_size() + 1); },
       "error: a.yaml: a size too large to allocate while doing it (std::length_error:", 2},
      {[] { (void)nlohmann::json::parse("{"); },
       "error: a.yaml: invalid JSON while doing it: [json.exception.parse_error.101]", 2},
      {[] { (void)YAML::Load("a: [1, 2"); }, "error: a.yaml:1:", 2},
      {[] { throw std::runtime_error("a message of its own"); },
       "error: a.yaml: a message of its own (while doing it)", 2},
      {[] { throw 42; },
       "error: a.yaml: an unknown exception (not a std::exception) while doing it; this is a bug",
       2},
  };
  for (const Case& c : cases) {
    std::ostringstream err;
    const int status = app::run_guarded(err, [&] {
      const app::Activity doing("a.yaml", "doing it");
      c.thrower();
      return 0;
    });
    EXPECT_EQ(status, c.status) << err.str();
    EXPECT_EQ(err.str().rfind(c.fragment, 0), 0u) << err.str();
    EXPECT_EQ(err.str().find('\n'), err.str().size() - 1) << err.str();
  }
}

// ---- table files: located, exit 2, never an abort ------------------------------------------

TEST(TableFile, FolderDeviceMissing) {
  fs::create_directories(temp_dir() / "a_folder");
  // a folder: std::ios_failure from the stream before (abort)
  expect_one_located_line(section_with_table("a_folder"), "s.yaml:6: ssip.file: table file ",
                          "is a folder, not a table file");
  // a device: read as JSON before (1 byte of /dev/zero refused as JSON, a FIFO would hang)
  expect_one_located_line(section_with_table("/dev/zero"), "s.yaml:6: ssip.file: table file ",
                          "is not a regular file");
  expect_one_located_line(section_with_table("no_such_table.json"),
                          "s.yaml:6: ssip.file: table file ", "does not exist");
}

TEST(TableFile, OverflowingHugeZeroAndNegativeGrids) {
  const fs::path d = temp_dir();
  // 65536^4 = 2^64 wraps to 0 in size_t (an empty values list matched it before: abort)
  write(d / "ovf.json", table_text("[65536, 65536, 65536, 65536]", "[]"));
  expect_one_located_line(section_with_table("ovf.json"), "s.yaml:6: ssip.file: table file ",
                          "grid sizes n = [65536, 65536, 65536, 65536]: more than 2097152 nodes");
  write(d / "big.json", table_text("[256, 128, 128, 4]", "[]"));
  expect_one_located_line(section_with_table("big.json"), "s.yaml:6: ssip.file: table file ",
                          "more than 2097152 nodes");
  write(d / "zero.json", table_text("[4, 0, 4, 4]"));
  expect_one_located_line(section_with_table("zero.json"), "s.yaml:6: ssip.file: table file ",
                          "grid size n[1] = 0: expected an integer >= 4");
  write(d / "neg.json", table_text("[4, 4, -4, 4]"));
  expect_one_located_line(section_with_table("neg.json"), "s.yaml:6: ssip.file: table file ",
                          "grid size n[2] = -4");
  // 2^32 + 4 was converted to int 4 before
  write(d / "wrap.json", table_text("[4294967300, 4, 4, 4]"));
  expect_one_located_line(section_with_table("wrap.json"), "s.yaml:6: ssip.file: table file ",
                          "grid size n[0] = 4294967300");
}

TEST(TableFile, TruncatedNullTrailingGarbage) {
  const fs::path d = temp_dir();
  const std::string good = table_text();
  write(d / "good.json", good);
  EXPECT_NO_THROW(potential::TabulatedLaw::load((d / "good.json").string()));
  write(d / "half.json", good.substr(0, good.size() / 2));
  expect_one_located_line(section_with_table("half.json"), "s.yaml:6: ssip.file: table file ",
                          "not a valid JSON table (truncated or corrupt file?)");
  std::string v = "[1";
  for (int i = 1; i < 256; ++i) v += i == 100 ? ", null" : ", 1";
  v += "]";
  write(d / "null.json", table_text("[4, 4, 4, 4]", v));  // NaN is written as null by JSON
  expect_one_located_line(section_with_table("null.json"), "s.yaml:6: ssip.file: table file ",
                          "values[100] is null, expected a finite number");
  write(d / "inf.json", table_text("[4, 4, 4, 4]", "[1e999" + v.substr(2)));
  expect_one_located_line(section_with_table("inf.json"), "s.yaml:6: ssip.file: table file ",
                          "number overflow parsing '1e999'");
  write(d / "short.json", table_text("[4, 4, 4, 4]", "[1, 2, 3]"));
  expect_one_located_line(section_with_table("short.json"), "s.yaml:6: ssip.file: table file ",
                          "3 values, the grid n = [4,4,4,4] has 256 nodes");
  write(d / "trail.json", good + "garbage");
  expect_one_located_line(section_with_table("trail.json"), "s.yaml:6: ssip.file: table file ",
                          "expected end of input");
}

TEST(TableFile, ModelFileNamesSsipFile) {
  const fs::path d = temp_dir();
  fs::create_directories(d / "a_folder");
  write(d / "m.yaml",
        "beams:\n"
        "  - name: A\n"
        "    geometry: {type: line, start: [-0.5, 0, -0.15], end: [0.5, 0, -0.15]}\n"
        "    elements: 2\n"
        "    section: {shape: circle, radius: 0.07}\n"
        "    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}\n"
        "  - name: B\n"
        "    geometry: {type: line, start: [0, -0.5, 0.15], end: [0, 0.5, 0.15]}\n"
        "    elements: 2\n"
        "    section: {shape: circle, radius: 0.07}\n"
        "    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}\n"
        "supports:\n"
        "  - {beam: A, at: start, fix: all}\n"
        "  - {beam: B, at: start, fix: all}\n"
        "interactions:\n"
        "  - between: [A, B]\n"
        "    ssip: {type: table, file: a_folder}\n");
  const Result r = run_sectio(d, "run m.yaml --out m_out --quiet");
  expect_one_located_line(r, "error: m.yaml:17:", "interactions[0].ssip.file: table file ");
  EXPECT_NE(r.err.find("is a folder, not a table file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "m_out"));
}

// Out of memory inside the factorization (issue 20.3): a 240,006-dof beam under RLIMIT_AS
// from 700 to 1000 MB ends with a message (exit 2: out of memory; exit 3: Newton gives up on
// this ill-conditioned model; exit 4: out of memory while writing), never a signal. Eigen's
// SparseLU, the default before session 8, segfaulted at 800 MB (docs/hardening.md); the
// default is UMFPACK now. Not under AddressSanitizer: its shadow memory needs terabytes of
// address space, so RLIMIT_AS cannot be tested there.
#if defined(__SANITIZE_ADDRESS__)
#define SECTIO_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SECTIO_UNDER_ASAN 1
#endif
#endif
TEST(OutOfMemory, FactorizationUnderUlimitVEndsWithAMessageNotASignal) {
#ifdef SECTIO_UNDER_ASAN
  GTEST_SKIP() << "RLIMIT_AS cannot be set under AddressSanitizer";
#else
  const fs::path d = temp_dir();
  write(d / "mid.yaml",
        "beams:\n"
        "  - name: cantilever\n"
        "    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0], e2: [0, 1, 0]}\n"
        "    elements: 40000\n"
        "    order: 1\n"
        "    stiffness: {EA: 1.0e7, GA2: 1.0e7, GA3: 1.0e7, GIT: 1.0, EI2: 1.0, EI3: 1.0}\n"
        "supports:\n"
        "  - {beam: cantilever, at: start, fix: all}\n"
        "loads:\n"
        "  - {type: nodal, beam: cantilever, at: end, force: [0, -10, 0]}\n"
        "solver: {load_steps: 1, max_cutbacks: 2}\n");
  ::setenv("OMP_NUM_THREADS", "2", 1);
  for (const rlim_t mb : {700, 800, 900, 1000}) {
    test::ChildOptions o;
    o.stderr_file = (d / "stderr.txt").string();
    o.address_space = mb << 20;
    const int code = test::run_child(
        {SECTIO_BINARY, "run", (d / "mid.yaml").string(), "--out", (d / "out").string(), "-q"}, o);
    std::ifstream in(d / "stderr.txt");
    std::ostringstream err;
    err << in.rdbuf();
    EXPECT_TRUE(code == 2 || code == 3 || code == 4) << mb << " MB: exit " << code << "\n"
                                                     << err.str();
    EXPECT_NE(err.str().find("error: "), std::string::npos) << mb << " MB: " << err.str();
    fs::remove_all(d / "out");
  }
#endif
}
