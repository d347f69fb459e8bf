#include "app/work_estimate.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "model/beam_model.hpp"

namespace sectio::app {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// MemAvailable of /proc/meminfo in bytes; 0 if unknown (then no check).
double mem_available_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return 0;
}

}  // namespace

std::string memory_problem(const model::ModelDefinition& def) {
  const MemoryEstimate e = estimate_memory(def);
  const double avail = mem_available_bytes();
  if (avail <= 0 || e.bytes <= avail) return "";
  std::ostringstream m;
  m << "model too large for memory: the solve needs an estimated " << fmt("%.3g", e.bytes / 1073741824.0)
    << " GiB (" << fmt("%.3g", e.elements) << " elements, " << fmt("%.3g", e.dofs) << " dofs, "
    << fmt("%.3g", e.tangent_nonzeros) << " tangent nonzeros, ~" << fmt("%.3g", e.lu_nonzeros)
    << " LU nonzeros), but only " << fmt("%.3g", avail / 1073741824.0)
    << " GiB are available (MemAvailable in /proc/meminfo); use fewer elements or a lower order";
  return m.str();
}

MemoryEstimate estimate_memory(const model::ModelDefinition& def) {
  // Lower-bound style estimate (so that a feasible model is never refused): per node the
  // reference and current state, per dof ~16 work vectors, per element its stored
  // reference data, its residual and tangent blocks and their triplets, the sparse tangent
  // and a banded estimate of the LU factors (fill ~ 2 x half-bandwidth per column for a
  // chain of elements, half-bandwidth = 6 (order + 1)).
  MemoryEstimate e;
  for (const model::BeamDefinition& b : def.beams) {
    const double ne = std::max(1, b.elements), order = std::clamp(b.order, 1, 4);
    const double n = order + 1, gp = b.gauss_points > 0 ? b.gauss_points : order;
    const double block = (6 * n) * (6 * n);
    e.elements += ne;
    e.nodes += ne * order + 1;
    e.tangent_nonzeros += ne * block;
    e.lu_nonzeros += 2 * 6 * n * 6 * (ne * order + 1);
    e.bytes += ne * (sizeof(model::ModelElement) + n * (24 + 72 + 4) + gp * 256);  // model
    e.bytes += ne * (8 * 6 * n + 8 * block);                                      // r[e], k[e]
    e.bytes += ne * block * sizeof(Eigen::Triplet<double>);                      // triplets
    e.bytes += ne * (def.output.subdivisions + 1) * (24 + 72);                   // output curve
  }
  e.dofs = 6 * e.nodes;
  e.bytes += e.nodes * (2 * 24 + 2 * 32) + e.dofs * 16 * 8;
  e.bytes += e.tangent_nonzeros * 12 + e.lu_nonzeros * 12;
  return e;
}

}  // namespace sectio::app
