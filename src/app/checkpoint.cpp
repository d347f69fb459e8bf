#include "app/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/result_writer.hpp"
#include "io/safe_file.hpp"

namespace sectio::app {
namespace {

using nlohmann::json;

json nodes_json(const model::NodalState& s) {
  json nodes = json::array();
  for (std::size_t a = 0; a < s.x.size(); ++a) {
    const Eigen::Vector3d& x = s.x[a];
    const Eigen::Quaterniond& q = s.q[a];
    nodes.push_back({x.x(), x.y(), x.z(), q.w(), q.x(), q.y(), q.z()});
  }
  return nodes;
}

std::vector<double> values(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd vector_of(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

// The nodes and multipliers of a restart block; finite values and unit quaternions only.
model::NodalState state_of(const json& r) {
  model::NodalState s;
  for (const auto& n : r.at("nodes")) {
    if (!n.is_array() || n.size() != 7)
      throw std::runtime_error("a node needs [x, y, z, qw, qx, qy, qz]");
    double v[7];
    for (int k = 0; k < 7; ++k) {
      v[k] = n[std::size_t(k)].get<double>();
      if (!std::isfinite(v[k])) throw std::runtime_error("a node holds a non-finite value");
    }
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1) > 1e-9)
      throw std::runtime_error("node " + std::to_string(s.x.size()) +
                               ": the quaternion is not a unit quaternion");
    s.x.emplace_back(v[0], v[1], v[2]);
    s.q.push_back(q);
  }
  if (r.contains("multipliers")) s.lambda = vector_of(r.at("multipliers").get<std::vector<double>>());
  if (!s.lambda.allFinite()) throw std::runtime_error("a multiplier is not finite");
  return s;
}

// The predictor's last converged increment (issue 16.4): the state before it and its size.
json previous_json(const model::NodalState& previous, double size) {
  return {{"step_size", size},
          {"nodes", nodes_json(previous)},
          {"multipliers", values(previous.lambda)}};
}

void read_previous(const json& r, model::NodalState& previous, double& size,
                   const char* key = "previous") {
  if (!r.contains(key)) return;
  previous = state_of(r.at(key));
  size = r.at(key).at("step_size").get<double>();
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot restart: " + path + " cannot be read");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot restart: " + path + " is not valid JSON: " + e.what());
  }
}

void remove_if_there(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::remove(p, ec);
  if (ec) throw io::OutputError(p.string(), "cannot remove it (" + ec.message() + ")");
}

// Writes all of `text` to the descriptor (appending), every write checked.
void write_all(int fd, const std::string& text, const std::string& path) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw io::OutputError(path, std::string("cannot append a step (") + std::strerror(errno) + ")");
    p += n;
    left -= std::size_t(n);
  }
}

}  // namespace

json restart_block(const solve::RestartPoint& p, const std::string& model_hash) {
  json r = {{"version", 1},
            {"step", p.step},
            {"load_factor", p.load_factor},
            {"step_size", p.step_size},
            {"model_hash", model_hash},
            {"nodes", nodes_json(p.state)},
            {"multipliers", values(p.state.lambda)}};
  if (p.residual_norm >= 0) r["residual_norm"] = p.residual_norm;
  // The predictor's last converged increment (issue 16.4): the state before it.
  if (p.previous_size > 0) r["previous"] = previous_json(p.previous, p.previous_size);
  // The one before it (the quadratic extrapolation of load stepping).
  if (p.older_size > 0) r["older"] = previous_json(p.older, p.older_size);
  // Phases and arc length: where the run is, and what orients the next predictor.
  if (p.phase > 0) r["phase"] = p.phase;
  if (p.arc0 > 0) {
    r["arc0"] = p.arc0;
    r["direction"] = values(p.direction);
    r["direction_load"] = p.direction_load;
    r["control_sign"] = p.control_sign;
  }
  return r;
}

json restart_block(const solve::DynamicRestartPoint& p, const std::string& model_hash) {
  json r = {{"version", 1},
             {"step", p.step},
             {"step_size", p.step_size},
             {"model_hash", model_hash},
             {"nodes", nodes_json(p.state)},
             {"multipliers", values(p.state.lambda)},
             {"dynamics",
              {{"time", p.time},
               {"external_work", p.external_work},
               {"history", p.history},
               {"generator", p.generator}}}};
  if (p.previous_size > 0) r["previous"] = previous_json(p.previous, p.previous_size);
  return r;
}

SavedRun read_saved_run(const std::string& out_dir, const std::string& model_hash) {
  namespace fs = std::filesystem;
  SavedRun saved;
  std::error_code ec;
  std::string checkpoint = (fs::path(out_dir) / kCheckpointName).string();
  if (!fs::exists(checkpoint, ec))  // (killed between the two renames of save_block)
    checkpoint = (fs::path(out_dir) / kPreviousCheckpointName).string();
  const std::string result = (fs::path(out_dir) / "result.json").string();
  const bool from_checkpoint = fs::exists(checkpoint, ec);
  saved.source = from_checkpoint ? checkpoint : result;
  if (!from_checkpoint && !fs::exists(result, ec))
    throw std::runtime_error("cannot restart: " + result +
                             " does not exist (run without --restart first)");
  const json j = read_json(saved.source);
  if (!j.is_object() || !j.contains("restart") || !j["restart"].is_object())
    throw std::runtime_error("cannot restart: " + saved.source + " has no \"restart\" block");
  try {
    const json& r = j.at("restart");
    if (!r.contains("model_hash") || !r["model_hash"].is_string() ||
        r["model_hash"].get<std::string>().empty())
      throw std::runtime_error("the restart block has no model_hash, so it cannot be checked "
                               "against the model file; run again without --restart");
    if (r["model_hash"].get<std::string>() != model_hash)
      throw std::runtime_error("the model (its file, the --set values, or a table or spline file "
                               "it reads) changed since the run that wrote it");
    std::vector<model::StepRecord> steps;
    if (from_checkpoint) {
      // The first `records` lines: a step appended after the last checkpoint is redone.
      const long records = j.at("records").get<long>();
      const std::string steps_path = (fs::path(out_dir) / kCheckpointStepsName).string();
      std::ifstream in(steps_path);
      std::string line;
      for (long k = 0; k < records; ++k) {
        if (!std::getline(in, line))
          throw std::runtime_error(steps_path + " holds " + std::to_string(k) + " of the " +
                                   std::to_string(records) + " step records");
        steps.push_back(io::step_from_json(json::parse(line)));
      }
    } else {
      for (const auto& s : j.at("steps")) steps.push_back(io::step_from_json(s));
    }
    const int step = r.at("step").get<int>();
    if (!steps.empty() && steps.back().step != step)
      throw std::runtime_error("the step history ends at step " +
                               std::to_string(steps.back().step) + ", the restart block at " +
                               std::to_string(step));
    // A dynamic block must be at the time its last step ended (a hand edit of one of them
    // is refused; static blocks are checked by the equilibrium of their state instead).
    if (r.contains("dynamics") && !steps.empty() && steps.back().dynamics) {
      const double time = r.at("dynamics").at("time").get<double>();
      if (time != steps.back().dynamics->time)
        throw std::runtime_error("the restart block's time (" + std::to_string(time) +
                                 ") is not that of its last step (" +
                                 std::to_string(steps.back().dynamics->time) + ")");
    }
    if (r.contains("dynamics")) {
      solve::DynamicRestartPoint p;
      const json& d = r.at("dynamics");
      p.state = state_of(r);
      p.step = step;
      p.step_size = r.at("step_size").get<double>();
      p.time = d.at("time").get<double>();
      p.external_work = d.at("external_work").get<double>();
      p.history = d.at("history").get<std::vector<double>>();
      p.generator = d.at("generator").get<std::string>();
      read_previous(r, p.previous, p.previous_size);
      p.steps = std::move(steps);
      saved.dynamics = std::move(p);
    } else {
      solve::RestartPoint p;
      p.state = state_of(r);
      p.step = step;
      p.load_factor = r.at("load_factor").get<double>();
      p.step_size = r.at("step_size").get<double>();
      p.residual_norm = r.value("residual_norm", -1.0);
      p.phase = r.value("phase", 0);
      read_previous(r, p.previous, p.previous_size);
      read_previous(r, p.older, p.older_size, "older");
      if (r.contains("arc0")) {
        p.arc0 = r.at("arc0").get<double>();
        p.direction = vector_of(r.at("direction").get<std::vector<double>>());
        p.direction_load = r.at("direction_load").get<double>();
        p.control_sign = r.at("control_sign").get<double>();
      }
      p.history = std::move(steps);
      saved.statics = std::move(p);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot restart from " + saved.source + ": " + e.what());
  }
  return saved;
}

Checkpointer::Checkpointer(std::string out_dir, std::string model_hash,
                           const std::vector<model::StepRecord>* history)
    : dir_(std::move(out_dir)), hash_(std::move(model_hash)) {
  namespace fs = std::filesystem;
  const fs::path dir(dir_);
  const std::string steps_path = (dir / kCheckpointStepsName).string();
  // Temporaries of a run that was killed while writing (.<name>.<pid>.<random>.tmp, see
  // io::write_file_atomically): the folder is locked by this run, so none is in use.
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::string name = entry.path().filename().string();
    if (name.size() < 6 || name[0] != '.' || name.compare(name.size() - 4, 4, ".tmp") != 0)
      continue;
    name = name.substr(1, name.size() - 5);  // <name>.<pid>.<random>
    for (int k = 0; k < 2 && name.rfind('.') != std::string::npos; ++k)
      name.erase(name.rfind('.'));
    if (io::is_run_output_name(name)) remove_if_there(entry.path());
  }
  if (!history) {
    // A fresh run: nothing of an earlier run into this folder may pass for this one's, so
    // its files go: result.json, the checkpoints, history.csv, the ParaView series (a run of
    // 10 steps after one of 20 left sectio_curve_00011..20.vtu beside the new .pvd) and the
    // PNG files (and render_*.json ranges) `sectio plot` wrote into plots/. Files of other
    // names stay.
    remove_if_there(dir / ".checkpoint.next.tmp");
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name != io::kOutputLockName && io::is_run_output_name(name) &&
          !entry.is_directory())
        remove_if_there(entry.path());
    }
    std::error_code ec;
    if (const fs::path plots = dir / "plots"; fs::is_directory(fs::symlink_status(plots, ec))) {
      // (and the numbers of each plot: NAME.csv beside NAME.png, plots.json)
      const auto plotted = [&](const fs::path& p) {
        const fs::path png = fs::path(p).replace_extension(".png");
        return (p.extension() == ".csv" && fs::is_regular_file(png, ec)) ||
               p.filename() == "plots.json";
      };
      std::vector<fs::path> gone;  // (collected first: a CSV is known by its PNG)
      for (const auto& entry : fs::directory_iterator(plots))
        if (entry.is_regular_file() &&
            (entry.path().extension() == ".png" || plotted(entry.path()) ||
             (entry.path().extension() == ".json" &&
              entry.path().filename().string().rfind("render_", 0) == 0)))
          gone.push_back(entry.path());
      for (const fs::path& p : gone) remove_if_there(p);
      fs::remove(plots, ec);  // only if it is empty now
    }
  } else {
    std::string text;
    for (const model::StepRecord& r : *history) text += io::step_to_json(r).dump() + "\n";
    io::write_file_atomically(steps_path, text, false);
    records_ = long(history->size());
  }
  steps_fd_ = ::open(steps_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (steps_fd_ < 0)
    throw io::OutputError(steps_path, std::string("cannot open it (") + std::strerror(errno) + ")");
}

Checkpointer::~Checkpointer() {
  if (steps_fd_ >= 0) ::close(steps_fd_);
}

void Checkpointer::step(const model::StepRecord& rec) {
  // One write(2) per line: a process killed in between leaves whole lines, and the
  // checkpoint counts only the lines it was written after.
  write_all(steps_fd_, io::step_to_json(rec).dump() + "\n",
            (std::filesystem::path(dir_) / kCheckpointStepsName).string());
  ++records_;
}

void Checkpointer::save_block(json block) {
  const json j = {{"format", "sectio-checkpoint"},
                  {"version", 1},
                  {"records", records_},
                  {"restart", std::move(block)}};
  // Not synced: it survives a killed process, and an fsync per step would cost more than a
  // small model's step (300 steps 0.7 s -> 4.5 s on this machine's disk). Not renamed over
  // the last checkpoint either: ext4 (auto_da_alloc) flushes the data of a file renamed
  // over another, 0.5 ms per step on this disk; instead the last one moves aside to a free
  // name and the new one takes its free name (two renames without a flush, 0.05 ms). At
  // every moment one of the two holds a complete checkpoint.
  namespace fs = std::filesystem;
  const fs::path dir(dir_), now = dir / kCheckpointName, before = dir / kPreviousCheckpointName;
  const std::string tmp = (dir / ".checkpoint.next.tmp").string();
  remove_if_there(tmp);
  io::write_file_atomically(tmp, j.dump() + "\n", false);
  std::error_code ec;
  if (fs::exists(now, ec)) {
    remove_if_there(before);
    fs::rename(now, before, ec);
    if (ec) throw io::OutputError(before.string(), "cannot move the last checkpoint aside (" + ec.message() + ")");
  }
  fs::rename(tmp, now, ec);
  if (ec) throw io::OutputError(now.string(), "cannot rename the checkpoint into place (" + ec.message() + ")");
}

void Checkpointer::save(const solve::RestartPoint& p) { save_block(restart_block(p, hash_)); }

void Checkpointer::save(const solve::DynamicRestartPoint& p) {
  save_block(restart_block(p, hash_));
}

void Checkpointer::finish() {
  if (steps_fd_ >= 0) ::close(steps_fd_);
  steps_fd_ = -1;
  const std::filesystem::path dir(dir_);
  remove_if_there(dir / kCheckpointName);
  remove_if_there(dir / kPreviousCheckpointName);
  remove_if_there(dir / ".checkpoint.next.tmp");
  remove_if_there(dir / kCheckpointStepsName);
}

}  // namespace sectio::app
