#pragma once
// SIGINT (Ctrl-C) and SIGTERM as a request to stop at the next safe point instead of dying on the
// spot: `train` writes a checkpoint at its next agent-step boundary and exits, so that
// `train --resume` continues without losing the steps since the last scheduled checkpoint; `sweep`
// stops starting runs and forwards the signal to its children.
namespace skipframe {

class StopSignals {
 public:
  // What a second signal does while the first is being honoured.
  enum class Repeat {
    Ignore,     // nothing more (sweep: it escalates to its children itself)
    Terminate,  // the signal's default action: a second Ctrl-C stops the program at once
  };
  // Installs the handlers for this object's lifetime (the previous ones come back after), and
  // clears any earlier request.
  explicit StopSignals(Repeat repeat);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

// The signal that asked to stop, 0 while none has (or while no StopSignals is installed).
int stop_signal();

}  // namespace skipframe
