#pragma once
// The Relabeler seam: where the M extra critic updates come from, and how a skipped-frame (D2)
// transition gets an action.
//
// A relabeler declares what it needs (RelabelerNeeds): the store and the agent are built to
// provide it, and bind() checks, once, when the method is built, that the agent it is paired with
// does; a pairing that cannot work is refused there, naming both, before any env step. After
// that every call goes to the bound agent: labelling a D2 batch is one call, label().
//
// Torch-free. The shipped strategies, each one file in agents/relabelers/: none, average,
// average_aux, idm, idm_aux, oracle (docs/extending.md shows how to add one).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/api/agent.h"
#include "buffers/transition_batch.h"

namespace skipframe {

class ReplayStore;
class PhysicsReplay;
class StateArchiveReader;
class StateArchiveWriter;

struct RelabelerNeeds {
  // The extra critic updates are drawn from D2 (so the store keeps the skipped frames); false:
  // from fresh D1 batches.
  bool skipped_frames = false;
  // The store keeps every stored frame's simulator state (ReplayStore::physics_state).
  bool physics_states = false;
  // The store keeps one label per D2 transition, written when its window closes
  // (ReplayStore::stored_label), and the trainer calls on_windows_closed() after each agent step.
  bool stored_labels = false;
  // The agent carries an inverse dynamics model (InverseDynamicsAgent) and trains it in update().
  bool inverse_dynamics = false;
};

// What a relabeler may use besides its agent, handed over once before training starts.
struct RelabelerResources {
  ReplayStore* store = nullptr;      // the run's store (on_windows_closed labels into it)
  PhysicsReplay* physics = nullptr;  // an env of the run's task to replay windows on (physics_states)
};

class Relabeler {
 public:
  virtual ~Relabeler() = default;
  virtual std::string name() const = 0;
  virtual RelabelerNeeds needs() const = 0;

  // Pairs the relabeler with its agent, once. UsageError naming the relabeler and `agent_name`
  // when the agent lacks what needs() asks for (an IDM, ...).
  virtual void bind(Agent& agent, const std::string& agent_name) = 0;
  // The store and simulator, once, before training (the trainer calls it; tests may too).
  virtual void attach(const RelabelerResources& resources) { resources_ = resources; }

  // One step of the relabeler's own model on a canonical batch, outside the agent's update (the
  // IDM's pre-training on the seed data, and agent.idm_updates' extra steps). Empty for
  // model-free relabelers.
  virtual Metrics fit(const TransitionBatch& canonical) { return {}; }
  // fit() calls per agent step beyond the model step inside the agent's update(), each on a fresh
  // D1 batch (agent.idm_updates - 1 for the IDM relabelers; 0 otherwise).
  virtual int extra_fits_per_update() const { return 0; }

  // Fills skipped.actions with pseudo-actions for a D2 batch (std::logic_error when needs() has
  // no skipped_frames: such a relabeler never labels).
  virtual void label(TransitionBatch& skipped) = 0;
  // Whether label() also applies to a canonical (D1) batch, where it should give back the one
  // action the window held: the probe's d1 view scores it there (an IDM, but not the average,
  // whose D1 label is the recorded action by definition).
  virtual bool labels_canonical_batches() const { return false; }

  // One extra critic-only update on a D2 batch: label(), then the agent's update_critic().
  // A relabeler whose labels come from the agent's own encoder may fuse the two (same numbers,
  // fewer passes). Returns the agent's metrics plus the relabeler's on the updates the agent
  // collects metrics on (a non-empty map), so that a diagnostic costs nothing in between.
  virtual Metrics update_critic_on_skipped(TransitionBatch& skipped);

  // The trainer calls this after every agent step when needs().stored_labels: the D2 transitions
  // whose windows that step closed are the store's unlabelled ones (ReplayStore::next_unlabelled).
  virtual void on_windows_closed() {}

  // Names of the metrics this relabeler adds to update_critic_on_skipped()'s and fit()'s
  // (train.csv columns). The agent's own come from Agent::metric_names().
  virtual std::vector<std::string> metric_names() const { return {}; }

  // The name its labels appear under as a candidate of the pseudo-action probe, or an empty
  // string when they are another candidate's (idm_aux's are idm's, average_aux's average's) or it
  // has none (none).
  virtual std::string probe_name() const { return needs().skipped_frames ? name() : std::string(); }

  // State beyond the agent's and the store's, for checkpoints (most relabelers have none).
  virtual void save_state(StateArchiveWriter& archive) const {}
  virtual void load_state(const StateArchiveReader& archive) {}

 protected:
  Agent& agent() const;  // the bound agent (std::logic_error before bind())
  void set_agent(Agent& agent) { agent_ = &agent; }
  const RelabelerResources& resources() const { return resources_; }

 private:
  Agent* agent_ = nullptr;
  RelabelerResources resources_;
};

}  // namespace skipframe
