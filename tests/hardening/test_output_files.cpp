// Hardening, output files (issue 20.2): every output goes through io::write_file_atomically
// (unique O_EXCL|O_NOFOLLOW temporary, every write checked, rename), an output folder is
// locked by one run at a time, and no output replaces an input. Full disks are simulated
// with RLIMIT_FSIZE in a child process (no root, no mount).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/generate_command.hpp"
#include "child_process.hpp"
#include "app/run_command.hpp"
#include "app/section_command.hpp"
#include "io/safe_file.hpp"

using namespace sectio;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("sectio_output_files_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

const char* const kVictim = "victim: must stay as it is\n";

// A cantilever with a tip load: 10 load steps, converges in ~30 Newton iterations.
std::string model_text(int elements = 4, int steps = 10, bool vtu = true) {
  return "beams:\n  - name: b\n    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}\n"
         "    elements: " +
         std::to_string(elements) +
         "\n    order: 2\n    stiffness: {EA: 100, GA2: 100, GA3: 100, GIT: 1, EI2: 1, EI3: 1}\n"
         "supports:\n  - {beam: b, at: start, fix: all}\n"
         "loads:\n  - {type: nodal, beam: b, at: end, force: [0, 1, 0]}\n"
         "solver: {load_steps: " +
         std::to_string(steps) + "}\noutput: {vtu: " + (vtu ? "true" : "false") + "}\n";
}

struct RunResult {
  int code;
  std::string out, err;
};

RunResult run(const fs::path& model, const fs::path& out_dir) {
  app::RunOptions o;
  o.model_file = model.string();
  o.out_dir = out_dir.string();
  o.quiet = true;
  std::ostringstream out, err;
  const int code = app::run_model(o, out, err);
  return {code, out.str(), err.str()};
}

// Files of a folder whose name contains ".tmp" (left-over temporaries).
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp") != std::string::npos && !fs::is_symlink(e.symlink_status())) t.push_back(n);
  }
  return t;
}

// Runs `args` (argv[0] = the sectio executable) in a child with RLIMIT_FSIZE = `limit`
// bytes (a disk that is full after `limit` bytes of one file); returns the exit status
// (128 + signal if it was killed) and the child's standard error in *err.
int exec_with_file_limit(std::vector<std::string> args, rlim_t limit, std::string* err,
                         const fs::path& cwd) {
  const fs::path err_file = cwd / "child_stderr.txt";
  test::ChildOptions o;
  o.stderr_file = err_file.string();
  o.cwd = cwd.string();
  o.file_size = limit;
  const int code = test::run_child(std::move(args), o);
  *err = read(err_file);
  fs::remove(err_file);
  return code;
}

}  // namespace

// ---- the safe-write routine ----------------------------------------------------------

TEST(SafeFile, ReplacesTheTargetAndLeavesNoTemporary) {
  const fs::path d = scratch("replace");
  const fs::path f = d / "a.txt";
  // Another writer's temporary at the old fixed name `a.txt.tmp` is not touched (the old
  // routine truncated it, wrote through it and renamed it away).
  write(d / "a.txt.tmp", "another writer's temporary\n");
  io::write_file_atomically(f.string(), "first\n");
  io::write_file_atomically(f.string(), "second\n");
  EXPECT_EQ(read(f), "second\n");
  EXPECT_EQ(fs::status(f).permissions() & fs::perms::owner_write, fs::perms::owner_write);
  EXPECT_EQ(read(d / "a.txt.tmp"), "another writer's temporary\n");
  EXPECT_EQ(temporaries(d), std::vector<std::string>{"a.txt.tmp"});
  // A folder that does not exist: the message names the target and the reason.
  try {
    io::write_file_atomically((d / "no" / "b.txt").string(), "x");
    ADD_FAILURE() << "no error";
  } catch (const io::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find((d / "no" / "b.txt").string()), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
}

TEST(SafeFile, FullDiskIsAnErrorNamingTheFileAndLeavesTheOldFile) {
  // RLIMIT_FSIZE in a child: write(2) fails with EFBIG (SIGXFSZ is ignored by the routine,
  // not fatal). The old content of the target stays, no temporary is left.
  const fs::path d = scratch("fulldisk");
  const fs::path f = d / "big.json";
  write(f, "old\n");
  int pipefd[2];
  ASSERT_EQ(::pipe(pipefd), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipefd[0]);
    const rlimit rl{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    std::string msg = "no error";
    try {
      io::write_file_atomically(f.string(), std::string(100000, 'x'));
    } catch (const io::OutputError& e) {
      msg = e.what();
    }
    if (::write(pipefd[1], msg.data(), msg.size()) < 0) _exit(3);
    _exit(0);
  }
  ::close(pipefd[1]);
  std::string msg;
  char buf[256];
  for (ssize_t n; (n = ::read(pipefd[0], buf, sizeof buf)) > 0;) msg.append(buf, std::size_t(n));
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed by signal " << WTERMSIG(status);
  EXPECT_NE(msg.find(f.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("File too large"), std::string::npos) << msg;
  EXPECT_EQ(read(f), "old\n");
  EXPECT_TRUE(temporaries(d).empty());
}

TEST(SafeFile, RefusesToReplaceAFifoOrAFolder) {
  // rename(2) would replace a FIFO (or a device: as root `--out /dev/full` replaced the
  // device node) by a regular file.
  const fs::path d = scratch("fifo");
  const fs::path fifo = d / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_THROW(io::write_file_atomically(fifo.string(), "x"), io::OutputError);
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::create_directories(d / "folder");
  try {
    io::write_file_atomically((d / "folder").string(), "x");
    ADD_FAILURE() << "no error";
  } catch (const io::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file (a folder)"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_directory(d / "folder"));
  EXPECT_TRUE(temporaries(d).empty());
}

// ---- symlinks planted at the names we write ----------------------------------------

TEST(OutputFiles, PlantedSymlinksAreNeverFollowed) {
  const fs::path d = scratch("symlinks");
  const fs::path victim = d / "victim.txt";
  write(victim, kVictim);
  const fs::path model = d / "m.yaml";
  write(model, model_text());
  const fs::path out = d / "out";
  fs::create_directories(out);
  // The old fixed temporary names, and the final name itself.
  for (const char* n : {"result.json.tmp", "sectio.pvd.tmp", "sectio_curve_00001.vtu.tmp"})
    fs::create_symlink(victim, out / n);
  fs::create_symlink(victim, out / "result.json");
  const RunResult r = run(model, out);
  ASSERT_EQ(r.code, app::kConverged) << r.err;
  EXPECT_EQ(read(victim), kVictim);
  // The link at the final name was replaced by the results, not followed.
  EXPECT_FALSE(fs::is_symlink(fs::symlink_status(out / "result.json")));
  EXPECT_EQ(nlohmann::json::parse(read(out / "result.json")).at("status"), "converged");
  EXPECT_TRUE(temporaries(out).empty());

  // generate's model file: the old temporary net.yaml.tmp planted.
  fs::create_symlink(victim, d / "net.yaml.tmp");
  app::GenerateOptions g;
  g.out = (d / "net.yaml").string();
  g.quiet = true;
  std::ostringstream gout, gerr;
  ASSERT_EQ(app::run_generate_network(g, gout, gerr), 0) << gerr.str();
  EXPECT_EQ(read(victim), kVictim);
  EXPECT_NE(read(d / "net.yaml").find("beams:"), std::string::npos);

  // A symlink at the lock file's name is refused (O_NOFOLLOW), not truncated.
  const fs::path out2 = d / "out2";
  fs::create_directories(out2);
  fs::create_symlink(victim, out2 / io::kOutputLockName);
  const RunResult l = run(model, out2);
  EXPECT_EQ(l.code, app::kOutputFailed);
  EXPECT_NE(l.err.find(".sectio.lock"), std::string::npos) << l.err;
  EXPECT_EQ(read(victim), kVictim);
  EXPECT_FALSE(fs::exists(out2 / "result.json"));
}

// ---- full disk ---------------------------------------------------------------------

TEST(OutputFiles, FullDiskExitsFourWithAMessageAndNoTruncatedFile) {
  const fs::path d = scratch("enospc");
  // sectio section --table: the table is ~230 kB, the "disk" holds 64 kB.
  write(d / "s.yaml",
        "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n"
        "law: {type: power, k: -1.0, m: 6}\nR21: [0.3, 1.6, 0.5]\nPsi21: [0.4, 0.2, -0.6]\n"
        "resolution: 1\n");
  std::string err;
  int code = exec_with_file_limit({SECTIO_BINARY, "section", "s.yaml", "--table", "t.json"},
                                  65536, &err, d);
  EXPECT_EQ(code, 4) << err;
  EXPECT_NE(err.find("cannot write t.json"), std::string::npos) << err;
  EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "t.json"));
  EXPECT_TRUE(temporaries(d).empty());

  // sectio run: result.json (~14 kB) does not fit into 8 kB.
  write(d / "m.yaml", model_text(4, 10, false));
  code = exec_with_file_limit({SECTIO_BINARY, "run", "m.yaml", "--out", "out", "--quiet"}, 8192,
                              &err, d);
  EXPECT_EQ(code, 4) << err;
  EXPECT_NE(err.find("out/result.json"), std::string::npos) << err;
  EXPECT_NE(err.find("File too large"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "out" / "result.json"));
  EXPECT_TRUE(temporaries(d / "out").empty());

  // sectio generate network --out: the model (~85 kB) into 16 kB.
  code = exec_with_file_limit(
      {SECTIO_BINARY, "generate", "network", "--out", "net.yaml", "--quiet"}, 16384, &err, d);
  EXPECT_EQ(code, 4) << err;
  EXPECT_NE(err.find("cannot write net.yaml"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "net.yaml"));
  EXPECT_TRUE(temporaries(d).empty());
}

TEST(OutputFiles, StandardOutputThatCannotBeWrittenIsExitFour) {
  // `sectio section f.yaml > /dev/full` and `sectio generate network > /dev/full`.
  struct Full : std::streambuf {
    int overflow(int) override { return traits_type::eof(); }
  } full;
  std::ostream out(&full);
  const fs::path d = scratch("stdout");
  write(d / "s.yaml",
        "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n"
        "law: {type: power, k: -1.0, m: 6}\nR21: [0, 2, 0]\nresolution: 2\n");
  std::ostringstream err;
  EXPECT_EQ(app::run_section_command((d / "s.yaml").string(), false, "", out, err), 4);
  EXPECT_NE(err.str().find("standard output"), std::string::npos) << err.str();
  app::GenerateOptions g;
  g.quiet = true;
  std::ostream out2(&full);
  std::ostringstream gerr;
  EXPECT_EQ(app::run_generate_network(g, out2, gerr), 4);
  EXPECT_NE(gerr.str().find("standard output"), std::string::npos) << gerr.str();
}

// ---- the output-folder lock ---------------------------------------------------------

TEST(OutputLock, ASecondRunIntoTheFolderIsRefusedAtOnceNamingTheFirst) {
  const fs::path d = scratch("lock");
  const fs::path model = d / "m.yaml";
  write(model, model_text());
  const fs::path out = d / "out";
  fs::create_directories(out);
  {
    const io::OutputLock held(out.string(), "sectio run first.yaml");
    const std::string record = read(out / ".sectio.lock");
    EXPECT_NE(record.find("pid " + std::to_string(::getpid())), std::string::npos) << record;
    EXPECT_NE(record.find("command sectio run first.yaml"), std::string::npos) << record;
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = run(model, out);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, app::kOutputFailed) << r.err;
    EXPECT_LT(s, 0.5);
    EXPECT_NE(r.err.find("in use by another run"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("pid " + std::to_string(::getpid())), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("started 20"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("sectio run first.yaml"), std::string::npos) << r.err;
    // Refused before any solve: nothing written.
    EXPECT_FALSE(fs::exists(out / "result.json"));
    EXPECT_FALSE(fs::exists(out / "sectio.pvd"));
    EXPECT_THROW(io::OutputLock(out.string(), "again"), io::OutputLocked);
  }
  // Released: the next run goes, and leaves the lock file (unlocked) behind.
  const RunResult r = run(model, out);
  EXPECT_EQ(r.code, app::kConverged) << r.err;
  EXPECT_TRUE(fs::is_regular_file(out / ".sectio.lock"));
  // --out naming a file: the folder cannot be made, exit 4 naming it.
  write(d / "a_file", "x");
  const RunResult f = run(model, d / "a_file");
  EXPECT_EQ(f.code, app::kOutputFailed);
  EXPECT_NE(f.err.find("cannot create output directory '" + (d / "a_file").string() + "'"),
            std::string::npos)
      << f.err;
  // Bad input is refused before the lock: no output folder is created.
  write(d / "bad.yaml", "beams: 3\n");
  const RunResult b = run(d / "bad.yaml", d / "never");
  EXPECT_EQ(b.code, app::kBadInput);
  EXPECT_FALSE(fs::exists(d / "never"));
}

TEST(OutputLock, TwoRunsAtTheSameTimeTheSecondIsRefusedTheFirstCompletes) {
  const fs::path d = scratch("concurrent");
  const fs::path model = d / "slow.yaml";
  write(model, model_text(24, 20, false));  // about 0.5 s
  const fs::path out = d / "out";
  const pid_t first = ::fork();
  if (first == 0) {
    const int null_fd = ::open("/dev/null", O_WRONLY);
    ::dup2(null_fd, 1);
    ::dup2(null_fd, 2);
    ::execl(SECTIO_BINARY, SECTIO_BINARY, "run", model.c_str(), "--out", out.c_str(), "--quiet",
            static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the first run holds the folder (its pid in the lock file).
  const std::string mark = "pid " + std::to_string(first) + "\n";
  bool locked = false;
  for (int i = 0; i < 500 && !locked; ++i) {
    locked = read(out / ".sectio.lock").find(mark) != std::string::npos;
    if (!locked) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(locked) << "the first run never took the lock";
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult second = run(model, out);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int status = 0;
  ::waitpid(first, &status, 0);
  EXPECT_EQ(second.code, app::kOutputFailed) << second.err;
  EXPECT_LT(s, 0.5);
  EXPECT_NE(second.err.find("pid " + std::to_string(first)), std::string::npos) << second.err;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const auto result = nlohmann::json::parse(read(out / "result.json"));
  EXPECT_EQ(result.at("status"), "converged");
  EXPECT_EQ(result.at("steps").size(), 20u);
}

// ---- no output replaces an input ------------------------------------------------------

TEST(OutputFiles, AnOutputThatWouldReplaceAnInputIsRefused) {
  const fs::path d = scratch("inputs");
  const fs::path out = d / "out";
  fs::create_directories(out);
  const std::string text = model_text();
  // The model file at each name the run writes, and a symlink to one of them.
  for (const char* name :
       {"result.json", "history.csv", "sectio.pvd", "sectio_curve_00001.vtu", "checkpoint.json"}) {
    const fs::path model = out / name;
    write(model, text);
    const RunResult r = run(model, out);
    EXPECT_EQ(r.code, app::kBadInput) << name << ": " << r.err;
    EXPECT_NE(r.err.find(model.string() + " is the output " + model.string()), std::string::npos)
        << r.err;
    EXPECT_EQ(read(model), text) << name;
    EXPECT_FALSE(fs::exists(out / ".sectio.lock")) << name << ": nothing is written";
    fs::remove(model);
  }
  write(out / "result.json", text);
  fs::create_symlink(out / "result.json", d / "link.yaml");
  const RunResult r = run(d / "link.yaml", out);
  EXPECT_EQ(r.code, app::kBadInput) << r.err;
  EXPECT_NE(r.err.find("link.yaml is the output " + (out / "result.json").string()),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read(out / "result.json"), text);
  // A model file in the folder under another name is fine.
  write(out / "model.yaml", text);
  EXPECT_EQ(run(out / "model.yaml", out).code, app::kConverged);

  // sectio section: --table onto the section file, and onto the table file it reads.
  const std::string section =
      "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n"
      "law: {type: power, k: -1.0, m: 6}\nR21: [0, 2, 0]\nresolution: 1\n";
  write(d / "s.yaml", section);
  std::ostringstream sout, serr;
  EXPECT_EQ(app::run_section_command((d / "s.yaml").string(), false, (d / "s.yaml").string(),
                                     sout, serr),
            2);
  EXPECT_NE(serr.str().find("--table " + (d / "s.yaml").string() + " is the section file"),
            std::string::npos)
      << serr.str();
  EXPECT_EQ(read(d / "s.yaml"), section);
  ASSERT_EQ(app::run_section_command((d / "s.yaml").string(), false, (d / "t.json").string(),
                                     sout, serr),
            0)
      << serr.str();
  const std::string table = read(d / "t.json");
  write(d / "st.yaml", section + "ssip: {type: table, file: t.json}\n");
  std::ostringstream terr;
  EXPECT_EQ(app::run_section_command((d / "st.yaml").string(), false, (d / "t.json").string(),
                                     sout, terr),
            2);
  EXPECT_NE(terr.str().find("is the table file"), std::string::npos) << terr.str();
  EXPECT_EQ(read(d / "t.json"), table);
}
