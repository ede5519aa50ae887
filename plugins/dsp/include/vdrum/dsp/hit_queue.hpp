#pragma once
// Hits waiting for their due frame (absolute sample index), kept sorted by due frame in
// a fixed array: push and pop never allocate.
#include <cstdint>
#include <vector>

#include "vdrum/dsp/percussion_detector.hpp"

namespace vdrum::dsp {

class HitQueue {
 public:
  void init(uint32_t capacity) {
    items_.assign(capacity, {});
    clear();
  }
  void clear() { head_ = size_ = 0; }
  bool empty() const { return size_ == 0; }
  uint64_t front_due() const { return items_[head_].due; }
  uint64_t last_due() const { return last_due_; }

  // False when full (the hit is dropped). Insertion keeps the order; the queue is short.
  bool push(uint64_t due, const DrumHit& hit) {
    const uint32_t cap = uint32_t(items_.size());
    if (size_ == cap) return false;
    uint32_t i = size_++;
    while (i > 0) {
      const Item& prev = items_[(head_ + i - 1) % cap];
      if (prev.due <= due) break;
      items_[(head_ + i) % cap] = prev;
      --i;
    }
    items_[(head_ + i) % cap] = {due, hit};
    return true;
  }
  DrumHit pop() {
    const Item& it = items_[head_];
    last_due_ = it.due;
    head_ = (head_ + 1) % uint32_t(items_.size());
    --size_;
    return it.hit;
  }

 private:
  struct Item {
    uint64_t due;
    DrumHit hit;
  };
  std::vector<Item> items_;
  uint32_t head_ = 0, size_ = 0;
  uint64_t last_due_ = 0;
};

}  // namespace vdrum::dsp
