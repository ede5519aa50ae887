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
    // The group by all five sounds (which metal sounded), the name by the enabled ones.
    std::array<float, 2> likeliest{0.f, 0.f};
    std::array<int, 2> best_enabled{-1, -1};
    for (int s = 0; s < MetalNamer::kSoundCount; ++s) {
      const auto g = size_t(s < MetalNamer::kHiHatSounds ? 0 : 1);
      likeliest[g] = std::max(likeliest[g], p[size_t(s)]);
      if (enabled[size_t(MetalNamer::kSounds[size_t(s)])] && (best_enabled[g] < 0 || p[size_t(s)] > p[size_t(best_enabled[g])]))
        best_enabled[g] = s;
    }
    const int own = c.group == kHiHats ? 0 : 1, other = 1 - own;
    const bool heard_other = likeliest[size_t(other)] > likeliest[size_t(own)] + kMetalGroupMargin;
    if (use == MetalNamerUse::KeepHiHats) {
      const int cymbal_sound = best_enabled[1];
      if (own == 0) {
        // Closed or open: the namer's likelier of the two; a pedal hi-hat is left as it is.
        const auto hat = p[1] > p[0] ? dsp::DrumClass::HiHatOpen : dsp::DrumClass::HiHatClosed;
        const bool open_or_closed = c.drum_class == int(dsp::DrumClass::HiHatClosed) || c.drum_class == int(dsp::DrumClass::HiHatOpen);
        if (open_or_closed && enabled[size_t(hat)] && int(hat) != c.drum_class) {
          ++result.renamed;
          name_as(c, hat);
        }
        if (heard_other && cymbal_sound >= 0) {
          added.push_back(c);
          name_as(added.back(), MetalNamer::kSounds[size_t(cymbal_sound)]);
        }
      } else if (heard_other) {  // a hi-hat heard as a cymbal
        drop[i] = true;
        ++result.dropped;
      } else if (cymbal_sound >= 0) {
        const dsp::DrumClass cymbal = MetalNamer::kSounds[size_t(cymbal_sound)];
        if (int(cymbal) != c.drum_class) ++result.renamed;
        name_as(c, cymbal);
      }
      continue;
    }
    const int group = heard_other ? other : own;
    if (best_enabled[size_t(group)] < 0) continue;  // none of the group's sounds is enabled: left as it is
    const dsp::DrumClass sound = MetalNamer::kSounds[size_t(best_enabled[size_t(group)])];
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
