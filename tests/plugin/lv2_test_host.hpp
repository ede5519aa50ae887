#pragma once
// A strict offline LV2 host for the tests and the benchmark: loads the BUILT bundle through
// lilv (LV2_PATH = the build's lv2 directory, fixed at build time for the tests), connects every port, runs audio through in blocks of given
// sizes and collects the MIDI the plugin writes, with absolute frames.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "alloc_counter.hpp"

namespace vdrum::test {

struct MidiOut {
  uint64_t frame;  // absolute, from the first frame fed
  uint8_t status, data1, data2;
  bool note_on() const { return (status & 0xF0) == 0x90 && data2 > 0; }
  bool note_off() const { return (status & 0xF0) == 0x80 || ((status & 0xF0) == 0x90 && data2 == 0); }
  bool operator==(const MidiOut&) const = default;
};

struct RunResult {
  std::vector<MidiOut> midi;
  float latency_frames = -1;
  AllocCounts in_run;            // made inside run()
  bool sequence_ok = true;       // every output was a well-formed atom:Sequence within capacity
  // Thread CPU time spent in run(): for the benchmark, never asserted by tests.
  double cpu_s = 0, worst_block_s = 0;
  uint32_t worst_block_frames = 0;
  long blocks = 0, worst_block_index = -1;
  std::vector<float> block_cpu_s;  // per run() call
  // With track_preemption(): blocks during which the thread was switched out (their CPU
  // time is inflated by cold caches), and the worst block among the others.
  long preempted_blocks = 0;
  double worst_unpreempted_block_s = 0;
  std::vector<MidiOut> note_ons() const;
};

// Block sizes, one per run() call.
using BlockSizes = std::function<uint32_t()>;
BlockSizes fixed_blocks(uint32_t n);
BlockSizes random_blocks(uint32_t max_n, unsigned seed);

class Lv2TestHost {
 public:
  // Throws std::runtime_error when the plugin is not found or does not instantiate.
  explicit Lv2TestHost(double sample_rate, uint32_t max_block = 8192, uint32_t sequence_capacity = 65536);
  ~Lv2TestHost();
  // True when instantiate() succeeds at that rate (a host would see NULL otherwise).
  static bool instantiates(double sample_rate);

  void set_control(const std::string& symbol, float value);  // throws on unknown symbols
  float control(const std::string& symbol) const;
  float port_default(const std::string& symbol) const;
  std::vector<std::string> port_symbols() const;
  // Applies a preset (by its rdfs:label) through lilv's state API, as a host does.
  void apply_preset(const std::string& label);
  void activate();  // resets the plugin: the next run starts at frame 0
  void track_preemption(bool on);  // two getrusage() calls around every run() (benchmark)

  // audio: 1 channel (right input left unconnected) or 2.
  RunResult run(const std::vector<std::vector<float>>& audio, const BlockSizes& blocks);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdrum::test
