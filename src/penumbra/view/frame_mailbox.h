#pragma once
// The hand-over of frames from the render thread to the UI thread (docs/viewer.md, "How it
// renders"): a mailbox of one frame. The render thread posts each finished frame, replacing
// one the UI has not taken yet (the UI shows the latest, never a backlog); the UI takes it
// when it is newer than what it shows, and gives the frame it showed before back, so that
// the render thread renders into its buffers again (at 1920x1080 fresh buffers cost page
// faults every frame). Neither side ever waits for the other to draw or render: each call
// holds the lock only to swap a pointer.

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
    if (latest_) spare_ = std::move(latest_);  // never shown: reused
    latest_ = std::move(frame);
    ++posted_;
  }
  // The latest posted frame if one was posted since the last take, else null.
  std::unique_ptr<ViewFrame> Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::move(latest_);
  }
  // A frame to render into: one the UI gave back (its buffers already the right size), or new.
  std::unique_ptr<ViewFrame> Spare() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (spare_) return std::move(spare_);
    return std::make_unique<ViewFrame>();
  }
  // Gives a frame the UI no longer shows back for reuse.
  void Recycle(std::unique_ptr<ViewFrame> frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    spare_ = std::move(frame);
  }
  uint64_t Posted() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return posted_;
  }

 private:
  mutable std::mutex mutex_;
  std::unique_ptr<ViewFrame> latest_, spare_;
  uint64_t posted_ = 0;
};

}  // namespace penumbra
