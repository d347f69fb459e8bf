#pragma once
// YAML input of cross-sections, molecule potentials and SSIP laws, shared by section files
// (app/section_command) and model files (io/model_reader). Vocabulary: docs/section-file.md.
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "potential/molecule_potential.hpp"
#include "potential/ssip_factory.hpp"
#include "section/cross_section.hpp"

namespace sectio::io {

// An error at a YAML node: line (1-based, 0 = unknown), dotted key path and message.
class SsipInputError : public std::runtime_error {
 public:
  SsipInputError(int line, std::string key, const std::string& message)
      : std::runtime_error(message), line_(line), key_(std::move(key)) {}
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  int line_;
  std::string key_;
};

// `key_path` is the dotted path of `node` for messages (e.g. "interactions[0].potential").
// Each function refuses unknown and duplicated keys.

// A section mapping {shape: circle, radius: ..., density: ...} (section-file "Sections").
section::CrossSection read_cross_section(const YAML::Node& node, const std::string& key_path);

// A molecule potential mapping {type: power, k, m, x_reg} (section-file "Laws").
potential::MoleculePotential read_molecule_potential(const YAML::Node& node,
                                                     const std::string& key_path);

// The `ssip` value: a name or a mapping {type: ..., ...} (section-file "SSIP law"), with
// `potential` and `resolution` filled in by the caller. Relative table paths are taken
// from `base_folder`.
potential::SsipDefinition read_ssip_choice(const YAML::Node& node, const std::string& key_path,
                                           const std::string& base_folder);

}  // namespace sectio::io
