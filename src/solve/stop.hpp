#pragma once
// A request to stop a run at the next safe point (issue 20.1): SIGINT/SIGTERM from the user,
// or an output error found by the observer. The stepping loops look at it between steps and
// Newton between iterations; the run then ends "interrupted" at its last converged step,
// which is written (result.json with its restart block) before the program exits 5 (or 4
// for an output error). One flag per process, like the signals it serves.
#include <optional>
#include <string>

namespace sectio::solve {

// From a signal handler (async-signal-safe: stores the number only).
void request_stop_by_signal(int signal_number) noexcept;
// From ordinary code, with the reason the run's message will give.
void request_stop(const std::string& reason);
// Empty while no stop was asked for; else the reason ("interrupted by SIGINT", ...).
std::optional<std::string> stop_requested();
// Forget a request (the start of a run).
void clear_stop();

// While alive: SIGINT and SIGTERM request a stop instead of killing the process; a second
// signal of either kind kills it at once (the default action), since the restart point of
// the last converged step is already on disk. The earlier handlers come back at the end.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

}  // namespace sectio::solve
