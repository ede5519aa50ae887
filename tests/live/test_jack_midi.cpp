// JACK MIDI in and out against a real JACK server (jackd -d dummy, started by CTest).
#include <catch2/catch.hpp>

#include <jack/jack.h>

#include <chrono>
#include <thread>

#include "vdrum/jack_midi.hpp"

using namespace vdrum::jack;

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::vector<TimedMidi> collect(JackMidiClient& c, size_t n, double timeout_s = 5) {
  std::vector<TimedMidi> got;
  const double end = now_s() + timeout_s;
  while (got.size() < n && now_s() < end) {
    c.drain_input(got);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return got;
}

}  // namespace

TEST_CASE("MIDI sent at a time arrives at that time, in order", "[jack]") {
  JackMidiConfig tc;
  tc.client_name = "vdrum-test-tx";
  tc.input_port = "";
  tc.output_port = "out";
  JackMidiClient tx(tc);
  JackMidiConfig rc;
  rc.client_name = "vdrum-test-rx";
  JackMidiClient rx(rc);
  REQUIRE(tx.connect(tx.output_port_name(), rx.input_port_name()));
  const double period_s = double(tx.buffer_size()) / tx.sample_rate();

  const double t0 = now_s() + 0.1;
  for (int i = 0; i < 20; ++i) {
    TimedMidi ev;
    ev.time_s = t0 + i * 0.01;
    ev.size = 3;
    ev.bytes[0] = 0x99;
    ev.bytes[1] = uint8_t(36 + i);
    ev.bytes[2] = 100;
    REQUIRE(tx.send(ev));
  }
  const auto got = collect(rx, 20);
  REQUIRE(got.size() == 20);
  for (int i = 0; i < 20; ++i) {
    CHECK(got[i].bytes[1] == 36 + i);
    CHECK(got[i].time_s == Approx(t0 + i * 0.01).margin(period_s + 1e-3));
  }
  CHECK(tx.dropped_output() == 0);
  CHECK(rx.dropped_input() == 0);
}

TEST_CASE("the input port reports the consumer's latency to the graph", "[jack]") {
  JackMidiConfig rc;
  rc.client_name = "vdrum-test-latency";
  rc.input_playback_latency_frames = 1920;
  JackMidiClient rx(rc);
  JackMidiConfig tc;
  tc.client_name = "vdrum-test-upstream";
  tc.input_port = "";
  tc.output_port = "out";
  JackMidiClient tx(tc);
  REQUIRE(tx.connect(tx.output_port_name(), rx.input_port_name()));
  jack_client_t* probe = jack_client_open("vdrum-test-probe", JackNoStartServer, nullptr);
  REQUIRE(probe);
  jack_port_t* up = jack_port_by_name(probe, tx.output_port_name().c_str());
  REQUIRE(up);
  jack_latency_range_t r{0, 0};
  for (int i = 0; i < 100 && r.max < 1920; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    jack_port_get_latency_range(up, JackPlaybackLatency, &r);
  }
  CHECK(r.min == 1920);
  CHECK(r.max == 1920);
  rx.set_input_playback_latency(4800);
  for (int i = 0; i < 100 && r.max != 4800; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    jack_port_get_latency_range(up, JackPlaybackLatency, &r);
  }
  CHECK(r.max == 4800);
  jack_client_close(probe);
}

TEST_CASE("no server: a clear error", "[jack]") {
  JackMidiConfig c;
  c.server_name = "vdrum-no-such-server";
  CHECK_THROWS_WITH(JackMidiClient(c), Catch::Contains("cannot connect to a server named 'vdrum-no-such-server'"));
}
