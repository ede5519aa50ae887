#include "metal_naming.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hit_network_frames.hpp"

namespace vdrum::transcribe {

namespace {
constexpr int kHiHats = 2, kCymbals = 4;  // groups in dsp::kDrumGroups
}  // namespace

MetalNaming name_metals(std::vector<Candidate>& notes, MetalNamerUse use, const MetalNamer& namer, const std::vector<float>& frames,
                        double sample_rate, const std::array<uint8_t, dsp::kDrumClassCount>& class_notes,
                        const std::array<bool, dsp::kDrumClassCount>& enabled, double min_interval_s) {
  static_assert(dsp::group_of(MetalNamer::kSounds[0]) == kHiHats && dsp::group_of(MetalNamer::kSounds[4]) == kCymbals);
  MetalNaming result;
  if (use == MetalNamerUse::Off) return result;
  const auto bands = size_t(namer.bands());
  const size_t n_frames = bands ? frames.size() / bands : 0;
  auto name_as = [&](Candidate& c, dsp::DrumClass sound) {
    c.group = dsp::group_of(sound);
    c.drum_class = int(sound);
    c.note.note = class_notes[size_t(sound)];
  };
  std::vector<Candidate> added;
  std::vector<bool> drop(notes.size(), false);
  for (size_t i = 0; i < notes.size(); ++i) {
    Candidate& c = notes[i];
    if (c.group != kHiHats && c.group != kCymbals) continue;
    const auto p = namer.name(frames.data(), n_frames, hit_network_frame(c.note.time_s, sample_rate));
    if (use == MetalNamerUse::KeepHiHats) {
      const dsp::MetalVerdict v = dsp::keep_hi_hats_verdict(p, dsp::DrumClass(c.drum_class), enabled);
      if (v.add_cymbal) {
        added.push_back(c);
        name_as(added.back(), v.cymbal);
      }
      if (v.drop) {
        drop[i] = true;
        ++result.dropped;
      } else if (int(v.name) != c.drum_class) {
        ++result.renamed;
        name_as(c, v.name);
      }
      continue;
    }
    // The group by all five sounds (which metal sounded), the name by the enabled ones.
    const dsp::MetalGroups m = dsp::metal_groups(p, enabled);
    const int own = c.group == kHiHats ? 0 : 1, other = 1 - own;
    const bool heard_other = m.likeliest[size_t(other)] > m.likeliest[size_t(own)] + dsp::kMetalGroupMargin;
    const int group = heard_other ? other : own;
    if (m.best_enabled[size_t(group)] < 0) continue;  // none of the group's sounds is enabled: left as it is
    const dsp::DrumClass sound = MetalNamer::kSounds[size_t(m.best_enabled[size_t(group)])];
    if (group != own) ++result.moved;
    else if (int(sound) != c.drum_class) ++result.renamed;
    name_as(c, sound);
  }
  size_t kept = 0;
  for (size_t i = 0; i < notes.size(); ++i)
    if (!drop[i]) notes[kept++] = notes[i];
  notes.resize(kept);
  if (!added.empty()) {
    const size_t n = notes.size();
    notes.insert(notes.end(), added.begin(), added.end());
    std::inplace_merge(notes.begin(), notes.begin() + long(n), notes.end(),
                       [](const Candidate& a, const Candidate& b) { return a.note.time_s < b.note.time_s; });
  }
  // A hit is named once: of two notes of a group within min_interval_s, the later goes (the
  // hi-hats only where they were named again).
  std::array<double, dsp::kGroupCount> last_s;
  last_s.fill(-std::numeric_limits<double>::infinity());
  kept = 0;
  for (const Candidate& c : notes) {
    const bool thinned = c.group == kCymbals || (c.group == kHiHats && use == MetalNamerUse::All);
    if (thinned) {
      if (c.note.time_s - last_s[size_t(c.group)] < min_interval_s) {
        ++result.merged;
        continue;
      }
      last_s[size_t(c.group)] = c.note.time_s;
    }
    notes[kept++] = c;
  }
  notes.resize(kept);
  result.added = added.size();
  return result;
}

}  // namespace vdrum::transcribe
