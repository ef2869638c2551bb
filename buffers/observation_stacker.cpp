#include "buffers/observation_stacker.h"

#include <algorithm>

#include "core/util/errors.h"

namespace skipframe {

ObservationStacker::ObservationStacker(const EnvSpec& spec, int frame_stack)
    : kind_(spec.observation_kind),
      frame_stack_(frame_stack),
      frame_size_(spec.observation_kind == ObservationKind::Pixels ? spec.frame_bytes()
                                                                    : static_cast<std::size_t>(spec.state_dim)) {
  if (frame_stack < 1 || frame_stack > 16) usage_error("frame_stack = {} is out of range: it must be in 1..16", frame_stack);
  observation_.kind = kind_;
}

void ObservationStacker::reset(const TimeStep& first) {
  pixel_frames_.clear();
  state_frames_.clear();
  for (int i = 0; i < frame_stack_; ++i) push(first);
}

void ObservationStacker::push(const TimeStep& frame) {
  if (kind_ == ObservationKind::Pixels) {
    if (frame.pixels.size() != frame_size_) {
      throw std::logic_error("ObservationStacker: a decision frame was not rendered");
    }
    pixel_frames_.push_back(frame.pixels);
    if (static_cast<int>(pixel_frames_.size()) > frame_stack_) pixel_frames_.pop_front();
  } else {
    state_frames_.emplace_back(frame.state.begin(), frame.state.end());
    if (static_cast<int>(state_frames_.size()) > frame_stack_) state_frames_.pop_front();
  }
  rebuild();
}

void ObservationStacker::rebuild() {
  if (kind_ == ObservationKind::Pixels) {
    observation_.pixels.resize(frame_size_ * frame_stack_);
    auto out = observation_.pixels.begin();
    for (const auto& frame : pixel_frames_) out = std::copy(frame.begin(), frame.end(), out);
  } else {
    observation_.states.resize(frame_size_ * frame_stack_);
    auto out = observation_.states.begin();
    for (const auto& frame : state_frames_) out = std::copy(frame.begin(), frame.end(), out);
  }
}

}  // namespace skipframe
