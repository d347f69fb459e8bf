#pragma once
// Restart points of `sectio run` (issue 20.1, 20.5): written after every converged step, so
// that a run killed at any moment (kill -9, a crash, a power-off of the job) loses at most
// the step in progress, and read back by --restart.
//
// In the output folder, while a run goes on:
//   checkpoint.json          the restart block of the last converged step (atomic rename;
//                            checkpoint.previous.json the one before, while it is replaced)
//   checkpoint_steps.jsonl   one step record per line, appended after each step
// At the end of a run (converged, failed, interrupted) result.json carries the same restart
// block and the checkpoint files are removed. --restart reads checkpoint.json when it is
// there (the run before was killed), else result.json; docs/model-file.md, "Restart".
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/run_result.hpp"
#include "solve/dynamic_solver.hpp"
#include "solve/stepping.hpp"

namespace sectio::app {

inline constexpr const char* kCheckpointName = "checkpoint.json";
// The checkpoint before it, kept while the next one is renamed into place (see save_block).
inline constexpr const char* kPreviousCheckpointName = "checkpoint.previous.json";
inline constexpr const char* kCheckpointStepsName = "checkpoint_steps.jsonl";

// The "restart" block of result.json and checkpoint.json: the state at full precision
// (JSON numbers round-trip doubles exactly), where the run stands, what orients the next
// step, the residual norm it converged to and the model file's fingerprint.
nlohmann::json restart_block(const solve::RestartPoint& p, const std::string& model_hash);
nlohmann::json restart_block(const solve::DynamicRestartPoint& p, const std::string& model_hash);

// A saved point of a run, with its step history: exactly one of the two is set.
struct SavedRun {
  std::optional<solve::RestartPoint> statics;
  std::optional<solve::DynamicRestartPoint> dynamics;
  std::string source;  // the file it was read from
};

// Reads OUT/checkpoint.json (with the first `records` lines of checkpoint_steps.jsonl) or,
// without a checkpoint, OUT/result.json. Refuses (std::runtime_error naming the file) a
// missing or unreadable file, a block without model_hash or with another model's, and
// inconsistent step numbers. The physical checks (equilibrium of the saved state, the
// inertia history) are the solvers' (solve_static, solve_dynamic).
SavedRun read_saved_run(const std::string& out_dir, const std::string& model_hash);

// Writes the checkpoint of a run into `out_dir`. A fresh run (history == nullptr) removes
// the files an earlier run into the folder left (result.json, history.csv, checkpoint
// files); a restart rewrites the steps file with `history`. Every method throws
// io::OutputError (or std::runtime_error) when a file cannot be written.
class Checkpointer {
 public:
  Checkpointer(std::string out_dir, std::string model_hash,
               const std::vector<model::StepRecord>* history);
  ~Checkpointer();
  Checkpointer(const Checkpointer&) = delete;
  Checkpointer& operator=(const Checkpointer&) = delete;

  // A converged step's record (a line of the steps file).
  void step(const model::StepRecord& rec);
  // The restart point after that step (checkpoint.json, replaced atomically).
  void save(const solve::RestartPoint& p);
  void save(const solve::DynamicRestartPoint& p);
  // The run's result.json is written: the checkpoint files go.
  void finish();

 private:
  void save_block(nlohmann::json block);
  std::string dir_, hash_;
  int steps_fd_ = -1;
  long records_ = 0;  // lines in the steps file
};

}  // namespace sectio::app
