// Hardening, limits: a model too large for memory fails at once (exit 2, with the
// estimate) instead of allocating and thrashing; the estimate counts what it says.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/run_command.hpp"
#include "app/work_estimate.hpp"

using namespace sectio;

namespace {
std::string huge_model(const std::string& name, long elements, int order) {
  const auto p = std::filesystem::temp_directory_path() / ("sectio_hardening_" + name);
  std::ofstream(p) << "beams:\n  - name: b\n    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}\n"
                   << "    elements: " << elements << "\n    order: " << order << "\n"
                   << "    stiffness: {EA: 1, GA2: 1, GA3: 1, GIT: 1, EI2: 1, EI3: 1}\n"
                   << "supports:\n  - {beam: b, at: start, fix: all}\n"
                   << "loads:\n  - {type: nodal, beam: b, at: end, force: [0, 0.01, 0]}\n";
  return p.string();
}
}  // namespace

TEST(MemoryLimit, EstimateCountsNodesDofsAndBlocks) {
  model::ModelDefinition d;
  model::BeamDefinition b;
  b.elements = 7;
  b.order = 3;
  d.beams.push_back(b);
  b.elements = 5;
  b.order = 1;
  d.beams.push_back(b);
  const app::MemoryEstimate e = app::estimate_memory(d);
  EXPECT_EQ(e.elements, 12);
  EXPECT_EQ(e.nodes, (7 * 3 + 1) + (5 * 1 + 1));
  EXPECT_EQ(e.dofs, 6 * e.nodes);
  EXPECT_EQ(e.tangent_nonzeros, 7 * 24.0 * 24 + 5 * 12.0 * 12);  // one dense block per element
  // At least the sparse tangent (value + index) and one vector per dof.
  EXPECT_GT(e.bytes, 12 * e.tangent_nonzeros + 8 * e.dofs);
}

TEST(MemoryLimit, TwoHundredMillionElementsFailFastWithTheEstimate) {
  const std::string file = huge_model("huge.yaml", 200000000, 1);
  const std::string out_dir =
      (std::filesystem::temp_directory_path() / "sectio_hardening_huge_out").string();
  std::filesystem::remove_all(out_dir);
  app::RunOptions o;
  o.model_file = file;
  o.out_dir = out_dir;
  o.quiet = true;
  std::ostringstream out, err;
  const auto t0 = std::chrono::steady_clock::now();
  const int code = app::run_model(o, out, err);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(code, app::kBadInput) << err.str();
  EXPECT_LT(seconds, 1.0);
  EXPECT_NE(err.str().find("model too large for memory"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("GiB"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("1.2e+09 dofs"), std::string::npos) << err.str();  // 6 (2e8 + 1)
  EXPECT_FALSE(std::filesystem::exists(out_dir));
  // The library entry point refuses it as well, before building the model.
  model::ModelDefinition d;
  model::BeamDefinition b;
  b.name = "b";
  b.elements = 200000000;
  d.beams.push_back(b);
  std::ostringstream log;
  const auto t1 = std::chrono::steady_clock::now();
  const app::RunOutcome r = app::run_model_definition(d, "", log, nullptr);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 1.0);
  EXPECT_EQ(r.status, app::kBadInput);
  EXPECT_NE(r.error.find("model too large for memory"), std::string::npos) << r.error;
}
