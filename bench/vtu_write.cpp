// Issue 19.4: size and write time of one VTU step per encoding (BENCHMARKS.md, "VTU
// encoding"). A plain driver, not Google Benchmark:
//
//   vtu_write MODEL.yaml [--repeats R] [--dir DIR] [--surface]
//
// Solves MODEL once without output, then writes its final state (beams, interactions and
// couplings, as the run's last step) R times per encoding through io::VtuSeriesWriter into
// DIR/<encoding>/ (default DIR: a fresh folder below the system's temporary folder), steps
// 1..R as a run writes them: encoding, the atomic write of every file (temporary, write,
// fsync, rename) and the rewritten .pvd. Encodings: ascii, raw, zlib at levels 1, 6, 9.
// Prints one JSON line per encoding: bytes of one step's .vtu files, the median, minimum and
// maximum wall-clock milliseconds of write_step, and the median CPU milliseconds of the
// writing thread (CLOCK_THREAD_CPUTIME_ID: encoding and system calls, not the wait for the
// disk; less disturbed by other processes on a loaded machine).
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/run_command.hpp"
#include "io/model_reader.hpp"
#include "io/result_writer.hpp"

namespace fs = std::filesystem;
using namespace sectio;

int main(int argc, char** argv) {
  std::string model_file, dir;
  int repeats = 10;
  bool surface = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--surface") {
      surface = true;
    } else if (model_file.empty() && a[0] != '-') {
      model_file = a;
    } else {
      std::cerr << "usage: vtu_write MODEL.yaml [--repeats R] [--dir DIR] [--surface]\n";
      return 2;
    }
  }
  if (model_file.empty()) {
    std::cerr << "usage: vtu_write MODEL.yaml [--repeats R] [--dir DIR] [--surface]\n";
    return 2;
  }
  if (dir.empty())
    dir = (fs::temp_directory_path() / ("sectio_vtu_write_" + std::to_string(::getpid()))).string();
  const model::ModelDefinition def = io::read_model_file(model_file);
  std::ostringstream log;
  const app::RunOutcome o = app::run_model_definition(def, "", log, nullptr);
  if (o.status != app::kConverged) {
    std::cerr << "vtu_write: the model did not solve: " << o.error << "\n";
    return 3;
  }
  const model::RunResult& r = o.result;

  using F = model::OutputDefinition::VtuFormat;
  struct Case {
    std::string name;
    F format;
    int level;
  };
  const std::vector<Case> cases = {{"ascii", F::Ascii, 0}, {"raw", F::Raw, 0},
                                   {"zlib1", F::Zlib, 1},  {"zlib6", F::Zlib, 6},
                                   {"zlib9", F::Zlib, 9}};
  for (const Case& c : cases) {
    const fs::path out = fs::path(dir) / c.name;
    fs::remove_all(out);
    io::VtuSeriesWriter w(out.string());
    w.set_format(c.format);
    if (c.level > 0) w.set_zlib_level(c.level);
    w.set_write_surface(surface);
    std::vector<double> ms, cpu;
    auto thread_ms = [] {
      timespec t;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
    };
    std::uintmax_t bytes = 0;
    for (int k = 1; k <= repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_ms();
      w.write_step(k, 1.0, r.final_state, r.interactions, r.couplings);
      cpu.push_back(thread_ms() - c0);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      bytes = 0;
      for (const std::string& f : w.last_files()) bytes += fs::file_size(f);
      if (!w.last_surface_file().empty()) bytes += fs::file_size(w.last_surface_file());
    }
    auto median = [&](std::vector<double>& v) {
      std::sort(v.begin(), v.end());
      return repeats % 2 ? v[repeats / 2] : 0.5 * (v[repeats / 2 - 1] + v[repeats / 2]);
    };
    std::cout << nlohmann::json{{"model", model_file}, {"encoding", c.name},
                                {"files_per_step", w.last_files().size() + (surface ? 1 : 0)},
                                {"bytes_per_step", bytes}, {"repeats", repeats},
                                {"ms_median", median(ms)}, {"ms_min", ms.front()},
                                {"ms_max", ms.back()}, {"cpu_ms_median", median(cpu)}}
                     .dump()
              << std::endl;
  }
  fs::remove_all(dir);
  return 0;
}
