#pragma once
// Frames drawn out of order by several threads, handed on in order.
//
// A thread that finishes a frame before the frames ahead of it leaves the picture in a slot and
// draws on, instead of waiting for its turn: on two cores shared with the encoder, one drawing
// thread or the other is slowed down for a moment every frame, and a strict turn left the other
// idle (a tenth of the time). With S slots, frame i is drawn once frame i - S has been handed on.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <vector>

namespace vdrum::media {

class FrameReorder {
 public:
  // hand_on(frame, picture) runs for frame 0, 1, 2... in order, one call at a time, on whichever
  // thread completed the frames due; an exception it throws stops every thread (see rethrow()).
  using HandOn = std::function<void(long frame, const uint8_t* picture)>;
  FrameReorder(size_t slots, size_t picture_bytes, HandOn hand_on);

  // The slot to draw frame `frame` into, once it is free; null once stopped.
  uint8_t* slot(long frame);
  // The frame is in its slot: hands on every frame that is now due.
  void done(long frame);
  // Stops every thread at its next call; the first error is kept for rethrow().
  void stop(std::exception_ptr error);
  bool stopped();
  void rethrow();
  long handed_on();

 private:
  std::vector<std::vector<uint8_t>> pictures_;
  std::vector<bool> ready_;
  HandOn hand_on_;
  std::mutex mutex_;
  std::condition_variable changed_;
  long next_ = 0;  // the next frame to hand on
  bool handing_ = false, stopped_ = false;
  std::exception_ptr error_;
};

}  // namespace vdrum::media
