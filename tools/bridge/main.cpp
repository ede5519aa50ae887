// vdrum-bridge: JACK MIDI <-> OSC.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <thread>

#include "bridge.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

vdrum::bridge::Destination parse_destination(const std::string& s) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0) throw CLI::ValidationError("--send", "expected HOST:PORT, got " + s);
  vdrum::bridge::Destination d{s.substr(0, colon), 0};
  try {
    d.port = std::stoi(s.substr(colon + 1));
  } catch (const std::exception&) {
    throw CLI::ValidationError("--send", "bad port in " + s);
  }
  if (d.port < 1 || d.port > 65535) throw CLI::ValidationError("--send", "port out of range in " + s);
  return d;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vdrum-bridge: JACK MIDI to OSC and OSC to JACK MIDI, unicast or multicast"};
  vdrum::bridge::BridgeConfig cfg;
  std::vector<std::string> sends;
  std::string format = "note";
  app.add_option("--send", sends, "HOST:PORT to send JACK MIDI notes to as OSC (repeatable; multicast groups too)");
  app.add_option("--format", format, "OSC form of sent notes: note (/note ,iii) or midi (/midi ,m)")
      ->check(CLI::IsMember({"note", "midi"}));
  app.add_option("--schedule-ms", cfg.schedule_ahead_ms,
                 "send timetagged bundles this far ahead, so receivers play on time despite jitter")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--ttl", cfg.multicast_ttl, "multicast time-to-live")->check(CLI::Range(0, 255));
  app.add_option("--listen", cfg.listen_port, "UDP port to receive OSC notes on, played out of midi_out")
      ->check(CLI::Range(0, 65535));
  app.add_option("--listen-address", cfg.listen_address, "address to listen on (default 127.0.0.1)");
  app.add_option("--multicast-group", cfg.multicast_group, "multicast group to join for --listen");
  app.add_option("--name", cfg.client_name, "JACK client name");
  CLI11_PARSE(app, argc, argv);
  try {
    for (const std::string& s : sends) cfg.destinations.push_back(parse_destination(s));
    cfg.format = format == "midi" ? vdrum::osc::OscNoteFormat::Midi : vdrum::osc::OscNoteFormat::Note;
    vdrum::bridge::Bridge bridge(cfg);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    if (cfg.listen_port >= 0) std::printf("listening for OSC on port %d\n", bridge.listen_port());
    std::fflush(stdout);
    while (!g_stop) {
      if (!bridge.pump()) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    std::fprintf(stderr, "vdrum-bridge: %s\n", bridge.summary().c_str());
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-bridge: %s\n", e.what());
    return 1;
  }
  return 0;
}
