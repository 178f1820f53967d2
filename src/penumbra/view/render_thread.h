#pragma once
// The viewer's render thread (docs/viewer.md, "How it renders"): a ViewRenderer on its own
// thread (its passes run on the TBB worker pool), rendering the newest ViewState the UI
// handed it and posting each frame to a FrameMailbox, so that the UI never waits for a
// frame. When the accumulation is done and nothing changes it sleeps until the next state.
//
// In lock-step mode (scripted runs: --frames, --script) it renders frame k + 1 only after
// the UI called Advance for it, so that every frame is shown and script events land on
// exact frames; with nothing new to render, the last frame is posted again.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/scene/scene.h"
#include "penumbra/view/frame_mailbox.h"
#include "penumbra/view/view_state.h"

namespace penumbra {

class RenderThread {
 public:
  // 'loaded' must outlive the thread. Starts rendering 'initial' at once. 'posted', if
  // given, is called on the render thread after each post (the UI's wake-up: it sleeps
  // between its redraws).
  RenderThread(const Scene& loaded, const ViewState& initial, bool lockstep, std::function<void()> posted = {});
  ~RenderThread();  // stops after the frame in progress and joins
  RenderThread(const RenderThread&) = delete;
  RenderThread& operator=(const RenderThread&) = delete;

  // The state of the frames from the next one on.
  void Update(const ViewState& state);
  // Lock-step mode: 'state' for the next frame, and leave to render it.
  void Advance(const ViewState& state);
  FrameMailbox& Mailbox() { return mailbox_; }
  // The message of the exception that stopped the thread, or "" while it runs.
  std::string Error() const;

 private:
  void Run();
  const Scene& loaded_;
  EmbreeDevice device_;
  const bool lockstep_;
  const std::function<void()> posted_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  ViewState state_;
  uint64_t version_ = 1;
  std::chrono::steady_clock::time_point handedOver_ = std::chrono::steady_clock::now();  // of state_
  uint64_t allowed_ = 1;  // lock-step: frames the UI has let it render
  bool stop_ = false;
  std::string error_;
  FrameMailbox mailbox_;
  std::thread thread_;
};

}  // namespace penumbra
