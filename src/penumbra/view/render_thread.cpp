#include "penumbra/view/render_thread.h"

#include <exception>

#include "penumbra/util/timer.h"
#include "penumbra/view/view_renderer.h"

namespace penumbra {

RenderThread::RenderThread(const Scene& loaded, const ViewState& initial, bool lockstep, std::function<void()> posted)
    : loaded_(loaded), lockstep_(lockstep), posted_(std::move(posted)), state_(initial), thread_([this] { Run(); }) {}

RenderThread::~RenderThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void RenderThread::Update(const ViewState& state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    ++version_;
    handedOver_ = std::chrono::steady_clock::now();
  }
  wake_.notify_all();
}

void RenderThread::Advance(const ViewState& state) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    ++version_;
    ++allowed_;
    handedOver_ = std::chrono::steady_clock::now();
  }
  wake_.notify_all();
}

std::string RenderThread::Error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void RenderThread::Run() {
  try {
    ViewRenderer renderer(loaded_, device_);
    uint64_t seen = 0, posted = 0;
    bool idle = false;
    for (;;) {
      ViewState state;
      std::chrono::steady_clock::time_point handedOver;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || (lockstep_ ? posted < allowed_ : (version_ != seen || !idle)); });
        if (stop_) return;
        state = state_;
        seen = version_;
        handedOver = handedOver_;
      }
      std::unique_ptr<ViewFrame> frame = mailbox_.Spare();
      // Lock-step: every step shows a frame, the last one again when there is nothing new.
      idle = !renderer.Render(state, *frame, lockstep_);
      if (idle) {
        mailbox_.Recycle(std::move(frame));
        continue;
      }
      frame->latencyMs = MillisecondsSince(handedOver);
      mailbox_.Post(std::move(frame));
      ++posted;
      if (posted_) posted_();
    }
  } catch (const std::exception& e) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
    }
    if (posted_) posted_();
  }
}

}  // namespace penumbra
