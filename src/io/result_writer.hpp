#pragma once
// Result writers: result.json (run history and final state) and a ParaView series
// (.pvd + .vtu per step). Every file is written with io::write_file_atomically
// (io/safe_file.hpp: a unique temporary in the same folder, every write checked, synced,
// renamed over the name), so an interrupted run never leaves a half-written file behind.
// Layouts are documented in docs/results.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/safe_file.hpp"
#include "model/model_definition.hpp"
#include "model/run_result.hpp"

namespace sectio::io {

// The JSON document written by write_result_json.
nlohmann::json result_to_json(const model::RunResult& result);
void write_result_json(const std::string& path, const model::RunResult& result);
// history.csv of a dynamic run: one row per step (time, step, energies, momenta, tracked
// displacements), header line first.
std::string history_csv(const model::RunResult& result);
// One entry of result.json's "steps" (also a line of the checkpoint's steps.jsonl).
nlohmann::json step_to_json(const model::StepRecord& step);
// One entry of result.json's "steps" read back (restart). Keys added later (reactions,
// interactions, couplings) are optional. Throws nlohmann::json / std::runtime_error.
model::StepRecord step_from_json(const nlohmann::json& step);

// ParaView series in `output_dir` (created if missing). Each write_step writes three
// VTK XML UnstructuredGrid files (zlib-compressed appended binary unless set_format says
// otherwise; docs/results.md, "Encoding"), registered in `<basename>.pvd` as parts of the
// same time step (timestep = load factor):
//   part 0  <basename>_curve_<step>.vtu  smooth centerline, one polyline per element
//   part 1  <basename>_nodes_<step>.vtu  nodes as vertex cells, with triads
//   part 2  <basename>_gauss_<step>.vtu  Gauss points as vertex cells, F, M, Gamma, Omega
// and, for a model with interactions and/or couplings (non-empty record lists), the next
// parts
//   part 3  <basename>_interaction_<step>.vtu  integration points of all interactions as
//           vertices: energy_density, force, moment (per unit length, on the section),
//           beam, interaction
//   part 3/4 <basename>_couplings_<step>.vtu  one line a -> b per coupling, cell data
//           force, moment (on section b), gap_R, gap_Psi, energy, coupling, lagrange
// and then rewrites the .pvd atomically, so that it is valid after every step.
// The curve carries the section's semi-axes (half_width2, half_width3, section_axis2/3 =
// half widths times g2/g3) and marks g2 as its Normals, so ParaView's Ribbon / Tube filters
// follow the section orientation. If the semi-axes are known (> 0), write_step also writes
// <basename>_surface_<step>.vtu (a file series outside the .pvd): the section outline swept
// along the curve as quads, with point data g2_side = cos(angle from g2) showing twist.
class VtuSeriesWriter {
 public:
  explicit VtuSeriesWriter(std::string output_dir, std::string basename = "sectio");
  // Whether write_step also writes the section surface file (default: false).
  void set_write_surface(bool on) { write_surface_ = on; }
  // Encoding of the .vtu files written from now on (default: zlib).
  void set_format(model::OutputDefinition::VtuFormat f) { format_ = f; }
  // zlib level of the zlib format (1..9, default 1; bench/vtu_write compares levels).
  void set_zlib_level(int level) { zlib_level_ = level; }

  void write_step(int step, double load_factor, const std::vector<model::BeamSnapshot>& beams,
                  const std::vector<model::InteractionRecord>& interactions = {},
                  const std::vector<model::CouplingRecord>& couplings = {});

  std::string pvd_path() const;
  // Files of the most recent step: curve, nodes, gauss[, interaction][, couplings]
  // (empty before the first step).
  const std::vector<std::string>& last_files() const { return last_files_; }
  // Section surface file of the most recent step (empty if none was written).
  const std::string& last_surface_file() const { return last_surface_file_; }

 private:
  bool write_surface_ = false;
  model::OutputDefinition::VtuFormat format_ = model::OutputDefinition::VtuFormat::Zlib;
  int zlib_level_ = 1;
  struct Entry {
    double timestep;
    int part;
    std::string file;  // relative to output_dir
    std::string name;
  };
  std::string dir_, base_;
  std::vector<Entry> entries_;
  std::vector<std::string> last_files_;
  std::string last_surface_file_;
};

}  // namespace sectio::io
