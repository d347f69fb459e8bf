#pragma once
// `sectio section FILE [--hessian] [--table OUT]`: evaluate one section-section interaction
// (molecular SSIP law, eq. 23) described in a YAML or JSON file and print JSON with pi,
// F2, M2 (eq. 53b), f1, m1, f2, m2 (eqs. 46, 53a) and, on request, the 6x6 law Hessian and
// the 12x12 pair tangent. With --table, also build and save a tabulated law for the pair
// (potential/tabulated_law.hpp; circular homogeneous sections only). File format:
// docs/section-file.md.
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace sectio::app {

// An error in a section file: what() is "FILE:LINE: key: message" (LINE and key left out
// where unknown; "FILE:LINE:COLUMN:" where the column is known, e.g. a formula's bad
// character), the form `sectio section` prints.
class SectionInputError : public std::runtime_error {
 public:
  SectionInputError(std::string file, int line, std::string key, std::string message,
                    int column = 0);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; -1 = not known (file-level error)
  int column() const { return column_; }  // 1-based; 0 = not known
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_, column_;
  std::string key_, message_;
};

// The library function behind the command (also used by the Python module): evaluates the
// section pair in `text` (YAML or JSON; `name` stands for the file in messages, and relative
// table paths are taken from its folder) and returns the JSON document the command prints.
// Throws SectionInputError.
nlohmann::json evaluate_section_text(const std::string& text, const std::string& name,
                                     bool hessian, const std::string& table_out);
// Same for a file (SectionInputError "FILE: cannot open file" if it cannot be read).
nlohmann::json evaluate_section_file(const std::string& file, bool hessian,
                                     const std::string& table_out);

// Returns 0 on success, 2 on an input error (message "FILE:LINE: key: what" on err; also
// --table naming the section file or a table file it reads), 4 if the --table file or
// standard output cannot be written (io::OutputError; no partial table is left).
int run_section_command(const std::string& file, bool hessian, const std::string& table_out,
                        std::ostream& out, std::ostream& err);

}  // namespace sectio::app
