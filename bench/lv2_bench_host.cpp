// vdrum-lv2-bench: hosts percussion-detect.lv2 offline through lilv (the tests' host),
// feeds it a sound file in fixed or random blocks, writes its note-ons as TSV (times
// compensated by the reported latency, as a host does) and prints JSON: real-time factor,
// worst block time against its budget, allocations/frees/locks inside run(), latency.
//   LV2_PATH=build/lv2 vdrum-lv2-bench IN.flac -o OUT.tsv [-b 256 | -B 8192 -s SEED] [-p LABEL] [-c SYMBOL VALUE]...
#include <sndfile.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "lv2_test_host.hpp"

using namespace vdrum::test;

namespace {

std::vector<std::vector<float>> read_sound(const char* path, double& rate) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path, SFM_READ, &info);
  if (!f) throw std::runtime_error(std::string(path) + ": cannot read");
  std::vector<float> inter(size_t(info.frames) * size_t(info.channels));
  sf_readf_float(f, inter.data(), info.frames);
  sf_close(f);
  rate = info.samplerate;
  const size_t channels = std::min(info.channels, 2);
  std::vector<std::vector<float>> out(channels, std::vector<float>(size_t(info.frames)));
  for (size_t i = 0; i < size_t(info.frames); ++i)
    for (size_t c = 0; c < channels; ++c) out[c][i] = inter[i * size_t(info.channels) + c];
  return out;
}

int usage() {
  std::fprintf(stderr, "usage: vdrum-lv2-bench IN -o OUT.tsv [-b BLOCK | -B MAXBLOCK [-s SEED]] [-p PRESET_LABEL] [-c SYMBOL VALUE]...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const char* in = nullptr;
  const char* out = nullptr;
  const char* preset = nullptr;
  uint32_t block = 256, max_block = 0;
  unsigned seed = 1;
  std::vector<std::pair<std::string, float>> controls;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) out = argv[++i];
    else if (a == "-b" && i + 1 < argc) block = uint32_t(std::atoi(argv[++i]));
    else if (a == "-B" && i + 1 < argc) max_block = uint32_t(std::atoi(argv[++i]));
    else if (a == "-s" && i + 1 < argc) seed = unsigned(std::atoi(argv[++i]));
    else if (a == "-p" && i + 1 < argc) preset = argv[++i];
    else if (a == "-c" && i + 2 < argc) { controls.emplace_back(argv[i + 1], float(std::atof(argv[i + 2]))); i += 2; }
    else if (a[0] != '-' && !in) in = argv[i];
    else return usage();
  }
  if (!in || !out || block == 0) return usage();
  try {
    // lilv wants absolute directories.
    if (const char* path = std::getenv("LV2_PATH")) {
      std::string absolute;
      for (size_t start = 0; start <= std::strlen(path);) {
        const char* colon = std::strchr(path + start, ':');
        const size_t end = colon ? size_t(colon - path) : std::strlen(path);
        const std::string dir(path + start, end - start);
        if (!dir.empty()) {
          char* real = realpath(dir.c_str(), nullptr);
          absolute += (absolute.empty() ? "" : ":") + std::string(real ? real : dir.c_str());
          std::free(real);
        }
        start = end + 1;
      }
      setenv("LV2_PATH", absolute.c_str(), 1);
    }
    double rate = 0;
    const auto audio = read_sound(in, rate);
    const uint32_t biggest = max_block ? max_block : block;
    Lv2TestHost host(rate, biggest);
    host.track_preemption(true);
    if (preset) host.apply_preset(preset);
    for (const auto& [symbol, value] : controls) host.set_control(symbol, value);
    const RunResult r = host.run(audio, max_block ? random_blocks(max_block, seed) : fixed_blocks(block));
    FILE* f = std::fopen(out, "w");
    if (!f) throw std::runtime_error(std::string(out) + ": cannot write");
    for (const MidiOut& m : r.note_ons())
      std::fprintf(f, "%.6f\t%d\t%d\n", (double(m.frame) - r.latency_frames) / rate, m.data1, m.data2);
    std::fclose(f);
    const double seconds = double(audio[0].size()) / rate;
    std::vector<float> sorted = r.block_cpu_s;
    std::sort(sorted.begin(), sorted.end());
    const auto quantile_us = [&](double q) { return sorted.empty() ? 0.0 : 1e6 * sorted[size_t(q * double(sorted.size() - 1))]; };
    // One JSON object; fields one by one so that formats and values cannot drift apart.
    std::string json = "{";
    const auto field = [&json](const char* name, double value, int decimals) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s\"%s\": %.*f", json.size() > 1 ? ", " : "", name, decimals, value);
      json += buf;
    };
    field("seconds", seconds, 3);
    field("rate", rate, 0);
    field("blocks", double(r.blocks), 0);
    field("cpu_s", r.cpu_s, 6);
    field("realtime_x", r.cpu_s > 0 ? seconds / r.cpu_s : 0.0, 1);
    field("p99_block_us", quantile_us(0.99), 1);
    field("p999_block_us", quantile_us(0.999), 1);
    field("worst_block_us", r.worst_block_s * 1e6, 1);
    field("worst_block_index", double(r.worst_block_index), 0);
    field("worst_block_frames", r.worst_block_frames, 0);
    field("worst_block_budget_us", 1e6 * r.worst_block_frames / rate, 1);
    field("worst_unpreempted_block_us", r.worst_unpreempted_block_s * 1e6, 1);
    field("preempted_blocks", double(r.preempted_blocks), 0);
    field("allocs_in_run", double(r.in_run.allocs), 0);
    field("frees_in_run", double(r.in_run.frees), 0);
    field("locks_in_run", double(r.in_run.locks), 0);
    field("note_ons", double(r.note_ons().size()), 0);
    field("latency_frames", r.latency_frames, 0);
    json += std::string(", \"sequence_ok\": ") + (r.sequence_ok ? "true" : "false") + "}\n";
    std::fputs(json.c_str(), stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-lv2-bench: %s\n", e.what());
    return 1;
  }
}
