#include "solve/stop.hpp"

#include <atomic>
#include <csignal>
#include <mutex>

namespace sectio::solve {
namespace {

std::atomic<int> g_signal{0};      // the signal that asked to stop (0: none)
std::atomic<bool> g_reason_set{false};
std::mutex g_mutex;                // guards g_reason (never touched by the handler)
std::string g_reason;

static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only use lock-free atomics");

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  // A second SIGINT/SIGTERM kills at once: the restart point is already written.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void request_stop_by_signal(int signal_number) noexcept { g_signal.store(signal_number); }

void request_stop(const std::string& reason) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_reason_set.load()) g_reason = reason;
  g_reason_set.store(true);
}

std::optional<std::string> stop_requested() {
  if (g_reason_set.load()) {
    std::lock_guard<std::mutex> lock(g_mutex);
    return g_reason;
  }
  if (const int sig = g_signal.load(); sig != 0)
    return std::string("interrupted by ") + (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal");
  return std::nullopt;
}

void clear_stop() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_signal.store(0);
  g_reason_set.store(false);
  g_reason.clear();
}

struct StopOnSignals::Saved {
  struct sigaction interrupt, terminate;
};

StopOnSignals::StopOnSignals() : saved_(new Saved) {
  struct sigaction a = {};
  a.sa_handler = on_stop_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = SA_RESTART;  // library reads and writes go on; the loops look at the flag
  sigaction(SIGINT, &a, &saved_->interrupt);
  sigaction(SIGTERM, &a, &saved_->terminate);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &saved_->interrupt, nullptr);
  sigaction(SIGTERM, &saved_->terminate, nullptr);
  delete saved_;
}

}  // namespace sectio::solve
