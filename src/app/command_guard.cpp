#include "app/command_guard.hpp"

#include <yaml-cpp/exceptions.h>

#include <filesystem>
#include <ios>
#include <new>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <typeinfo>

namespace sectio::app {
namespace {

// The innermost live Activity of this thread, and the one an exception left first (recorded
// by its destructor while the exception unwinds it; cleared when an Activity begins or ends
// normally, since then that exception was handled).
thread_local Activity* innermost = nullptr;
struct Failed {
  bool set = false;
  std::string file, what;
  Activity::Kind kind = Activity::Kind::Input;
};
thread_local Failed failed;

struct Context {
  std::string file, what;
  Activity::Kind kind = Activity::Kind::Input;
};

Context context() {
  if (failed.set) return {failed.file, failed.what, failed.kind};
  if (innermost) return {innermost->file(), innermost->what(), innermost->kind()};
  return {};
}

std::string while_(const std::string& what) { return what.empty() ? "" : " while " + what; }

}  // namespace

Activity::Activity(std::string file, std::string what, Kind kind)
    : file_(std::move(file)),
      what_(std::move(what)),
      kind_(kind),
      uncaught_at_start_(std::uncaught_exceptions()),
      outer_(innermost) {
  failed.set = false;  // the program goes on: an exception recorded before was handled
  innermost = this;
}

Activity::~Activity() {
  if (std::uncaught_exceptions() > uncaught_at_start_) {
    if (!failed.set) failed = {true, file_, what_, kind_};
  } else {
    failed.set = false;
  }
  innermost = outer_;
}

std::string describe_exception(const std::exception& e, const std::string& file,
                               const std::string& what) {
  const Context c = context();
  const std::string w = while_(what.empty() ? c.what : what);
  const std::string f = file == "-"   ? ""
                        : file.empty() ? (c.file.empty() ? "" : c.file + ": ")
                                       : file + ": ";
  if (dynamic_cast<const std::bad_alloc*>(&e))
    return f + "out of memory" + w +
           " (std::bad_alloc: an allocation failed; the memory this process may use, "
           "ulimit -v or the cgroup's memory.max, is too small for this input)";
  if (dynamic_cast<const std::length_error*>(&e))
    return f + "a size too large to allocate" + w + " (std::length_error: " + e.what() + ")";
  if (const auto* fs = dynamic_cast<const std::filesystem::filesystem_error*>(&e)) {
    std::string paths;
    if (!fs->path1().empty()) paths += " '" + fs->path1().string() + "'";
    if (!fs->path2().empty()) paths += " and '" + fs->path2().string() + "'";
    return f + "file system error" + w + paths + ": " + fs->code().message();
  }
  if (dynamic_cast<const std::ios_base::failure*>(&e))
    return f + "read/write error" + w + ": " + e.what();
  if (dynamic_cast<const nlohmann::json::exception*>(&e))
    return f + "invalid JSON" + w + ": " + e.what();
  if (const auto* y = dynamic_cast<const YAML::Exception*>(&e)) {
    const std::string at = y->mark.is_null() ? std::string()
                                             : std::to_string(y->mark.line + 1) + ":" +
                                                   std::to_string(y->mark.column + 1) + ": ";
    // "FILE:LINE:COL: invalid YAML ..." (or "FILE: invalid YAML ..." without a mark)
    const std::string loc = at.empty() || f.empty() ? f + at : f.substr(0, f.size() - 1) + at;
    return loc + "invalid YAML" + w + ": " + y->msg;
  }
  return *e.what() ? e.what() : typeid(e).name();
}

int run_guarded(std::ostream& err, const std::function<int()>& command) {
  failed.set = false;
  // Building the message allocates; should that fail too, a fixed text is written.
  auto report = [&](auto&& message, int status) {
    try {
      const Context c = context();
      err << "error: " << message() << "\n";
      if (status == 0) status = c.kind == Activity::Kind::Output ? 4 : 2;
    } catch (...) {
      err << "error: out of memory (writing the message of another error failed)\n";
      if (status == 0) status = 2;
    }
    err.flush();
    failed.set = false;
    return status;
  };
  try {
    return command();
  } catch (const std::bad_alloc& e) {
    return report([&] { return describe_exception(e); }, 2);
  } catch (const std::exception& e) {
    return report(
        [&] {
          std::string m = describe_exception(e);
          const Context c = context();
          // An exception of the commands' own (a message made for the user): with what the
          // command was doing, and its file unless the message names it already.
          if (m == (*e.what() ? e.what() : typeid(e).name())) {
            if (!c.file.empty() && m.rfind(c.file, 0) != 0) m = c.file + ": " + m;
            if (!c.what.empty()) m += " (while " + c.what + ")";
          }
          return m;
        },
        0);
  } catch (...) {
    return report(
        [&] {
          const Context c = context();
          return (c.file.empty() ? "" : c.file + ": ") +
                 "an unknown exception (not a std::exception)" + while_(c.what) +
                 "; this is a bug of sectio, please report it with the input";
        },
        2);
  }
}

}  // namespace sectio::app
