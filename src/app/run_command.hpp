#pragma once
// `sectio run MODEL [--out DIR]`: read, validate, build, solve, write results.
// The pipeline is a library function (run_model_definition) so that the Python bindings
// and tests drive exactly what the command line drives.
#include <iosfwd>
#include <string>
#include <vector>

#include "io/safe_file.hpp"
#include "model/beam_model.hpp"
#include "model/model_definition.hpp"
#include "model/run_result.hpp"

namespace sectio::app {

struct RunOptions {
  std::string model_file;
  std::string out_dir;  // default: ./results/<model file stem>
  bool quiet = false;   // no per-iteration log on the terminal
  bool restart = false;      // continue from out_dir/result.json's last converged step
  int stop_after_steps = 0;  // simulated interruption after converged step N (0 = off)
  std::vector<std::string> overrides;  // --set KEY=VALUE (io::read_model_file)
};

// Exit status of a run: 0 converged, 2 bad input (nothing written), 3 Newton failed (the
// converged steps are written), 4 output could not be written.
// 5 stopped by --stop-after-steps (the converged steps are written, --restart continues).
enum ExitStatus {
  kConverged = 0,
  kBadInput = 2,
  kNewtonFailed = 3,
  kOutputFailed = 4,
  kInterrupted = 5
};

// Restart and interruption control of run_model_definition.
struct RunControl {
  bool restart = false;      // continue from out_dir/result.json (its "restart" block)
  int stop_after_steps = 0;  // stop after converged step N (0 = off)
  std::string model_hash;    // fingerprint of the model file text, checked on restart
  bool keep_states = false;  // RunOutcome::states (Python's Model.run(keep_states=True))
};

// The nodal state of one converged step (RunControl::keep_states): per beam in model order,
// BeamSnapshot's X, x and R only (no Gauss points, no curve: memory).
struct StepState {
  int step = 0;
  std::vector<model::BeamSnapshot> beams;
};

struct RunOutcome {
  int status = kConverged;
  std::string error;          // message for status != 0
  model::RunResult result;    // history, final state (snapshots), reactions
  model::NodalState state;    // last converged nodal state
  double load_factor = 0;
  std::string pvd_path;       // empty if no VTU was written
  std::vector<StepState> states;  // per converged step solved by this call, if keep_states
};

// FNV-1a fingerprint of a model file's text: the `model_hash` of restart blocks, checked by
// --restart (and by Python's Model.run(restart=True)).
std::string model_fingerprint(const std::string& text);
// The fingerprint of a run's inputs: the model text and the data it refers to (the bytes of
// SSIP table files, the samples of spline potentials read from CSV files), so that a
// --restart after one of those files changed is refused like one after an edited model.
std::string model_fingerprint(const std::string& text, const model::ModelDefinition& def);

// An output folder claimed for one run, as `sectio run` claims it (issue 20.2): refused with
// kBadInput if one of the run's inputs (the model file, table files) is one of its outputs,
// with kOutputFailed if the folder cannot be created or another run holds its lock. The lock
// is held as long as the claim lives.
struct OutputClaim {
  int status = kConverged;
  std::string error;
  std::unique_ptr<io::OutputLock> lock;
};
OutputClaim claim_output_folder(const model::ModelDefinition& def, const std::string& model_file,
                                const std::string& dir, const std::string& command);

// Builds and solves a validated model definition. If out_dir is non-empty, writes
// result.json and (if def.output.vtu) the ParaView series there. `log` receives the Newton
// log; `progress` (may be null) receives one progress line per converged step.
RunOutcome run_model_definition(const model::ModelDefinition& def, const std::string& out_dir,
                                std::ostream& log, std::ostream* progress,
                                const RunControl& control = {});

// The command: reads options.model_file, runs, prints the log and a summary to `out`,
// errors to `err`. Returns the exit status.
int run_model(const RunOptions& options, std::ostream& out, std::ostream& err);

}  // namespace sectio::app
