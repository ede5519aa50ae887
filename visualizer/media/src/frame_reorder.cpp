#include "vdrum/media/frame_reorder.hpp"

#include <stdexcept>
#include <utility>

namespace vdrum::media {

FrameReorder::FrameReorder(size_t slots, size_t picture_bytes, HandOn hand_on)
    : pictures_(slots, std::vector<uint8_t>(picture_bytes)), ready_(slots, false), hand_on_(std::move(hand_on)) {
  if (slots == 0) throw std::invalid_argument("FrameReorder: no slots");
}

uint8_t* FrameReorder::slot(long frame) {
  const long slots = static_cast<long>(pictures_.size());
  std::unique_lock<std::mutex> lock(mutex_);
  // The smallest frame not yet handed on always has its slot, so the drawing never deadlocks.
  changed_.wait(lock, [&] { return frame - next_ < slots || stopped_; });
  return stopped_ ? nullptr : pictures_[static_cast<size_t>(frame % slots)].data();
}

void FrameReorder::done(long frame) {
  const size_t slots = pictures_.size();
  std::unique_lock<std::mutex> lock(mutex_);
  ready_[static_cast<size_t>(frame) % slots] = true;
  if (handing_) return;  // the thread handing on takes this frame too when it is due
  handing_ = true;
  while (!stopped_ && ready_[static_cast<size_t>(next_) % slots]) {
    const long f = next_;
    lock.unlock();
    try {
      hand_on_(f, pictures_[static_cast<size_t>(f) % slots].data());
    } catch (...) {
      lock.lock();
      handing_ = false;
      if (!error_) error_ = std::current_exception();
      stopped_ = true;
      changed_.notify_all();
      return;
    }
    lock.lock();
    ready_[static_cast<size_t>(f) % slots] = false;
    ++next_;
    changed_.notify_all();
  }
  handing_ = false;
}

void FrameReorder::stop(std::exception_ptr error) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_) error_ = error;
  stopped_ = true;
  changed_.notify_all();
}

bool FrameReorder::stopped() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}

void FrameReorder::rethrow() {
  if (error_) std::rethrow_exception(error_);
}

long FrameReorder::handed_on() {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_;
}

}  // namespace vdrum::media
