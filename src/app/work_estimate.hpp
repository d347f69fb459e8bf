#pragma once
// What a run will cost before anything is allocated: the memory and work estimate of a model
// definition and the refusal of a model that cannot fit or would not end (issue 20, "bounded
// work"). The estimate is a lower bound in spirit (what the solve allocates at least), so that
// a model that fits is never refused; BENCHMARKS.md ("Memory estimate") compares it with the
// peak RSS of real runs.
#include <string>

#include "model/model_definition.hpp"

namespace sectio::app {

// Memory a solve of `def` needs, estimated from the definition alone (nothing of the model is
// allocated): model, assembly buffers, tangent and sparse LU, and the interactions: the
// element pairs in range in the reference configuration (pair search on the elements' sample
// points enlarged by half the cutoff, counted without storing them; every pair if there is no
// cutoff), their section-pair terms, per-sample loads and tangent blocks, the laws' quadrature
// points and tables.
struct MemoryEstimate {
  double nodes = 0, dofs = 0, elements = 0, tangent_nonzeros = 0, lu_nonzeros = 0;
  double element_pairs = 0;   // interaction element pairs in range (reference configuration)
  double section_pairs = 0;   // section pairs per assembly (element pairs x sample points^2)
  double law_terms = 0;       // molecule-pair (law term) evaluations per assembly
  double law_points = 0;      // quadrature points held by the laws
  double interaction_bytes = 0;  // of `bytes`: what the interactions add
  bool pairs_partly_counted = false;  // the pair count stopped early (a lower bound then)
  double bytes = 0;
};
// `stop_bytes`: the pair count may stop once the estimate exceeds it (the answer is then
// already "too large"; the figures are lower bounds).
MemoryEstimate estimate_memory(const model::ModelDefinition& def, double stop_bytes = 0);

// The memory this process can still get: min(MemAvailable, the cgroup's memory.max minus its
// usage (v2; v1 memory.limit_in_bytes), RLIMIT_AS minus what the process already maps).
// bytes = 0 when none is known; `source` names the limit that applies.
struct MemoryLimit {
  double bytes = 0;
  std::string source;
};
MemoryLimit available_memory();
// The cgroup part, from the text of /proc/self/cgroup and the mount points of the v2 and v1
// hierarchies (the cgroup's own folder if it is visible, else the mount point itself, then
// every parent up to the mount point); 0 if no limit is set. Exposed for tests.
double cgroup_available_bytes(const std::string& proc_self_cgroup, const std::string& v2_root,
                              const std::string& v1_root, std::string* which);

// Molecule-pair (law term) evaluations per assembly above which a model is refused as a hang:
// ~1e13 at the measured ~1e8 per second and core is more than a day per Newton iteration.
inline constexpr double kMaxLawTermsPerAssembly = 1e13;

// Empty, or the message for a model whose solve would not fit into `limit` (or into the
// memory available now) or whose assemblies would not end; names the limit that applies.
std::string memory_problem(const model::ModelDefinition& def);
std::string memory_problem(const model::ModelDefinition& def, const MemoryLimit& limit);

}  // namespace sectio::app
