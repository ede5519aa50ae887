// FrameReorder: frames drawn out of order by several threads reach the encoder in order, and no
// slot is drawn into again before its frame has been handed on.
#include <atomic>
#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "vdrum/media/frame_reorder.hpp"

using vdrum::media::FrameReorder;

namespace {
void stamp(uint8_t* picture, size_t bytes, long frame) {
  for (size_t k = 0; k < bytes; ++k) picture[k] = static_cast<uint8_t>((frame * 7 + static_cast<long>(k)) & 0xff);
}
bool stamped(const uint8_t* picture, size_t bytes, long frame) {
  for (size_t k = 0; k < bytes; ++k)
    if (picture[k] != static_cast<uint8_t>((frame * 7 + static_cast<long>(k)) & 0xff)) return false;
  return true;
}
}  // namespace

TEST_CASE("FrameReorder hands frames on in order and holds a finished frame until those before it are done") {
  constexpr size_t kBytes = 16;
  std::vector<long> handed;
  FrameReorder r(3, kBytes, [&](long f, const uint8_t* p) {
    CHECK(stamped(p, kBytes, f));
    handed.push_back(f);
  });
  uint8_t* s0 = r.slot(0);
  uint8_t* s1 = r.slot(1);
  uint8_t* s2 = r.slot(2);
  REQUIRE(s0 != nullptr);
  REQUIRE(s1 != s0);
  REQUIRE(s2 != s1);
  stamp(s2, kBytes, 2);
  r.done(2);
  stamp(s1, kBytes, 1);
  r.done(1);
  CHECK(handed.empty());
  CHECK(r.handed_on() == 0);
  stamp(s0, kBytes, 0);
  r.done(0);
  CHECK(handed == std::vector<long>{0, 1, 2});
  CHECK(r.slot(3) == s0);  // frame 0's slot, free again
}

TEST_CASE("FrameReorder keeps the order with threads that finish at random times") {
  constexpr size_t kBytes = 4096;
  constexpr long kFrames = 400;
  for (int threads : {1, 2, 3}) {
    std::vector<long> handed;
    std::atomic<int> bad_pictures{0};
    FrameReorder r(static_cast<size_t>(2 * threads), kBytes, [&](long f, const uint8_t* p) {
      if (!stamped(p, kBytes, f)) ++bad_pictures;
      handed.push_back(f);
    });
    std::atomic<long> next{0};
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        std::mt19937 rng(static_cast<unsigned>(t + 1));
        for (long i; (i = next++) < kFrames;) {
          uint8_t* p = r.slot(i);
          if (!p) return;
          stamp(p, kBytes, i);
          std::this_thread::sleep_for(std::chrono::microseconds(rng() % 300));
          r.done(i);
        }
      });
    for (auto& th : pool) th.join();
    REQUIRE(handed.size() == static_cast<size_t>(kFrames));
    for (long f = 0; f < kFrames; ++f) REQUIRE(handed[static_cast<size_t>(f)] == f);
    CHECK(bad_pictures == 0);
    CHECK(r.handed_on() == kFrames);
  }
}

TEST_CASE("FrameReorder stops every thread when handing on fails, and keeps the first error") {
  constexpr long kFrames = 100;
  FrameReorder r(4, 8, [&](long f, const uint8_t*) {
    if (f == 10) throw std::runtime_error("ffmpeg stopped reading frames");
  });
  std::atomic<long> next{0}, drawn_after_stop{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < 2; ++t)
    pool.emplace_back([&] {
      for (long i; (i = next++) < kFrames;) {
        uint8_t* p = r.slot(i);
        if (!p) return;
        if (i >= 10 + 4) ++drawn_after_stop;  // needs frame 10 handed on: it never is
        r.done(i);
      }
    });
  for (auto& th : pool) th.join();
  CHECK(r.stopped());
  CHECK(r.handed_on() == 10);
  CHECK(drawn_after_stop == 0);
  CHECK_THROWS_WITH(r.rethrow(), "ffmpeg stopped reading frames");
}

TEST_CASE("FrameReorder stop() wakes a thread waiting for its slot") {
  FrameReorder r(1, 8, [](long, const uint8_t*) {});
  REQUIRE(r.slot(0) != nullptr);
  std::atomic<bool> woke{false};
  std::thread waiter([&] { woke = r.slot(1) == nullptr; });  // waits: frame 0 is not handed on
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  r.stop(nullptr);
  waiter.join();
  CHECK(woke);
  CHECK_NOTHROW(r.rethrow());
}

TEST_CASE("FrameReorder refuses zero slots") { CHECK_THROWS_AS(FrameReorder(0, 8, [](long, const uint8_t*) {}), std::invalid_argument); }
