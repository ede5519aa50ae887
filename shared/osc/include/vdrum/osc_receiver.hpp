#pragma once
// Receives drum notes over OSC/UDP on a thread of its own and queues them for the
// consumer, stamped with their arrival time. Bound to 127.0.0.1 unless told otherwise.
#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vdrum/osc_notes.hpp"

namespace vdrum::osc {

struct OscReceiverConfig {
  std::string listen_address = "127.0.0.1";  // "0.0.0.0" for every interface
  int port = 9000;                           // 0: any free port (see port())
  std::string multicast_group;               // joined when set, e.g. "239.255.0.1"
  size_t queue_capacity = 1 << 16;           // notes waiting for the consumer
};

struct ReceivedNote {
  OscNote osc;
  double arrival_s;  // std::chrono::steady_clock, in seconds
};

class OscNoteReceiver {
 public:
  explicit OscNoteReceiver(const OscReceiverConfig& config);  // throws std::runtime_error
  ~OscNoteReceiver();
  OscNoteReceiver(const OscNoteReceiver&) = delete;
  OscNoteReceiver& operator=(const OscNoteReceiver&) = delete;

  int port() const { return port_; }
  // Moves every queued note into out (appending); returns how many.
  size_t drain(std::vector<ReceivedNote>& out);
  OscDecodeStats stats() const;
  uint64_t dropped_queue_full() const { return dropped_.load(); }
  // Datagrams the kernel dropped because its socket buffer was full (SO_RXQ_OVFL):
  // with the counters above, every packet sent is accounted for.
  uint64_t dropped_by_kernel() const { return kernel_dropped_.load(); }

 private:
  void run();

  int fd_ = -1;
  int port_ = 0;
  size_t capacity_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> kernel_dropped_{0};
  mutable std::mutex mutex_;
  std::deque<ReceivedNote> queue_;
  OscDecodeStats stats_;
  std::thread thread_;
};

double steady_now_s();

}  // namespace vdrum::osc
