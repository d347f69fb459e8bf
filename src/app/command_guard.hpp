#pragma once
// The one place where an exception that escapes a command of the `sectio` executable becomes
// a one-line message and an exit status (issue 20.3): std::bad_alloc, std::length_error,
// std::ios_base::failure, std::filesystem::filesystem_error, nlohmann and yaml-cpp exceptions,
// any other std::exception and anything else (catch (...)) -- never std::terminate.
//
//   error: FILE: out of memory while solving the model (300,000 elements) (std::bad_alloc)
//
// What the command was doing comes from the innermost Activity an exception unwound through
// (or, for a message made inside a catch block, the innermost one still alive).
#include <exception>
#include <functional>
#include <iosfwd>
#include <string>

namespace sectio::app {

// A scope naming what a command does ("reading the model", "writing the table"), the file
// it concerns and whether a failure there is one of input (exit 2) or of output (exit 4).
class Activity {
 public:
  enum class Kind { Input, Output };
  Activity(std::string file, std::string what, Kind kind = Kind::Input);
  ~Activity();
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;

  const std::string& file() const { return file_; }
  const std::string& what() const { return what_; }
  Kind kind() const { return kind_; }

 private:
  std::string file_, what_;
  Kind kind_;
  int uncaught_at_start_;
  Activity* outer_;
};

// The message for an exception of the run-time system (bad_alloc, length_error, ios_base::
// failure, filesystem_error, nlohmann/yaml-cpp exceptions), without "error: ":
// "FILE: out of memory while <what> (std::bad_alloc: ...)", "FILE: read/write error while
// <what>: ...". Empty `file`/`what`: those of the innermost Activity, if any; file "-": none.
// Any other std::exception (the commands' own input errors, which are located already) is
// returned as its what() unchanged.
std::string describe_exception(const std::exception& e, const std::string& file = "",
                               const std::string& what = "");

// Runs `command` and returns its exit status; an exception escaping it is written to `err`
// as one line "error: FILE: message" (FILE of the innermost Activity, if it names one) and
// returns 2 (input; also every bad_alloc) or 4 (an I/O or file-system error while writing,
// i.e. inside an Activity of Kind::Output). A non-std exception: 2 with a message that says
// so.
int run_guarded(std::ostream& err, const std::function<int()>& command);

}  // namespace sectio::app
