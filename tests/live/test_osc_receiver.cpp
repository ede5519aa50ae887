// The OSC receiver on a real UDP socket, fed by liblo and by liblo-tools' oscsend.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "osc_packets.hpp"
#include "vdrum/osc_receiver.hpp"
#include "vdrum/osc_sender.hpp"

using namespace vdrum::osc;

namespace {

// Waits until at least n notes (or the deadline) and returns them.
std::vector<ReceivedNote> wait_for(OscNoteReceiver& r, size_t n, double timeout_s = 5.0) {
  std::vector<ReceivedNote> got;
  const double end = steady_now_s() + timeout_s;
  while (got.size() < n && steady_now_s() < end) {
    r.drain(got);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return got;
}

void send_raw(int port, const std::vector<uint8_t>& bytes) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(uint16_t(port));
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::close(fd);
}

}  // namespace

TEST_CASE("notes from liblo and from oscsend arrive - garbage between them is counted", "[osc][udp]") {
  OscReceiverConfig cfg;
  cfg.port = 0;
  OscNoteReceiver rx(cfg);
  REQUIRE(rx.port() > 0);

  OscNoteSender tx("127.0.0.1", rx.port());
  CHECK(tx.send(9, 36, 100));
  send_raw(rx.port(), {0xde, 0xad, 0xbe, 0xef, 1, 2, 3});
  CHECK(tx.send(9, 38, 90, OscNoteFormat::Midi));
  send_raw(rx.port(), osc_packets::note(10, 300, 1));
  const std::string cmd = std::string(OSCSEND) + " 127.0.0.1 " + std::to_string(rx.port()) + " /note iii 10 42 64";
  REQUIRE(std::system(cmd.c_str()) == 0);

  const auto got = wait_for(rx, 3);
  REQUIRE(got.size() == 3);
  CHECK(got[0].osc.note.note == 36);
  CHECK(got[1].osc.note.note == 38);
  CHECK(got[2].osc.note.note == 42);
  CHECK(got[2].osc.note.velocity == 64);
  for (const auto& n : got) CHECK(n.osc.note.channel == 9);
  const OscDecodeStats s = rx.stats();
  CHECK(s.packets == 5);
  CHECK(s.notes == 3);
  CHECK(s.malformed == 1);
  CHECK(s.out_of_range == 1);
}

TEST_CASE("timetagged bundles keep their timetag through the network", "[osc][udp]") {
  OscReceiverConfig cfg;
  cfg.port = 0;
  OscNoteReceiver rx(cfg);
  OscNoteSender tx("127.0.0.1", rx.port());
  const uint64_t when = timetag_add_s(timetag_now(), 0.5);
  CHECK(tx.send(9, 49, 120, OscNoteFormat::Note, when));
  const auto got = wait_for(rx, 1);
  REQUIRE(got.size() == 1);
  CHECK(got[0].osc.timetag == when);
  CHECK(got[0].osc.note.note == 49);
}

TEST_CASE("the receiver listens on loopback only unless told otherwise, and refuses bad addresses", "[osc][udp]") {
  CHECK(OscReceiverConfig{}.listen_address == "127.0.0.1");
  OscReceiverConfig bad;
  bad.listen_address = "not-an-address";
  CHECK_THROWS_WITH(OscNoteReceiver(bad), Catch::Contains("not an IPv4 address"));
  OscReceiverConfig a;
  a.port = 0;
  OscNoteReceiver first(a);
  OscReceiverConfig taken;
  taken.port = first.port();
  taken.listen_address = "127.0.0.1";
  // A unicast port already taken is refused, not shared.
  CHECK_THROWS_WITH(OscNoteReceiver(taken), Catch::Contains("cannot listen on 127.0.0.1"));
}
