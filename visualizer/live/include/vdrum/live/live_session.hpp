#pragma once
// The live drummer's inputs and planning, on a thread of their own: JACK MIDI (optional: without a
// server, OSC only) and OSC notes go to the LivePlanner; each new picture is published for the
// render loop, which only samples it. Every note ends in the event log; stop() writes the summary.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "vdrum/live/event_log.hpp"
#include "vdrum/live/live_planner.hpp"

namespace vdrum::osc {
class OscNoteReceiver;
}
namespace vdrum::jack {
class JackMidiClient;
}

namespace vdrum::live {

struct SessionOptions {
  LiveConfig planner;
  int osc_port = 9000;
  std::string osc_listen = "127.0.0.1";
  std::string osc_multicast;        // a group to join, e.g. 239.255.0.1
  bool use_jack = true;
  std::string jack_client = "vdrum-visualizer";
  std::string jack_server;          // empty: the default
  std::string log_path;             // empty: no event log
  double tick_s = 0.002;            // how often the planner thread looks for notes
};

struct SessionSummary {
  uint64_t osc_notes = 0, jack_notes = 0, jack_other = 0;  // received
  uint64_t osc_rejected_malformed = 0, osc_rejected_unknown_path = 0, osc_rejected_wrong_types = 0,
           osc_rejected_out_of_range = 0, osc_rejected_not_a_note = 0;
  uint64_t osc_packets = 0;
  uint64_t dropped_kernel = 0, dropped_queue_full = 0, dropped_jack = 0;
  uint64_t jack_xruns = 0;  // late cycles the JACK server reported: MIDI may have been lost there
  PlannerCounters planner;
  uint64_t frames_drawn = 0;
};

class LiveSession {
 public:
  LiveSession(const anim::Drummer& drummer, const SessionOptions& opt);  // throws std::runtime_error
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  // The latest picture (never null); cheap, for the render loop.
  std::shared_ptr<const LivePicture> picture() const;
  int osc_port() const;
  bool has_jack() const { return jack_ != nullptr; }
  std::string jack_port() const;  // "client:midi_in", or empty
  const std::string& warning() const { return warning_; }
  // The render loop counts the frames it drew (reported in the summary).
  void count_frame() { frames_drawn_.fetch_add(1, std::memory_order_relaxed); }
  // Stops the thread, decides every waiting note (Exit), writes the summary line; idempotent.
  SessionSummary stop();
  static std::string summary_json(const SessionSummary& s);

 private:
  void run();
  void poll_inputs(double now_s);

  SessionOptions opt_;
  LivePlanner planner_;
  std::unique_ptr<osc::OscNoteReceiver> osc_;
  std::unique_ptr<jack::JackMidiClient> jack_;
  std::unique_ptr<EventLog> log_;
  std::string warning_;
  uint64_t next_id_ = 1;
  uint64_t jack_notes_ = 0, jack_other_ = 0;
  mutable std::mutex picture_mutex_;
  std::shared_ptr<const LivePicture> picture_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_drawn_{0};
  bool stopped_ = false;
  SessionSummary summary_;
  std::thread thread_;
};

}  // namespace vdrum::live
