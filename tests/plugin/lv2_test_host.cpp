#include "lv2_test_host.hpp"

#include <lilv/lilv.h>
#include <lv2/atom/atom.h>
#include <lv2/atom/util.h>
#include <lv2/log/log.h>
#include <lv2/midi/midi.h>
#include <lv2/presets/presets.h>
#include <lv2/urid/urid.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <stdexcept>

#include <sys/resource.h>
#include <time.h>

// The tests fix both at build time; the benchmark takes LV2_PATH from the environment.
#ifndef VDRUM_TEST_PLUGIN_URI
#define VDRUM_TEST_PLUGIN_URI "https://github.com/vdrum/vdrum/lv2/percussion-detect"
#endif

namespace vdrum::test {
namespace {

constexpr size_t kGuardBytes = 64;
constexpr uint8_t kGuard = 0xA5;

struct UriMap {
  std::map<std::string, LV2_URID> ids;
  std::vector<std::string> uris;
  LV2_URID map(const char* uri) {
    auto [it, added] = ids.try_emplace(uri, LV2_URID(uris.size() + 1));
    if (added) uris.emplace_back(uri);
    return it->second;
  }
};
UriMap g_uris;
LV2_URID map_uri(LV2_URID_Map_Handle, const char* uri) { return g_uris.map(uri); }
const char* unmap_uri(LV2_URID_Unmap_Handle, LV2_URID id) {
  return id >= 1 && id <= g_uris.uris.size() ? g_uris.uris[id - 1].c_str() : nullptr;
}
int log_vprintf(LV2_Log_Handle, LV2_URID, const char* fmt, va_list ap) {
  std::fputs("[plugin] ", stderr);
  return std::vfprintf(stderr, fmt, ap);
}
int log_printf(LV2_Log_Handle h, LV2_URID t, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int r = log_vprintf(h, t, fmt, ap);
  va_end(ap);
  return r;
}
LV2_URID_Map g_map{nullptr, map_uri};
LV2_URID_Unmap g_unmap{nullptr, unmap_uri};
LV2_Log_Log g_log{nullptr, log_printf, log_vprintf};
LV2_Feature g_f_map{LV2_URID__map, &g_map}, g_f_unmap{LV2_URID__unmap, &g_unmap}, g_f_log{LV2_LOG__log, &g_log};
const LV2_Feature* g_features[] = {&g_f_map, &g_f_unmap, &g_f_log, nullptr};

// One lilv world for the executable, loaded from LV2_PATH as a host loads it.
struct World {
  LilvWorld* world = nullptr;
  const LilvPlugin* plugin = nullptr;
  World() {
#ifdef VDRUM_TEST_LV2_PATH
    setenv("LV2_PATH", VDRUM_TEST_LV2_PATH, 1);
#endif
    world = lilv_world_new();
    lilv_world_load_all(world);
    LilvNode* uri = lilv_new_uri(world, VDRUM_TEST_PLUGIN_URI);
    plugin = lilv_plugins_get_by_uri(lilv_world_get_all_plugins(world), uri);
    lilv_node_free(uri);
  }
};
World& world() {
  static World w;
  if (!w.plugin) {
    const char* path = std::getenv("LV2_PATH");
    throw std::runtime_error(std::string("plugin ") + VDRUM_TEST_PLUGIN_URI + " not found in LV2_PATH=" + (path ? path : ""));
  }
  return w;
}

}  // namespace

static double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

std::vector<MidiOut> RunResult::note_ons() const {
  std::vector<MidiOut> out;
  for (const MidiOut& m : midi)
    if (m.note_on()) out.push_back(m);
  return out;
}

BlockSizes fixed_blocks(uint32_t n) {
  return [n] { return n; };
}
BlockSizes random_blocks(uint32_t max_n, unsigned seed) {
  auto rng = std::make_shared<std::mt19937>(seed);
  return [rng, max_n] { return uint32_t((*rng)() % max_n) + 1; };
}

struct Lv2TestHost::Impl {
  LilvInstance* instance = nullptr;
  uint32_t max_block = 0, capacity = 0;
  std::vector<float> controls;  // one per port; audio and atom ports have none
  std::vector<std::string> symbols;
  std::vector<float> defaults;
  std::vector<std::vector<float>> audio_in;  // per audio input port, in port order
  std::vector<uint32_t> audio_ports;
  uint32_t atom_port = UINT32_MAX;  // the MIDI output
  int latency_port = -1;
  std::vector<uint8_t> sequence;  // capacity bytes + guard
  bool track_preemption = false;

  uint32_t index_of(const std::string& symbol) const {
    for (size_t i = 0; i < symbols.size(); ++i)
      if (symbols[i] == symbol) return uint32_t(i);
    throw std::runtime_error("no port " + symbol);
  }
};

bool Lv2TestHost::instantiates(double sample_rate) {
  LilvInstance* inst = lilv_plugin_instantiate(world().plugin, sample_rate, g_features);
  if (inst) lilv_instance_free(inst);
  return inst != nullptr;
}

Lv2TestHost::Lv2TestHost(double sample_rate, uint32_t max_block, uint32_t sequence_capacity) : impl_(new Impl) {
  World& w = world();
  Impl& m = *impl_;
  m.max_block = max_block;
  m.capacity = sequence_capacity;
  m.instance = lilv_plugin_instantiate(w.plugin, sample_rate, g_features);
  if (!m.instance) throw std::runtime_error("instantiate failed");

  const uint32_t n = lilv_plugin_get_num_ports(w.plugin);
  m.controls.assign(n, 0.f);
  m.defaults.assign(n, 0.f);
  std::vector<float> mins(n), maxs(n);
  lilv_plugin_get_port_ranges_float(w.plugin, mins.data(), maxs.data(), m.defaults.data());
  LilvNode* audio = lilv_new_uri(w.world, LV2_CORE__AudioPort);
  LilvNode* control = lilv_new_uri(w.world, LV2_CORE__ControlPort);
  LilvNode* atom = lilv_new_uri(w.world, LV2_ATOM__AtomPort);
  LilvNode* input = lilv_new_uri(w.world, LV2_CORE__InputPort);
  m.audio_in.resize(2);
  for (uint32_t p = 0; p < n; ++p) {
    const LilvPort* port = lilv_plugin_get_port_by_index(w.plugin, p);
    m.symbols.emplace_back(lilv_node_as_string(lilv_port_get_symbol(w.plugin, port)));
    if (std::isnan(m.defaults[p])) m.defaults[p] = 0.f;
    if (lilv_port_is_a(w.plugin, port, audio) && lilv_port_is_a(w.plugin, port, input)) {
      m.audio_ports.push_back(p);
    } else if (lilv_port_is_a(w.plugin, port, control)) {
      m.controls[p] = m.defaults[p];
      lilv_instance_connect_port(m.instance, p, &m.controls[p]);
    } else if (lilv_port_is_a(w.plugin, port, atom)) {
      m.atom_port = p;
    }
  }
  if (lilv_plugin_has_latency(w.plugin)) m.latency_port = int(lilv_plugin_get_latency_port_index(w.plugin));
  for (LilvNode* node : {audio, control, atom, input}) lilv_node_free(node);
  if (m.audio_ports.size() != 2 || m.atom_port == UINT32_MAX) throw std::runtime_error("unexpected port layout");
  m.audio_in.assign(2, std::vector<float>(max_block, 0.f));
  m.sequence.assign(sequence_capacity + kGuardBytes, kGuard);
  lilv_instance_connect_port(m.instance, m.atom_port, m.sequence.data());
  lilv_instance_activate(m.instance);
}

Lv2TestHost::~Lv2TestHost() {
  if (impl_->instance) {
    lilv_instance_deactivate(impl_->instance);
    lilv_instance_free(impl_->instance);
  }
}

void Lv2TestHost::set_control(const std::string& symbol, float value) { impl_->controls[impl_->index_of(symbol)] = value; }
float Lv2TestHost::control(const std::string& symbol) const { return impl_->controls[impl_->index_of(symbol)]; }
float Lv2TestHost::port_default(const std::string& symbol) const { return impl_->defaults[impl_->index_of(symbol)]; }
std::vector<std::string> Lv2TestHost::port_symbols() const { return impl_->symbols; }

void Lv2TestHost::track_preemption(bool on) { impl_->track_preemption = on; }

static long involuntary_switches() {
  rusage ru;
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_nivcsw;
}

void Lv2TestHost::activate() {
  lilv_instance_deactivate(impl_->instance);
  lilv_instance_activate(impl_->instance);
}

void Lv2TestHost::apply_preset(const std::string& label) {
  World& w = world();
  LilvNode* preset_class = lilv_new_uri(w.world, LV2_PRESETS__Preset);
  LilvNode* rdfs_label = lilv_new_uri(w.world, "http://www.w3.org/2000/01/rdf-schema#label");
  LilvNodes* presets = lilv_plugin_get_related(w.plugin, preset_class);
  bool found = false;
  LILV_FOREACH(nodes, it, presets) {
    const LilvNode* preset = lilv_nodes_get(presets, it);
    lilv_world_load_resource(w.world, preset);
    LilvNode* name = lilv_world_get(w.world, preset, rdfs_label, nullptr);
    const bool match = name && label == lilv_node_as_string(name);
    lilv_node_free(name);
    if (!match) continue;
    LilvState* state = lilv_state_new_from_world(w.world, &g_map, preset);
    if (!state) throw std::runtime_error("preset " + label + " has no state");
    auto set_value = [](const char* symbol, void* self, const void* value, uint32_t size, uint32_t type) {
      auto* host = static_cast<Lv2TestHost*>(self);
      // Not a float: NaN, which the test's value check then catches (no throwing through C).
      const bool is_float = type == g_uris.map(LV2_ATOM__Float) && size == sizeof(float);
      host->set_control(symbol, is_float ? *static_cast<const float*>(value) : NAN);
    };
    lilv_state_restore(state, impl_->instance, set_value, this, 0, nullptr);
    lilv_state_free(state);
    found = true;
  }
  lilv_nodes_free(presets);
  lilv_node_free(preset_class);
  lilv_node_free(rdfs_label);
  if (!found) throw std::runtime_error("no preset labelled " + label);
}

RunResult Lv2TestHost::run(const std::vector<std::vector<float>>& audio, const BlockSizes& blocks) {
  Impl& m = *impl_;
  RunResult result;
  const size_t frames = audio.at(0).size();
  const LV2_URID sequence_type = g_uris.map(LV2_ATOM__Sequence), midi_type = g_uris.map(LV2_MIDI__MidiEvent);
  lilv_instance_connect_port(m.instance, m.audio_ports[0], m.audio_in[0].data());
  lilv_instance_connect_port(m.instance, m.audio_ports[1], audio.size() > 1 ? m.audio_in[1].data() : nullptr);
  AllocCounts total;
  for (size_t pos = 0; pos < frames;) {
    const auto n = uint32_t(std::min<size_t>(std::min(blocks(), m.max_block), frames - pos));
    for (size_t c = 0; c < audio.size() && c < 2; ++c) std::copy_n(audio[c].begin() + long(pos), n, m.audio_in[c].begin());
    auto* seq = reinterpret_cast<LV2_Atom_Sequence*>(m.sequence.data());
    seq->atom.size = m.capacity;
    seq->atom.type = 0;

    const long switches_before = m.track_preemption ? involuntary_switches() : 0;
    const double t0 = thread_cpu_s();
    start_counting();
    lilv_instance_run(m.instance, n);
    const AllocCounts c = stop_counting();
    const double dt = thread_cpu_s() - t0;
    result.cpu_s += dt;
    if (dt > result.worst_block_s) {
      result.worst_block_s = dt;
      result.worst_block_frames = n;
      result.worst_block_index = result.blocks;
    }
    if (m.track_preemption) {
      if (involuntary_switches() != switches_before) ++result.preempted_blocks;
      else result.worst_unpreempted_block_s = std::max(result.worst_unpreempted_block_s, dt);
    }
    ++result.blocks;
    result.block_cpu_s.push_back(float(dt));
    total.allocs += c.allocs;
    total.frees += c.frees;
    total.locks += c.locks;

    const bool guard_intact = std::all_of(m.sequence.end() - kGuardBytes, m.sequence.end(), [](uint8_t b) { return b == kGuard; });
    if (seq->atom.type != sequence_type || sizeof(LV2_Atom) + seq->atom.size > m.capacity || !guard_intact) {
      result.sequence_ok = false;
    } else {
      int64_t last = 0;
      LV2_ATOM_SEQUENCE_FOREACH(seq, ev) {
        if (ev->time.frames < last || ev->time.frames >= int64_t(n)) result.sequence_ok = false;
        last = ev->time.frames;
        if (ev->body.type != midi_type || ev->body.size != 3) continue;
        const auto* msg = static_cast<const uint8_t*>(LV2_ATOM_BODY_CONST(&ev->body));
        result.midi.push_back({pos + uint64_t(ev->time.frames), msg[0], msg[1], msg[2]});
      }
    }
    pos += n;
  }
  result.in_run = total;
  if (m.latency_port >= 0) result.latency_frames = m.controls[size_t(m.latency_port)];
  return result;
}

}  // namespace vdrum::test
