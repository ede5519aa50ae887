#pragma once
// Note-offs waiting to be sent, in a fixed-size array: the audio thread never allocates.
// Times are absolute frames since activation, so a note-off lands on the same frame
// whatever the host's block size.
#include <array>
#include <cstdint>

namespace vdrum::lv2 {

struct PendingNoteOff {
  uint64_t due_frame;
  uint8_t channel;
  uint8_t note;
};

template <int Capacity>
class NoteOffQueue {
 public:
  void clear() { size_ = 0; }
  bool full() const { return size_ == Capacity; }
  bool empty() const { return size_ == 0; }

  void push(const PendingNoteOff& off) {
    if (size_ < Capacity) items_[size_++] = off;
  }

  // The earliest note-off (the first pushed among equal times), or nullptr when empty.
  const PendingNoteOff* earliest() const {
    if (size_ == 0) return nullptr;
    int best = 0;
    for (int i = 1; i < size_; ++i)
      if (items_[i].due_frame < items_[best].due_frame) best = i;
    return &items_[best];
  }
  // The pending note-off of this note on this channel, or nullptr.
  const PendingNoteOff* find(uint8_t channel, uint8_t note) const {
    for (int i = 0; i < size_; ++i)
      if (items_[i].channel == channel && items_[i].note == note) return &items_[i];
    return nullptr;
  }
  // Removes an entry returned by earliest() or find(), keeping the others in push order.
  void remove(const PendingNoteOff* item) {
    const int i = int(item - items_.data());
    for (int k = i; k + 1 < size_; ++k) items_[k] = items_[k + 1];
    --size_;
  }

 private:
  std::array<PendingNoteOff, Capacity> items_{};
  int size_ = 0;
};

}  // namespace vdrum::lv2
