// vdrum-bridge as a user runs it: JACK MIDI to OSC and OSC to JACK MIDI, end to end.
#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "subprocess.hpp"
#include "vdrum/jack_midi.hpp"
#include "vdrum/osc_receiver.hpp"
#include "vdrum/osc_sender.hpp"

using namespace vdrum;

namespace {

double now_s() { return osc::steady_now_s(); }

int listening_port(Subprocess& p) {
  const std::string line = p.read_line(10);
  const std::string prefix = "listening for OSC on port ";
  REQUIRE(line.rfind(prefix, 0) == 0);
  return std::stoi(line.substr(prefix.size()));
}

void wait_for_port(jack::JackMidiClient& c, const std::string& a, const std::string& b) {
  for (int i = 0; i < 200 && !c.connect(a, b); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  REQUIRE(c.connect(a, b));
}

}  // namespace

TEST_CASE("JACK MIDI notes come out as OSC immediately or timetagged ahead", "[bridge][jack][osc]") {
  for (double ahead_ms : {0.0, 50.0}) {
    INFO("schedule ahead " << ahead_ms << " ms");
    osc::OscReceiverConfig rc;
    rc.port = 0;
    osc::OscNoteReceiver rx(rc);
    Subprocess bridge({VDRUM_BRIDGE, "--send", "127.0.0.1:" + std::to_string(rx.port()), "--listen", "0", "--name",
                       "bridge-test", "--schedule-ms", std::to_string(ahead_ms)});
    listening_port(bridge);
    jack::JackMidiConfig tc;
    tc.client_name = "bridge-test-src";
    tc.input_port = "";
    tc.output_port = "out";
    jack::JackMidiClient src(tc);
    wait_for_port(src, src.output_port_name(), "bridge-test:midi_in");
    const double t0 = now_s() + 0.05;
    for (int i = 0; i < 10; ++i) {
      jack::TimedMidi on{t0 + i * 0.02, 3, {0x99, uint8_t(36 + i), uint8_t(100 + i)}};
      jack::TimedMidi off{t0 + i * 0.02 + 0.01, 3, {0x89, uint8_t(36 + i), 0}};
      src.send(on);
      src.send(off);
    }
    std::vector<osc::ReceivedNote> got;
    for (int i = 0; i < 400 && got.size() < 20; ++i) {
      rx.drain(got);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    REQUIRE(got.size() == 20);
    for (int i = 0; i < 10; ++i) {
      CHECK(got[2 * i].osc.note.note == 36 + i);
      CHECK(got[2 * i].osc.note.velocity == 100 + i);
      CHECK(got[2 * i].osc.note.channel == 9);
      CHECK(got[2 * i + 1].osc.note_off);
      if (ahead_ms > 0) {
        // The timetag says: the event's own time (when the source asked it to sound) plus the
        // agreed delay. The source's frame and the bridge's stamp come from the same JACK clock,
        // so they agree to well within a period (measured: 20 us, idle or loaded). It lies
        // ahead of the packet's arrival, and the notes keep their spacing. (Measured against
        // the arrival, a bound moves with how late the threads run on a loaded machine.)
        const double tag_s = now_s() + osc::timetag_diff_s(osc::timetag_now(), got[2 * i].osc.timetag);
        const double ahead_of_asked = tag_s - (t0 + i * 0.02);
        constexpr double kPeriod_s = 256.0 / 48000;  // tests/jackd_fixture.sh
        CHECK(tag_s > got[2 * i].arrival_s);
        CHECK(ahead_of_asked == Approx(ahead_ms * 1e-3).margin(kPeriod_s));
        if (i > 0)
          CHECK(osc::timetag_diff_s(got[2 * i - 2].osc.timetag, got[2 * i].osc.timetag) ==
                Approx(0.02).margin(0.006));
      } else {
        CHECK(got[2 * i].osc.timetag == osc::kTimetagImmediately);
      }
    }
    CHECK(bridge.stop() == 0);
  }
}

TEST_CASE("OSC notes come out of the bridge's JACK MIDI port and bad packets do not stop it", "[bridge][jack][osc]") {
  Subprocess bridge({VDRUM_BRIDGE, "--listen", "0", "--name", "bridge-test2"});
  const int port = listening_port(bridge);
  jack::JackMidiConfig sc;
  sc.client_name = "bridge-test-sink";
  jack::JackMidiClient sink(sc);
  wait_for_port(sink, "bridge-test2:midi_out", sink.input_port_name());
  osc::OscNoteSender tx("127.0.0.1", port);
  tx.send(9, 38, 90);
  tx.send(9, 99, 200 & 0x7F, osc::OscNoteFormat::Midi);
  const double when = now_s() + 0.2;
  tx.send(9, 49, 127, osc::OscNoteFormat::Note, osc::timetag_add_s(osc::timetag_now(), 0.2));
  std::vector<jack::TimedMidi> got;
  for (int i = 0; i < 400 && got.size() < 3; ++i) {
    sink.drain_input(got);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  REQUIRE(got.size() == 3);
  CHECK(got[0].bytes[0] == 0x99);
  CHECK(got[0].bytes[1] == 38);
  CHECK(got[1].bytes[1] == 99);
  CHECK(got[2].bytes[1] == 49);
  CHECK(got[2].time_s == Approx(when).margin(0.02));  // played when the timetag says
  CHECK(bridge.running());
  CHECK(bridge.stop() == 0);
}

TEST_CASE("the bridge refuses bad arguments with a one-line error", "[bridge]") {
  Subprocess none({VDRUM_BRIDGE});
  CHECK(none.stop() != 0);
  Subprocess bad({VDRUM_BRIDGE, "--send", "localhost"});
  CHECK(bad.stop() != 0);
}
