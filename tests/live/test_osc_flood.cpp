// A flood: 10,000 notes a second over OSC for ten seconds. Every packet sent is either
// received or counted as dropped (by the kernel or by the full queue), and memory stays bounded.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>

#include "vdrum/osc_receiver.hpp"
#include "vdrum/osc_sender.hpp"

using namespace vdrum::osc;

namespace {
long resident_kib() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}
}  // namespace

TEST_CASE("10,000 notes a second for ten seconds: all accounted for, memory bounded", "[osc][flood]") {
  OscReceiverConfig cfg;
  cfg.port = 0;
  cfg.queue_capacity = 4096;
  OscNoteReceiver rx(cfg);
  OscNoteSender tx("127.0.0.1", rx.port());

  constexpr int kRate = 10000, kSeconds = 10;
  std::atomic<bool> done{false};
  uint64_t sent = 0;
  std::thread sender([&] {
    const auto t0 = std::chrono::steady_clock::now();
    for (int ms = 0; ms < kSeconds * 1000; ++ms) {
      for (int i = 0; i < kRate / 1000; ++i) {
        tx.send(9, uint8_t(35 + sent % 47), uint8_t(1 + sent % 127));
        ++sent;
      }
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(ms + 1));
    }
    done = true;
  });

  const long rss_before = resident_kib();
  long rss_peak = rss_before;
  uint64_t received = 0;
  std::vector<ReceivedNote> frame;
  // The consumer drains once a video frame, as the visualizer does.
  while (!done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
    frame.clear();
    received += rx.drain(frame);
    rss_peak = std::max(rss_peak, resident_kib());
  }
  sender.join();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  frame.clear();
  received += rx.drain(frame);

  const OscDecodeStats s = rx.stats();
  INFO("sent " << sent << ", received " << received << ", queue full " << rx.dropped_queue_full() << ", kernel "
               << rx.dropped_by_kernel() << ", packets seen " << s.packets);
  CHECK(sent == uint64_t(kRate) * kSeconds);
  CHECK(s.packets + rx.dropped_by_kernel() == sent);
  CHECK(received + rx.dropped_queue_full() == s.notes);
  CHECK(s.rejected() == 0);
  CHECK(received > sent / 2);  // a consumer at 60 frames a second keeps up with the flood
  CHECK(rss_peak - rss_before < 64 * 1024);
}
