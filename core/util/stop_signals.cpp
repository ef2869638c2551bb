#include "core/util/stop_signals.h"

#include <csignal>

namespace skipframe {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_repeat_terminates = 0;

// Only async-signal-safe calls here: a flag, signal() and raise().
void on_stop_signal(int signal) {
  if (g_stop_signal != 0 && g_repeat_terminates != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_stop_signal = signal;
}

}  // namespace

struct StopSignals::Saved {
  struct sigaction interrupt {}, terminate {};
};

StopSignals::StopSignals(Repeat repeat) : saved_(new Saved) {
  g_stop_signal = 0;
  g_repeat_terminates = repeat == Repeat::Terminate ? 1 : 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &saved_->interrupt);
  sigaction(SIGTERM, &action, &saved_->terminate);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &saved_->interrupt, nullptr);
  sigaction(SIGTERM, &saved_->terminate, nullptr);
  delete saved_;
  g_stop_signal = 0;  // a request belongs to the scope that took it
}

int stop_signal() { return g_stop_signal; }

}  // namespace skipframe
