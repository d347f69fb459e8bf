#pragma once
// Model-file reader: YAML (or JSON, read the same way) -> model::ModelDefinition.
// Every input is validated here, once; any problem is reported as an InputError that
// names file, line, column, the key path and what was expected, e.g.
//   model.yaml:12:7: beams[0].section.radius: expected a positive number, got -1
// The file format is documented in docs/model-file.md.
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model_definition.hpp"

namespace sectio::io {

class InputError : public std::runtime_error {
 public:
  InputError(model::SourceLocation where, std::string key_path, std::string message);

  const model::SourceLocation& where() const { return where_; }
  // Dotted key path, e.g. "beams[0].section.radius"; empty for file-level errors.
  const std::string& key_path() const { return key_path_; }
  // The message without location and key, e.g. "expected a positive number, got -1".
  const std::string& message() const { return message_; }

 private:
  model::SourceLocation where_;
  std::string key_path_;
  std::string message_;
};

// Reads and validates a model file. Throws InputError (also for a missing file).
model::ModelDefinition read_model_file(const std::string& path);

// Same for text held in memory; `name` stands for the file name in error messages.
model::ModelDefinition read_model_string(const std::string& text, const std::string& name);

// `sectio run --set KEY=VALUE`: the file with model keys replaced (or added) before it is
// read. KEY is a key path as the messages name it (solver.load_steps, beams[0].elements,
// interactions[1].potential.epsilon); VALUE is YAML (20, 1.0e-3, [0, 1, 0], {fix: all}).
// Maps on the way are created, list entries must exist. A bad override, or bad input at an
// overridden key, is reported at "--set KEY=VALUE" instead of a file line.
model::ModelDefinition read_model_file(const std::string& path,
                                       const std::vector<std::string>& overrides);

}  // namespace sectio::io
