// Writes the bundle's Turtle files from the parameter table of parameters.hpp, so that
// a range, default or preset value is written once, in C++.
//   generate_ttl OUT_DIR BINARY_FILE_NAME
// writes OUT_DIR/manifest.ttl, OUT_DIR/percussion-detect.ttl and OUT_DIR/presets.ttl.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../port_layout.hpp"
#include "vdrum/dsp/percussion_detector.hpp"

namespace {

using namespace vdrum::dsp;
using vdrum::lv2::kPluginUri;

#ifndef VDRUM_VERSION_MINOR
#define VDRUM_VERSION_MINOR 0
#endif
#ifndef VDRUM_VERSION_PATCH
#define VDRUM_VERSION_PATCH 0
#endif

constexpr const char* kPrefixes =
    "@prefix atom:  <http://lv2plug.in/ns/ext/atom#> .\n"
    "@prefix doap:  <http://usefulinc.com/ns/doap#> .\n"
    "@prefix log:   <http://lv2plug.in/ns/ext/log#> .\n"
    "@prefix lv2:   <http://lv2plug.in/ns/lv2core#> .\n"
    "@prefix midi:  <http://lv2plug.in/ns/ext/midi#> .\n"
    "@prefix pset:  <http://lv2plug.in/ns/ext/presets#> .\n"
    "@prefix rdf:   <http://www.w3.org/1999/02/22-rdf-syntax-ns#> .\n"
    "@prefix rdfs:  <http://www.w3.org/2000/01/rdf-schema#> .\n"
    "@prefix rsz:   <http://lv2plug.in/ns/ext/resize-port#> .\n"
    "@prefix units: <http://lv2plug.in/ns/extensions/units#> .\n"
    "@prefix urid:  <http://lv2plug.in/ns/ext/urid#> .\n\n";

// Labels of enumeration parameters, by value 0, 1, ... (the table holds only the range).
struct EnumLabels {
  std::string_view symbol;
  std::vector<std::string_view> labels;
};
const std::vector<EnumLabels> kEnumLabels = {{"source", {"Drum bus", "Full mix"}}, {"lookahead", {"Live", "Render"}}};

std::string number(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", double(v));
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string unit_of(std::string_view unit) {
  if (unit.empty()) return "";
  if (unit == "ms") return "units:ms";
  if (unit == "dB") return "units:db";
  if (unit == "Hz") return "units:hz";
  if (unit == "s") return "units:s";
  throw std::runtime_error("no LV2 unit for \"" + std::string(unit) + "\"");
}

std::string preset_uri(const Preset& p) { return std::string(kPluginUri) + "#preset_" + std::string(p.symbol); }

std::string control_port(int index) {
  const ParamInfo info = param_info(index);
  std::ostringstream o;
  o << "    a lv2:InputPort , lv2:ControlPort ;\n"
    << "    lv2:index " << vdrum::lv2::param_port(index) << " ;\n"
    << "    lv2:symbol " << quoted(param_symbol(index)) << " ;\n"
    << "    lv2:name " << quoted(param_display_name(index)) << " ;\n"
    << "    rdfs:comment " << quoted(info.comment) << " ;\n"
    << "    lv2:default " << number(info.def) << " ;\n"
    << "    lv2:minimum " << number(info.min) << " ;\n"
    << "    lv2:maximum " << number(info.max);
  if (!(info.min <= info.def && info.def <= info.max))
    throw std::runtime_error("default of " + param_symbol(index) + " outside its range");
  if (const std::string unit = unit_of(info.unit); !unit.empty()) o << " ;\n    units:unit " << unit;
  switch (info.kind) {
    case ParamKind::Float: break;
    case ParamKind::Integer: o << " ;\n    lv2:portProperty lv2:integer"; break;
    case ParamKind::Toggle: o << " ;\n    lv2:portProperty lv2:toggled"; break;
    case ParamKind::Enum: {
      const EnumLabels* labels = nullptr;
      for (const auto& e : kEnumLabels)
        if (e.symbol == info.symbol) labels = &e;
      if (!labels || labels->labels.size() != size_t(info.max - info.min + 1))
        throw std::runtime_error("no labels for every value of enumeration " + param_symbol(index));
      o << " ;\n    lv2:portProperty lv2:integer , lv2:enumeration";
      for (size_t v = 0; v < labels->labels.size(); ++v)
        o << " ;\n    lv2:scalePoint [ rdfs:label " << quoted(labels->labels[v]) << " ; rdf:value "
          << number(info.min + float(v)) << " ]";
      break;
    }
  }
  return o.str();
}

std::string plugin_ttl() {
  std::ostringstream o;
  o << kPrefixes << "<" << kPluginUri << ">\n"
    << "  a lv2:Plugin , lv2:AnalyserPlugin ;\n"
    << "  doap:name \"vdrum percussion-detect\" ;\n"
    << "  rdfs:comment \"Turns drums in audio, a drum bus or a full mix, into General MIDI drum notes.\" ;\n"
    << "  lv2:minorVersion " << VDRUM_VERSION_MINOR << " ;\n"
    << "  lv2:microVersion " << VDRUM_VERSION_PATCH << " ;\n"
    << "  lv2:requiredFeature urid:map ;\n"
    << "  lv2:optionalFeature lv2:hardRTCapable , log:log ;\n"
    << "  lv2:port [\n"
    << "    a lv2:InputPort , lv2:AudioPort ;\n"
    << "    lv2:index " << vdrum::lv2::kPortAudioInLeft << " ;\n"
    << "    lv2:symbol \"in_left\" ;\n"
    << "    lv2:name \"Left in\"\n"
    << "  ] , [\n"
    << "    a lv2:InputPort , lv2:AudioPort ;\n"
    << "    lv2:index " << vdrum::lv2::kPortAudioInRight << " ;\n"
    << "    lv2:symbol \"in_right\" ;\n"
    << "    lv2:name \"Right in\" ;\n"
    << "    rdfs:comment \"Leave unconnected for mono\" ;\n"
    << "    lv2:portProperty lv2:connectionOptional\n"
    << "  ] , [\n"
    << "    a lv2:OutputPort , atom:AtomPort ;\n"
    << "    lv2:index " << vdrum::lv2::kPortMidiOut << " ;\n"
    << "    lv2:symbol \"midi_out\" ;\n"
    << "    lv2:name \"MIDI out\" ;\n"
    << "    atom:bufferType atom:Sequence ;\n"
    << "    atom:supports midi:MidiEvent ;\n"
    << "    rsz:minimumSize 8192\n"
    << "  ] , [\n"
    << "    a lv2:OutputPort , lv2:ControlPort ;\n"
    << "    lv2:index " << vdrum::lv2::kPortLatency << " ;\n"
    << "    lv2:symbol \"latency\" ;\n"
    << "    lv2:name \"Latency\" ;\n"
    << "    lv2:designation lv2:latency ;\n"
    << "    lv2:portProperty lv2:reportsLatency , lv2:integer ;\n"
    << "    units:unit units:frame ;\n"
    << "    lv2:default 0 ;\n"
    << "    lv2:minimum 0 ;\n"
    << "    lv2:maximum " << vdrum::dsp::PercussionDetector::max_latency_frames(192000.0) << "\n"
    << "  ]";
  for (int i = 0; i < kParamCount; ++i) o << " , [\n" << control_port(i) << "\n  ]";
  o << " .\n";
  return o.str();
}

// A preset sets every control port: the table's default unless the preset says otherwise.
std::string presets_ttl() {
  std::ostringstream o;
  o << kPrefixes;
  for (const Preset& p : kPresets) {
    std::vector<float> values(kParamCount);
    for (int i = 0; i < kParamCount; ++i) values[size_t(i)] = param_info(i).def;
    for (const PresetValue& v : p.values) {
      if (v.symbol.empty()) continue;
      const auto index = param_index_of(v.symbol);
      if (!index) throw std::runtime_error("preset " + std::string(p.symbol) + ": no parameter " + std::string(v.symbol));
      const ParamInfo info = param_info(*index);
      if (!(info.min <= v.value && v.value <= info.max))
        throw std::runtime_error("preset " + std::string(p.symbol) + ": " + std::string(v.symbol) + " out of range");
      values[size_t(*index)] = v.value;
    }
    o << "<" << preset_uri(p) << ">\n"
      << "  a pset:Preset ;\n"
      << "  lv2:appliesTo <" << kPluginUri << "> ;\n"
      << "  rdfs:label " << quoted(p.label) << " ;\n"
      << "  lv2:port";
    for (int i = 0; i < kParamCount; ++i)
      o << (i ? " , [\n" : " [\n") << "    lv2:symbol " << quoted(param_symbol(i)) << " ;\n"
        << "    pset:value " << number(values[size_t(i)]) << "\n  ]";
    o << " .\n\n";
  }
  return o.str();
}

std::string manifest_ttl(const std::string& binary) {
  std::ostringstream o;
  o << kPrefixes << "<" << kPluginUri << ">\n"
    << "  a lv2:Plugin ;\n"
    << "  lv2:binary <" << binary << "> ;\n"
    << "  rdfs:seeAlso <percussion-detect.ttl> .\n";
  for (const Preset& p : kPresets)
    o << "\n<" << preset_uri(p) << ">\n"
      << "  a pset:Preset ;\n"
      << "  lv2:appliesTo <" << kPluginUri << "> ;\n"
      << "  rdfs:label " << quoted(p.label) << " ;\n"
      << "  rdfs:seeAlso <presets.ttl> .\n";
  return o.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: generate_ttl OUT_DIR BINARY_FILE_NAME\n");
    return 2;
  }
  try {
    const std::string dir = argv[1];
    write_file(dir + "/manifest.ttl", manifest_ttl(argv[2]));
    write_file(dir + "/percussion-detect.ttl", plugin_ttl());
    write_file(dir + "/presets.ttl", presets_ttl());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "generate_ttl: %s\n", e.what());
    return 1;
  }
  return 0;
}
