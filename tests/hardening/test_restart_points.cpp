// Hardening, no lost results (issue 20.1, 20.5): a restart point after every converged
// step, so that `kill -9` at any moment loses at most the step in progress and --restart
// then ends bit for bit where an uninterrupted run ends (static load stepping, arc length,
// generalized-alpha dynamics); SIGINT and SIGTERM finish the write and exit 5; the first
// output error stops the solve and result.json is still written (exit 4); a restart block
// without the model's fingerprint, or whose state is not the equilibrium (or the inertia
// history) it claims, is refused (exit 2). The `sectio` executable is run as a child
// process (SECTIO_BINARY), as a user or a batch system would run and kill it.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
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

#include "child_process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A cantilever rolled up by an end moment in many small load steps (a run of about a
// second, so that a kill lands in the middle of it).
std::string rollup_model(int steps, const std::string& extra_solver = "", int every = 7) {
  return "title: rollup\n"
         "beams:\n"
         "  - name: b\n"
         "    geometry: {type: line, start: [0, 0, 0], end: [10, 0, 0], e2: [0, 1, 0]}\n"
         "    elements: 10\n"
         "    order: 2\n"
         "    section: {shape: circle, radius: 0.1}\n"
         "    material: {youngs_modulus: 2.1e5, poisson_ratio: 0.3, shear_factor: 0.9}\n"
         "supports:\n  - {beam: b, at: start, fix: all}\n"
         "loads:\n  - {type: nodal, beam: b, at: end, moment: [0, 0, 10.363084621]}\n"
         "solver:\n  load_steps: " +
         std::to_string(steps) +
         "\n  max_iterations: 20\n  residual_tolerance: 1.0e-10\n"
         "  increment_tolerance: 1.0e-12\n" +
         extra_solver + "output: {vtu: true, every: " + std::to_string(every) + "}\n";
}

// The 3D flying spaghetti (examples/flying_spaghetti) over a shorter time.
std::string spaghetti_model(double end_time) {
  std::ostringstream m;
  m << "title: spaghetti\n"
       "beams:\n"
       "  - name: s\n"
       "    geometry: {type: line, start: [6, 0, 0], end: [0, 0, 8], e2: [0, 1, 0]}\n"
       "    elements: 10\n"
       "    order: 2\n"
       "    stiffness: {EA: 1.0e4, GA2: 1.0e4, GA3: 1.0e4, GIT: 500, EI2: 500, EI3: 500}\n"
       "    mass: {per_length: 1, inertia: [20, 10, 10]}\n"
       "loads:\n  - {type: nodal, beam: s, at: start, force: [20, 0, 0], moment: [0, 200, 100]}\n"
       "dynamics:\n  integrator: generalized_alpha\n  end_time: "
    << end_time
    << "\n  time_step: 0.05\n  rho_inf: 1.0\n  load_curve: [[0, 0], [2.5, 1], [5, 0]]\n"
       "solver: {max_iterations: 30, residual_tolerance: 1.0e-10}\n"
       "output: {vtu: true, every: 10, track: [{beam: s, at: end}]}\n";
  return m.str();
}

class RestartPoints : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sectio_restart_points_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_model(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }

  // Starts `sectio args...` with stdout and stderr into files; returns the pid.
  pid_t start(const std::vector<std::string>& args, const std::string& tag) {
    std::vector<std::string> argv{SECTIO_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    sectio::test::ChildOptions o;
    o.stdout_file = (dir_ / (tag + ".out")).string();
    o.stderr_file = (dir_ / (tag + ".err")).string();
    return sectio::test::start_child(argv, o);
  }
  // Waits for the child; its exit status, or 128 + signal.
  static int finish(pid_t pid) { return sectio::test::wait_child(pid); }
  int run(const std::vector<std::string>& args, const std::string& tag = "run") {
    return finish(start(args, tag));
  }
  std::string text(const std::string& tag) const {
    std::ifstream in(dir_ / tag);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // The step records of the checkpoint of run `o` (0 while none is written).
  static long records(const std::string& o) {
    std::ifstream in(fs::path(o) / "checkpoint.json");
    if (!in) return 0;
    try {
      return json::parse(in).at("records").get<long>();
    } catch (...) {
      return 0;  // (never half-written: it is renamed into place; but be safe)
    }
  }
  // Polls until the checkpoint of `o` counts at least `n` records (or 60 s pass).
  static bool wait_for_records(const std::string& o, long n) {
    const auto t0 = std::chrono::steady_clock::now();
    while (records(o) < n) {
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(60)) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
    return true;
  }
  // result.json without wall-clock times.
  static json comparable(const std::string& o) {
    std::ifstream in(fs::path(o) / "result.json");
    json j = json::parse(in);
    for (auto& s : j["steps"]) s.erase("seconds");
    return j;
  }
  static void expect_same_run(const std::string& a, const std::string& b) {
    const json x = comparable(a), y = comparable(b);
    for (const char* key : {"status", "steps", "final_state", "reactions", "restart"})
      EXPECT_EQ(x[key], y[key]) << key << " differs between " << a << " and " << b;
    EXPECT_EQ(x["steps"].size(), y["steps"].size());
  }
  static void expect_no_leftovers(const std::string& o) {
    for (const auto& e : fs::directory_iterator(o)) {
      const std::string n = e.path().filename().string();
      EXPECT_FALSE(n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0) << n << " left in " << o;
      EXPECT_NE(n, "checkpoint.json") << "checkpoint left in " << o << " after a finished run";
      EXPECT_NE(n, "checkpoint_steps.jsonl") << "checkpoint steps left in " << o;
      EXPECT_NE(n, "checkpoint.previous.json") << "checkpoint left in " << o;
    }
  }

  // Kills a run with `signal` once `n` steps are on disk, then restarts it to its end and
  // compares with the uninterrupted run in `full`. Returns the killed run's exit status.
  int kill_and_restart(const std::string& model, const std::string& full, const std::string& name,
                       long n, int signal) {
    const std::string o = out(name);
    const pid_t pid = start({"run", model, "--out", o, "--quiet"}, name);
    EXPECT_TRUE(wait_for_records(o, n)) << "no checkpoint with " << n << " steps in " << o;
    ::kill(pid, signal);
    const int code = finish(pid);
    const long saved = records(o);
    if (code == 128 + SIGKILL) {
      EXPECT_GE(saved, n);
      EXPECT_FALSE(fs::exists(fs::path(o) / "result.json"))
          << "the killed run cannot have finished (the test would be vacuous)";
    }
    EXPECT_EQ(run({"run", model, "--out", o, "--quiet", "--restart"}, name + "_restart"), 0)
        << text(name + "_restart.err");
    expect_same_run(full, o);
    expect_no_leftovers(o);
    return code;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(RestartPoints, KillNineInLoadSteppingLosesAtMostTheStepInProgress) {
  const std::string model = write_model("rollup.yaml", rollup_model(150));
  const std::string full = out("full");
  ASSERT_EQ(run({"run", model, "--out", full, "--quiet"}), 0) << text("run.err");
  // Early, mid-run and late kills land at different points of a step (assembly, solve,
  // output, checkpoint write).
  for (long n : {3L, 41L, 97L})
    EXPECT_EQ(kill_and_restart(model, full, "kill" + std::to_string(n), n, SIGKILL), 128 + SIGKILL);
}

TEST_F(RestartPoints, KilledBetweenTheCheckpointsRenamesRestartsFromThePreviousOne) {
  // The checkpoint moves aside to checkpoint.previous.json before the next one takes its
  // name: a kill between the two renames leaves only the previous one, one step behind.
  const std::string model = write_model("rollup.yaml", rollup_model(150));
  const std::string full = out("full"), o = out("o");
  ASSERT_EQ(run({"run", model, "--out", full, "--quiet"}), 0) << text("run.err");
  const pid_t pid = start({"run", model, "--out", o, "--quiet"}, "o");
  ASSERT_TRUE(wait_for_records(o, 30));
  ::kill(pid, SIGKILL);
  ASSERT_EQ(finish(pid), 128 + SIGKILL);
  fs::remove(fs::path(o) / "checkpoint.previous.json");
  fs::rename(fs::path(o) / "checkpoint.json", fs::path(o) / "checkpoint.previous.json");
  EXPECT_EQ(run({"run", model, "--out", o, "--quiet", "--restart"}, "restart"), 0)
      << text("restart.err");
  expect_same_run(full, o);
  expect_no_leftovers(o);
}

TEST_F(RestartPoints, KillNineInArcLengthRestartsBitForBit) {
  const std::string model = write_model(
      "arc.yaml", rollup_model(200, "  method: arc_length\n  arc_length: {max_steps: 2000}\n"));
  const std::string full = out("full");
  ASSERT_EQ(run({"run", model, "--out", full, "--quiet"}), 0) << text("run.err");
  ASSERT_GT(comparable(full)["steps"].size(), 20u);
  EXPECT_EQ(kill_and_restart(model, full, "kill", 12, SIGKILL), 128 + SIGKILL);
}

TEST_F(RestartPoints, KillNineInDynamicsRestartsBitForBit) {
  // Generalized-alpha: the inertia points' history and the time step are in the restart
  // point, so the restarted run repeats the uninterrupted one exactly.
  const std::string model = write_model("spaghetti.yaml", spaghetti_model(6));
  const std::string full = out("full");
  ASSERT_EQ(run({"run", model, "--out", full, "--quiet"}), 0) << text("run.err");
  EXPECT_EQ(kill_and_restart(model, full, "kill", 40, SIGKILL), 128 + SIGKILL);
  std::ifstream a(fs::path(full) / "history.csv"), b(out("kill") + "/history.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str()) << "history.csv differs after the restart";
}

TEST_F(RestartPoints, SigintAndSigtermFinishTheWriteAndExitFive) {
  const std::string model = write_model("rollup.yaml", rollup_model(150));
  const std::string full = out("full");
  ASSERT_EQ(run({"run", model, "--out", full, "--quiet"}), 0) << text("run.err");
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string name = sig == SIGINT ? "int" : "term";
    const std::string o = out(name);
    const pid_t pid = start({"run", model, "--out", o, "--quiet"}, name);
    ASSERT_TRUE(wait_for_records(o, 20));
    ::kill(pid, sig);
    EXPECT_EQ(finish(pid), 5) << text(name + ".err");
    const json r = comparable(o);
    EXPECT_EQ(r["status"], "interrupted");
    EXPECT_NE(r["message"].get<std::string>().find(sig == SIGINT ? "SIGINT" : "SIGTERM"),
              std::string::npos)
        << r["message"];
    EXPECT_GE(r["steps"].size(), 20u);
    EXPECT_EQ(r["restart"]["step"], r["steps"].back()["step"]);
    EXPECT_NE(text(name + ".err").find("interrupted by"), std::string::npos) << text(name + ".err");
    expect_no_leftovers(o);
    EXPECT_EQ(run({"run", model, "--out", o, "--quiet", "--restart"}, name + "_restart"), 0);
    expect_same_run(full, o);
  }
}

TEST_F(RestartPoints, FirstOutputErrorStopsTheSolveAndKeepsResultJson) {
  // The .pvd path is a folder: the series cannot be written from step 1 on. The run stops
  // there (not after solving all 300 steps) and still writes result.json.
  const std::string model = write_model("rollup.yaml", rollup_model(300, "", 1));
  const std::string o = out("o");
  fs::create_directories(fs::path(o) / "sectio.pvd");
  EXPECT_EQ(run({"run", model, "--out", o, "--quiet"}), 4);
  const std::string err = text("run.err");
  EXPECT_NE(err.find("sectio.pvd"), std::string::npos) << err;
  const json r = comparable(o);
  EXPECT_EQ(r["status"], "interrupted");
  EXPECT_EQ(r["steps"].size(), 1u) << "the solve went on after the output error";
  EXPECT_NE(r["message"].get<std::string>().find("writing the results failed"), std::string::npos);
  EXPECT_EQ(r["restart"]["step"], 1);
}

TEST_F(RestartPoints, FreshRunNeverContinuesAnEarlierRunsCheckpoint) {
  // A checkpoint left by a killed run is removed by the next run without --restart, so that
  // a later --restart cannot mix the two.
  const std::string model = write_model("rollup.yaml", rollup_model(300));
  const std::string o = out("o");
  const pid_t pid = start({"run", model, "--out", o, "--quiet"}, "first");
  ASSERT_TRUE(wait_for_records(o, 10));
  ::kill(pid, SIGKILL);
  finish(pid);
  const std::string short_model = write_model("short.yaml", rollup_model(4));
  ASSERT_EQ(run({"run", short_model, "--out", o, "--quiet"}), 0);
  expect_no_leftovers(o);
  ASSERT_EQ(run({"run", short_model, "--out", out("clean"), "--quiet"}), 0);
  expect_same_run(out("clean"), o);
  // And a --restart after it continues nothing of the killed run: it is already finished
  // (the reactions are then those of the saved state's residual without the tangent: equal
  // to round-off, not bit for bit).
  ASSERT_EQ(run({"run", short_model, "--out", o, "--quiet", "--restart"}), 0);
  const json a = comparable(out("clean")), b = comparable(o);
  for (const char* key : {"status", "steps", "final_state", "restart"}) EXPECT_EQ(a[key], b[key]) << key;
}

class RestartTrust : public RestartPoints {
 protected:
  // A static run stopped after step 4 of 10, and its result.json.
  void stopped_static() {
    model_ = write_model("rollup.yaml", rollup_model(10));
    o_ = out("o");
    ASSERT_EQ(run({"run", model_, "--out", o_, "--quiet", "--stop-after-steps", "4"}), 5);
  }
  json result() const {
    std::ifstream in(fs::path(o_) / "result.json");
    return json::parse(in);
  }
  void save(const json& j) const { std::ofstream(fs::path(o_) / "result.json") << j.dump(1); }
  // --restart must fail as bad input (exit 2) with `fragment` in the message.
  void expect_refused(const std::string& fragment) {
    EXPECT_EQ(run({"run", model_, "--out", o_, "--quiet", "--restart"}, "restart"), 2);
    const std::string err = text("restart.err");
    EXPECT_NE(err.find(fragment), std::string::npos) << err;
    EXPECT_NE(err.find("result.json"), std::string::npos) << "the message names the file: " << err;
  }
  std::string model_, o_;
};

TEST_F(RestartTrust, ModelHashIsRequired) {
  stopped_static();
  json j = result();
  j["restart"].erase("model_hash");
  save(j);
  expect_refused("no model_hash");
}

TEST_F(RestartTrust, HandEditedLoadFactorIsRefused) {
  // The state of load factor 0.4 with load_factor: 1.0 was reported "converged" at a wrong
  // position: its residual at load factor 1 is far from the one it converged to.
  stopped_static();
  json j = result();
  j["restart"]["load_factor"] = 1.0;
  save(j);
  expect_refused("not in equilibrium");
}

TEST_F(RestartTrust, HandEditedPositionIsRefused) {
  stopped_static();
  json j = result();
  j["restart"]["nodes"][5][1] = j["restart"]["nodes"][5][1].get<double>() + 1e-3;
  save(j);
  expect_refused("not in equilibrium");
}

TEST_F(RestartTrust, UnchangedRestartIsAccepted) {
  // (The checks above must not refuse a true restart point.)
  stopped_static();
  save(result());  // re-serialized: the same numbers
  EXPECT_EQ(run({"run", model_, "--out", o_, "--quiet", "--restart"}, "restart"), 0)
      << text("restart.err");
}

TEST_F(RestartTrust, DynamicRestartChecksTheInertiaHistory) {
  model_ = write_model("spaghetti.yaml", spaghetti_model(1));
  o_ = out("o");
  ASSERT_EQ(run({"run", model_, "--out", o_, "--quiet", "--stop-after-steps", "6"}), 5);
  const json saved = result();
  ASSERT_TRUE(saved["restart"].contains("dynamics"));
  json j = saved;
  j["restart"]["nodes"][3][0] = j["restart"]["nodes"][3][0].get<double>() + 1e-4;
  save(j);
  expect_refused("history does not belong");
  j = saved;
  j["restart"]["dynamics"]["time"] = 0.9;
  save(j);
  expect_refused("time");
  save(saved);
  EXPECT_EQ(run({"run", model_, "--out", o_, "--quiet", "--restart"}, "restart"), 0)
      << text("restart.err");
  EXPECT_EQ(result()["steps"].size(), 21u);  // step 0 and 20 steps of 0.05
}
