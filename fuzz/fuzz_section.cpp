// libFuzzer target: the section-pair evaluator of `sectio section` on arbitrary text
// (app::evaluate_section_text: YAML parse, validation, law, quadrature, pair resultants).
// SectionInputError is the expected outcome of random text; anything else (a crash,
// another exception, NaN in the output, a sanitizer report) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <yaml-cpp/yaml.h>

#include "app/section_command.hpp"
#include "io/input_limits.hpp"
#include "io/ssip_input.hpp"
#include "fuzz_table.hpp"
#include "potential/tabulated_law.hpp"

namespace {
bool finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_null()) return false;
  if (j.is_structured()) {
    for (const auto& v : j) {
      if (!finite(v)) return false;
    }
  }
  return true;
}
// Work bound of the harness (not of the library, whose caps are far above it): one
// execution must stay well below libFuzzer's -timeout (20 s in scripts/run-hardening.sh) under
// ASan/UBSan, where a molecule pair with its Hessian costs ~1 us. The uniform quadrature is
// explored up to kFuzzPairs molecule pairs (two circles up to resolution ~10), the graded rule
// for circles (or annuli) at least 3 (R1 + R2) apart (centre distance; a few hundred cells).
// Inputs above are not evaluated.
constexpr double kFuzzPairs = 2e5;

bool too_much_work(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
    if (!root.IsMap()) return false;
    double res = 6;
    if (root["resolution"] && root["resolution"].IsScalar()) res = root["resolution"].as<double>();
    if (!(res >= 1 && res <= 64)) return false;  // refused by the reader, cheaply
    double points[2] = {1, 1}, radius[2] = {0, 0};
    bool circles = true;
    const char* keys[2] = {"section1", "section2"};
    for (int k = 0; k < 2; ++k) {
      if (!root[keys[k]]) return false;
      const sectio::section::CrossSection s =
          sectio::io::read_cross_section(sectio::io::NodeReader(root[keys[k]], keys[k], 1));
      points[k] = sectio::io::quadrature_points(s.shape, int(res));
      using sectio::section::ShapeKind;
      circles = circles && (s.shape.kind == ShapeKind::Circle || s.shape.kind == ShapeKind::Annulus);
      radius[k] = s.shape.radius;
    }
    if (points[0] * points[1] > kFuzzPairs) return true;
    const YAML::Node ssip = root["ssip"];
    if (ssip && ssip.IsMap() && ssip["rule"]) {
      // graded: circles whose centres are at least 3 (R1 + R2) apart (gap >= 2 (R1 + R2))
      if (!root["R21"] || !root["R21"].IsSequence() || root["R21"].size() != 3) return false;
      double d2 = 0;
      for (int i = 0; i < 3; ++i) d2 += std::pow(root["R21"][i].as<double>(), 2);
      return !circles || !(std::sqrt(d2) >= 3 * (radius[0] + radius[1]));
    }
  } catch (...) {
    return false;  // malformed: the evaluator reports it (cheaply)
  }
  return false;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Every input also goes to the table reader itself as a table file, and is evaluated as a
  // section file of the folder of the harness table (fuzz_table.hpp).
  const std::string& dir = fuzz_table_dir();
  // The input as a table file: only std::invalid_argument (with its message) may come out.
  {
    const std::string path = dir + "/input.json";
    std::ofstream(path, std::ios::binary) << text;
    try {
      (void)sectio::potential::TabulatedLaw::load(path);
    } catch (const std::invalid_argument&) {
    }
  }
  if (too_much_work(text)) return 0;
  try {
    const nlohmann::json j =
        sectio::app::evaluate_section_text(text, dir + "/fuzz.yaml", true, "");
    if (!finite(j)) {
      std::fprintf(stderr, "non-finite output: %s\n", j.dump().c_str());
      std::abort();
    }
  } catch (const sectio::app::SectionInputError&) {
  }
  return 0;
}
