#pragma once
// What a run will cost before anything is allocated: the memory estimate of a model
// definition and the refusal of a model that cannot fit (issue 20, "bounded work").
#include <string>

#include "model/model_definition.hpp"

namespace sectio::app {

// Memory a solve of `def` needs, estimated from the definition alone (nothing allocated):
// bytes of model, assembly buffers, tangent and sparse LU. Used to fail early.
struct MemoryEstimate {
  double nodes = 0, dofs = 0, elements = 0, tangent_nonzeros = 0, lu_nonzeros = 0;
  double bytes = 0;
};
MemoryEstimate estimate_memory(const model::ModelDefinition& def);

// Empty, or the message for a model whose solve would not fit into memory.
std::string memory_problem(const model::ModelDefinition& def);

}  // namespace sectio::app
