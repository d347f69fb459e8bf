// Issue 20.4: the memory estimate of model files, to compare with the peak RSS of their runs
// (BENCHMARKS.md, "Memory estimate"): memory_estimate MODEL... prints one line per file.
#include <cstdio>
#include <exception>

#include "app/work_estimate.hpp"
#include "io/model_reader.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    try {
      const sectio::app::MemoryEstimate e =
          sectio::app::estimate_memory(sectio::io::read_model_file(argv[i]));
      std::printf("%s: %.4g MiB (interactions %.4g MiB), %.4g elements, %.4g dofs, "
                  "%.4g element pairs, %.4g section pairs, %.4g tangent nonzeros%s\n",
                  argv[i], e.bytes / 1048576.0, e.interaction_bytes / 1048576.0, e.elements,
                  e.dofs, e.element_pairs, e.section_pairs, e.tangent_nonzeros,
                  e.pairs_partly_counted ? " (pairs partly counted)" : "");
    } catch (const std::exception& x) {
      std::printf("%s: %s\n", argv[i], x.what());
      return 2;
    }
  }
  return 0;
}
