#include "app/run_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <algorithm>
#include <cstdint>
#include <sstream>

#include "app/checkpoint.hpp"
#include "app/command_guard.hpp"
#include "app/progress.hpp"
#include "app/work_estimate.hpp"
#include "io/input_limits.hpp"
#include "io/model_reader.hpp"
#include "io/result_writer.hpp"
#include "io/safe_file.hpp"
#include "potential/sampled_potential.hpp"
#include "solve/distributed.hpp"
#include "solve/dynamic_solver.hpp"
#include "solve/static_solver.hpp"
#include "solve/stop.hpp"

namespace sectio::app {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string vec(const Eigen::Vector3d& v) {
  return "(" + fmt("%.6g", v.x()) + ", " + fmt("%.6g", v.y()) + ", " + fmt("%.6g", v.z()) + ")";
}

// A sink that drops everything (for --quiet).
struct NullBuffer : std::streambuf {
  int overflow(int c) override { return c; }
};

// ---- restart: app/checkpoint.hpp (restart blocks, checkpoints, reading them back) ----

// DataSet lines of an existing .pvd, to keep the earlier steps' entries on restart.
std::vector<std::string> pvd_entries(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) {
    if (l.find("<DataSet ") != std::string::npos) lines.push_back(l);
  }
  return lines;
}

// Rewrites the writer's .pvd with the entries of the run that was restarted in front.
void merge_pvd(const std::string& path, const std::vector<std::string>& earlier) {
  if (earlier.empty()) return;
  std::vector<std::string> now = pvd_entries(path);
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& l : earlier) {
    if (std::find(now.begin(), now.end(), l) == now.end()) pvd << l << "\n";
  }
  for (const auto& l : now) pvd << l << "\n";
  pvd << "  </Collection>\n</VTKFile>\n";
  io::write_file_atomically(path, pvd.str());
}

}  // namespace

std::string model_fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string model_fingerprint(const std::string& text, const model::ModelDefinition& def) {
  std::string all = text;
  for (const model::InteractionDefinition& i : def.interactions) {
    if (i.ssip.kind == potential::SsipDefinition::Kind::Table) {
      std::ifstream in(i.ssip.table_file, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      all += "\n--table " + i.ssip.table_file + "\n" + bytes.str();
    }
    for (const potential::PotentialTerm& t : i.ssip.potential.terms()) {
      const auto* sampled = dynamic_cast<const potential::SampledPotential*>(t.custom.get());
      if (!sampled) continue;
      all += "\n--samples " + std::to_string(sampled->size()) + "\n";
      all.append(reinterpret_cast<const char*>(sampled->x().data()), sizeof(double) * sampled->size());
      all.append(reinterpret_cast<const char*>(sampled->phi().data()), sizeof(double) * sampled->size());
    }
  }
  return model_fingerprint(all);  // the text's own fingerprint when it reads no data
}

OutputClaim claim_output_folder(const model::ModelDefinition& def, const std::string& model_file,
                                const std::string& dir, const std::string& command) {
  OutputClaim claim;
  // An output never replaces an input (the model file or a table file it reads).
  std::vector<std::string> inputs{model_file};
  for (const model::InteractionDefinition& i : def.interactions)
    if (i.ssip.kind == potential::SsipDefinition::Kind::Table) inputs.push_back(i.ssip.table_file);
  if (const auto [in, o] = io::input_overwritten_by_run(dir, inputs); !in.empty()) {
    claim.status = kBadInput;
    claim.error = "input " + in + " is the output " + o + " of this run (--out " + dir +
                  "): the results would replace it; choose another --out";
    return claim;
  }
  // One run per output folder, refused before any solve.
  try {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
      throw std::runtime_error("cannot create output directory '" + dir + "': " + ec.message());
    claim.lock = std::make_unique<io::OutputLock>(dir, command);
  } catch (const std::exception& e) {
    claim.status = kOutputFailed;
    claim.error = e.what();
  }
  return claim;
}

RunOutcome run_model_definition(const model::ModelDefinition& def, const std::string& out_dir,
                                std::ostream& log, std::ostream* progress_out,
                                const RunControl& control) {
  RunOutcome outcome;
  std::unique_ptr<model::BeamModel> fe;
  std::unique_ptr<dynamics::DynamicModel> dyn;
  solve::DynamicSolverOptions dynamic_options;
  solve::StaticSolverOptions solver_options;
  std::optional<SavedRun> saved;
  std::vector<std::string> earlier_pvd;
  solve::clear_stop();
  try {
    // Before anything is allocated: a model that cannot fit fails now, with an estimate.
    if (const std::string m = memory_problem(def); !m.empty()) throw std::runtime_error(m);
    fe = std::make_unique<model::BeamModel>(def);
    if (const solve::mpi::World& w = solve::mpi::world(); w.size > 1) {
      // mpirun -np P: static load stepping only (solve/distributed.hpp).
      if (def.dynamics)
        throw std::runtime_error("dynamics cannot run distributed yet: run it without mpirun");
      if (control.restart)
        throw std::runtime_error("--restart cannot run distributed yet: run it without mpirun");
      fe->set_partition(w.rank, w.size);
    }
    solver_options = solve::StaticSolverOptions::from(def, *fe);
    solver_options.stop_after_steps = control.stop_after_steps;
    solver_options.validate();
    if (def.dynamics) {
      dyn = std::make_unique<dynamics::DynamicModel>(*fe, def);
      dynamic_options = solve::DynamicSolverOptions::from(def, *fe);
      dynamic_options.stop_after_steps = control.stop_after_steps;
      dynamic_options.validate();
    }
    if (control.restart) {
      if (out_dir.empty()) throw std::runtime_error("--restart needs the output directory");
      saved = read_saved_run(out_dir, control.model_hash);
      if (bool(saved->dynamics) != bool(def.dynamics))
        throw std::runtime_error("cannot restart from " + saved->source + ": it was written by a " +
                                 (saved->dynamics ? "dynamic" : "static") + " run, the model is " +
                                 (def.dynamics ? "dynamic" : "static"));
      const std::size_t nodes =
          saved->dynamics ? saved->dynamics->state.x.size() : saved->statics->state.x.size();
      if (static_cast<int>(nodes) != fe->num_nodes())
        throw std::runtime_error("cannot restart from " + saved->source + ": it holds " +
                                 std::to_string(nodes) + " nodes, the model has " +
                                 std::to_string(fe->num_nodes()));
      earlier_pvd = pvd_entries(out_dir + "/sectio.pvd");
    }
  } catch (const std::exception& e) {
    outcome.status = kBadInput;
    outcome.error = describe_exception(e, "", "building the model");  // bad_alloc: out of memory
    return outcome;
  }
  std::unique_ptr<io::VtuSeriesWriter> vtu;
  std::unique_ptr<Checkpointer> checkpoint;
  if (!out_dir.empty()) {
    try {
      std::filesystem::create_directories(out_dir);
      // A restart point after every converged step (and the files of an earlier run gone).
      const std::vector<model::StepRecord>* history =
          !saved ? nullptr : saved->dynamics ? &saved->dynamics->steps : &saved->statics->history;
      checkpoint = std::make_unique<Checkpointer>(out_dir, control.model_hash, history);
      if (def.output.vtu) {
        vtu = std::make_unique<io::VtuSeriesWriter>(out_dir, "sectio");
        vtu->set_write_surface(def.output.surface);
        vtu->set_format(def.output.vtu_format);
      }
    } catch (const std::exception& e) {
      outcome.status = kOutputFailed;
      outcome.error = "cannot write into the output directory '" + out_dir + "': " + e.what();
      return outcome;
    }
  }
  Progress progress(progress_out);
  const int every = std::max(1, def.output.every);
  int last_written = -1;
  std::string write_error;
  // The first output error stops the solve (solve/stop.hpp): the steps after it could not
  // be kept anyway. result.json is still written if it can be.
  auto output_failed = [&](const std::exception& e) {
    if (!write_error.empty()) return;
    write_error = describe_exception(e, "-", "writing the results");  // bad_alloc: out of memory
    solve::request_stop("stopped: writing the results failed (" + write_error + ")");
  };
  // Phases and arc length: the load factor is not monotone over the run, so the .pvd
  // timestep is the step number and the progress counts the phases.
  const bool by_step = !def.phases.empty() ||
                       def.solver.method == model::SolverDefinition::Method::ArcLength;
  const int num_phases = std::max<int>(1, int(def.phases.size()));
  auto phase_index = [&](const std::string& name) {
    for (int k = 0; k < int(def.phases.size()); ++k)
      if (def.phases[k].name == name) return k;
    return 0;
  };
  auto on_step = [&](const model::StepRecord& rec, const model::NodalState& state, double lf) {
    if (control.keep_states) {
      StepState kept{rec.step, fe->snapshot(state, 1)};
      for (model::BeamSnapshot& b : kept.beams) {  // nodes only (memory)
        b.elements = {};
        b.gauss = {};
        b.gauss_element = {};
        b.curve = {};
        b.curve_triads = {};
      }
      outcome.states.push_back(std::move(kept));
    }
    // Dynamic runs: progress and the series go by time (the .pvd timestep is t).
    double progress_value = rec.dynamics ? rec.dynamics->time / def.dynamics->end_time : lf;
    if (rec.dynamics) lf = rec.dynamics->time;
    if (by_step && !rec.dynamics) {
      progress_value = (phase_index(rec.phase) + std::clamp(lf, 0.0, 1.0)) / num_phases;
      lf = rec.step;
    }
    progress.step(rec, progress_value);
    if (!write_error.empty()) return;
    try {
      if (checkpoint) checkpoint->step(rec);
    } catch (const std::exception& e) {
      output_failed(e);
      return;
    }
    if (!vtu) return;
    const bool last = progress_value >= 1.0 - 1e-12;
    if (rec.step % every != 0 && !last) return;
    try {
      // Interaction output of this state for the VTU parts (one assembly without tangent).
      std::vector<model::InteractionRecord> interactions;
      std::vector<model::CouplingRecord> couplings;
      if (rec.interaction_records) {
        vtu->write_step(rec.step, lf, fe->snapshot(state, def.output.subdivisions),
                        *rec.interaction_records, *rec.coupling_records);
      } else {
        if (fe->has_interactions()) fe->interaction_output(state, interactions, couplings);
        vtu->write_step(rec.step, lf, fe->snapshot(state, def.output.subdivisions), interactions,
                        couplings);
      }
      merge_pvd(vtu->pvd_path(), earlier_pvd);
      last_written = rec.step;
    } catch (const std::exception& e) {
      output_failed(e);
    }
  };
  auto save = [&](const auto& point) {
    if (!checkpoint || !write_error.empty()) return;
    try {
      checkpoint->save(point);
    } catch (const std::exception& e) {
      output_failed(e);
    }
  };
  const solve::CheckpointObserver on_static_checkpoint = save;
  const solve::DynamicCheckpointObserver on_dynamic_checkpoint = save;
  solve::StaticSolution sol;
  nlohmann::json restart;
  try {
    if (dyn) {
      solve::DynamicSolution d =
          solve::solve_dynamic(*fe, *dyn, dynamic_options, log, on_step,
                               saved ? &*saved->dynamics : nullptr, on_dynamic_checkpoint);
      d.next.state = d.state;
      restart = restart_block(d.next, control.model_hash);
      sol.result = std::move(d.result);
      sol.state = std::move(d.state);
      sol.load_factor = dynamic_options.load_factor(d.time);
      sol.step_size = 0;
    } else {
      sol = solve::solve_static(*fe, solver_options, log, on_step,
                                saved ? &*saved->statics : nullptr, on_static_checkpoint);
      sol.next.state = sol.state;
      restart = restart_block(sol.next, control.model_hash);
      sol.next.state = {};
    }
  } catch (const std::invalid_argument& e) {  // a restart point the solver refuses
    outcome.status = kBadInput;
    std::string why = e.what();
    if (why.rfind("restart: ", 0) == 0) why.erase(0, 9);
    outcome.error = saved ? "cannot restart from " + saved->source + ": " + why : why;
    return outcome;
  }
  progress.finish();
  outcome.result = std::move(sol.result);
  outcome.result.title = def.title;
  outcome.result.final_state = fe->snapshot(sol.state, def.output.subdivisions);
  outcome.state = std::move(sol.state);
  outcome.load_factor = sol.load_factor;
  if (!out_dir.empty()) {
    try {
      // The last converged step is always in the series, also after a failure.
      if (vtu && write_error.empty() && !outcome.result.steps.empty() &&
          last_written != outcome.result.steps.back().step) {
        const auto& back = outcome.result.steps.back();
        vtu->write_step(back.step,
                        back.dynamics ? back.dynamics->time
                        : by_step     ? double(back.step)
                                      : outcome.load_factor,
                        outcome.result.final_state, outcome.result.interactions,
                        outcome.result.couplings);
        merge_pvd(vtu->pvd_path(), earlier_pvd);
      }
    } catch (const std::exception& e) {
      output_failed(e);
    }
    try {
      // result.json also after an output error (the series may be what failed).
      nlohmann::json result = io::result_to_json(outcome.result);
      result["restart"] = restart;
      io::write_file_atomically(out_dir + "/result.json", result.dump(1) + "\n");
      if (def.dynamics)
        io::write_file_atomically(out_dir + "/history.csv", io::history_csv(outcome.result));
      if (checkpoint) checkpoint->finish();
      if (vtu && write_error.empty()) outcome.pvd_path = vtu->pvd_path();
    } catch (const std::exception& e) {
      if (write_error.empty()) write_error = describe_exception(e, "-", "writing the results");
    }
    if (!write_error.empty()) {
      outcome.status = kOutputFailed;
      outcome.error = "writing results to '" + out_dir + "': " + write_error;
      return outcome;
    }
  }
  if (outcome.result.status == "interrupted") {
    outcome.status = kInterrupted;
    outcome.error = outcome.result.message;
  } else if (outcome.result.status != "converged") {
    outcome.status = kNewtonFailed;
    outcome.error = outcome.result.message;
  }
  return outcome;
}

int run_model(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  model::ModelDefinition def;
  RunControl control;
  control.restart = options.restart;
  control.stop_after_steps = options.stop_after_steps;
  try {
    def = io::read_model_file(options.model_file, options.overrides);
    {
      // The model is the file and its overrides: --restart with other --set values is
      // another model.
      std::ifstream in(options.model_file, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      for (const std::string& o : options.overrides) text << "\n--set " << o;
      control.model_hash = model_fingerprint(text.str(), def);
    }
    if (const std::string m = memory_problem(def); !m.empty()) throw std::runtime_error(m);
    // Cross-references and stiffness are checked by building the model once here, so that
    // bad input never creates the output directory.
    model::BeamModel check(def);
    solve::StaticSolverOptions::from(def, check).validate();
    if (def.dynamics) {
      dynamics::DynamicModel dyn_check(check, def);
      solve::DynamicSolverOptions::from(def, check).validate();
    }
  } catch (const std::exception& e) {  // bad_alloc etc.: "FILE: out of memory while ..."
    err << "error: " << describe_exception(e, options.model_file, "reading and checking the model")
        << "\n";
    return kBadInput;
  }
  std::string dir = options.out_dir;
  if (dir.empty()) {
    dir = "results/" + std::filesystem::path(options.model_file).stem().string();
  }
  NullBuffer null_buffer;
  std::ostream null_stream(&null_buffer);
  // One run per output folder, refused before any solve; held until the results are written.
  // Rank 0 alone writes, so it alone claims the folder; a refusal ends every rank.
  const solve::mpi::World& world = solve::mpi::world();
  OutputClaim claim;
  if (world.rank == 0)
    claim = claim_output_folder(def, options.model_file, dir, "sectio run " + options.model_file);
  const bool bad_input = solve::mpi::any(claim.status == kBadInput);
  if (const std::string refused = solve::mpi::first_message(claim.error); !refused.empty()) {
    if (world.rank == 0) err << "error: " << refused << "\n";
    return bad_input ? kBadInput : kOutputFailed;
  }
  // A distributed run: every rank solves the same steps; rank 0 alone logs and writes.
  if (world.rank != 0) {
    RunControl quiet_control = control;
    return run_model_definition(def, "", null_stream, nullptr, quiet_control).status;
  }
  // --quiet: nothing on standard output; errors still go to standard error.
  std::ostream& shown = options.quiet ? null_stream : out;
  std::ostream& log = shown;
  shown << "sectio run: " << io::one_line(def.title.empty() ? options.model_file : def.title) << "\n";
  std::string size;  // for the message of an exception (app/command_guard.hpp)
  {
    const Activity building(options.model_file, "building the model");
    const model::BeamModel info(def);
    size = std::to_string(info.elements().size()) + " elements, " +
           std::to_string(info.num_dofs()) + " dofs";
    shown << "  " << info.beams().size() << " beam(s), " << info.elements().size()
        << " elements, " << info.num_nodes() << " nodes, " << info.num_dofs() << " dofs\n";
    if (world.size > 1)
      shown << "  distributed: " << world.size << " MPI ranks, each assembles a block of beams; "
          << "PETSc solves\n";
  }
  // Progress: a bar on a terminal, plain lines otherwise.
  // SIGINT/SIGTERM end the run after its last converged step, written (exit 5).
  const solve::StopOnSignals stop_on_signals;
  const Activity solving(options.model_file, "solving the model (" + size + ")");
  const RunOutcome o = run_model_definition(def, dir, log, options.quiet ? nullptr : &out, control);
  if (o.status == kBadInput || o.status == kOutputFailed) {
    err << "error: " << o.error << "\n";
    return o.status;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int iterations = 0;
  for (const auto& s : o.result.steps) iterations += s.iterations;
  shown << "summary\n"
      << "  status        " << o.result.status << ": " << o.result.message << "\n"
      << "  load factor   " << fmt("%.6g", o.load_factor) << " in " << o.result.steps.size()
      << " steps, " << iterations << " Newton iterations\n";
  if (!o.result.steps.empty()) {
    shown << "  energy        " << fmt("%.10g", o.result.steps.back().energy) << "\n";
  }
  for (const model::BeamSnapshot& b : o.result.final_state) {
    const Eigen::Vector3d tip = b.x.back();
    shown << "  beam " << b.name << ": end at " << vec(tip) << ", displacement "
        << vec(tip - b.X.back()) << "\n";
  }
  for (const model::Reaction& r : o.result.reactions) {
    shown << "  reaction at " << r.beam << " node " << r.node << ": force " << vec(r.force)
        << ", moment " << vec(r.moment) << "\n";
  }
  shown << "  results       " << dir << "/result.json";
  // Only files that exist: a run that failed before its first step wrote no series.
  if (std::error_code ec; !o.pvd_path.empty() && std::filesystem::exists(o.pvd_path, ec))
    shown << ", " << o.pvd_path;
  shown << "\n  wall time     " << fmt("%.3f", seconds) << " s\n";
  if (o.status != kConverged) err << "error: " << o.error << "\n";
  return o.status;
}

}  // namespace sectio::app
