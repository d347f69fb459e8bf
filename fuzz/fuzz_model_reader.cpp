// libFuzzer target: the model-file reader (io::read_model_string) and, for a model that
// reads, the cross-reference checks of building the FE model (model::BeamModel). Input
// errors are the expected outcome of random text and are caught; anything else (a crash,
// another exception, a sanitizer report) is a finding. Build and run:
// scripts/run-hardening.sh (docs/hardening.md).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "app/run_command.hpp"
#include "fuzz_table.hpp"
#include "app/work_estimate.hpp"
#include "io/model_reader.hpp"
#include "model/beam_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sectio::model::ModelDefinition def;
  try {
    // A file of the harness table's folder: `ssip: {type: table, file: table.json}` loads it.
    def = sectio::io::read_model_string(text, fuzz_table_dir() + "/fuzz.yaml");
  } catch (const sectio::io::InputError&) {
    return 0;  // the expected answer to a malformed file
  }
  // Build the model only where it is small (the memory check of `sectio run` refuses
  // big ones before building; here a smaller budget keeps the fuzzer fast). The bound on the
  // molecule-pair evaluations of one assembly (fine resolutions, many pairs in range) is the
  // harness's, not the library's (kMaxLawTermsPerAssembly = 1e13): at ~1e7 per second under
  // ASan/UBSan, 2e6 keeps one execution far below libFuzzer's -timeout of 20 s.
  const sectio::app::MemoryEstimate e = sectio::app::estimate_memory(def, 64e6);
  if (e.bytes > 64e6 || e.elements > 2000 || e.law_terms > 2e6) return 0;
  // Section-beam interactions are not in law_terms: each of their sections runs a small
  // Newton on the partner's surface (~5 ms under ASan/UBSan: examples/parallel_fibers_vdw/
  // crossed_sbip.yaml, 1,920 sections, took 10-19 s, near the -timeout of 20 s). Bound the
  // sections (an upper bound: every beam's elements) by the harness, like law_terms.
  double sbip_sections = 0;
  for (const auto& i : def.interactions)
    if (i.section_beam.enabled)
      sbip_sections += double(e.elements) * std::max(1, i.segments) * std::max(1, i.points);
  if (sbip_sections > 400) return 0;
  try {
    const sectio::model::BeamModel m(def);
    Eigen::VectorXd f;
    m.assemble_internal(m.reference_state(), f, nullptr);
  } catch (const sectio::model::ModelError&) {
  } catch (const std::invalid_argument&) {  // e.g. a degenerate curve from beam/
  } catch (const std::domain_error&) {      // non-finite element output, named
  }
  return 0;
}
