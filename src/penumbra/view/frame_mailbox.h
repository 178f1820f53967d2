#pragma once
// The hand-over of frames from the render thread to the UI thread (docs/viewer.md, "How it
// renders"): a mailbox of one frame. The render thread posts each finished frame, replacing
// one the UI has not taken yet (the UI shows the latest, never a backlog); the UI takes it
// when it is newer than what it shows. Neither side ever waits for the other to draw or
// render: a post or a take holds the lock only to swap a pointer.

#include <cstdint>
#include <memory>
#include <mutex>

#include "penumbra/view/view_renderer.h"

namespace penumbra {

class FrameMailbox {
 public:
  // Posts 'frame' (its sequence number is the number of posts so far, from 1).
  void Post(std::unique_ptr<ViewFrame> frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = std::move(frame);
    ++posted_;
  }
  // The latest posted frame if one was posted since the last take, else null.
  std::unique_ptr<ViewFrame> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(latest_);
  }
  uint64_t Posted() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return posted_;
  }

 private:
  mutable std::mutex mutex_;
  std::unique_ptr<ViewFrame> latest_;
  uint64_t posted_ = 0;
};

}  // namespace penumbra
