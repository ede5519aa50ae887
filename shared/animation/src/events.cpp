#include "vdrum/animation/events.hpp"

#include <algorithm>
#include <cstdio>

namespace vdrum::anim {

std::vector<AnimEvent> make_events(const Kit& kit, const std::vector<NoteEvent>& notes, PlanReport& report,
                                   double window_s) {
  std::vector<AnimEvent> out;
  out.reserve(notes.size());
  report.notes_in += static_cast<int>(notes.size());
  for (const NoteEvent& n : notes) {
    if (n.channel != kGmDrumChannel) {
      ++report.notes_other_channels;
      continue;
    }
    const auto e = kit.gm_event(n.note);
    if (!e || n.velocity == 0 || !(n.time_s >= 0.0) || n.time_s > 1e6) {
      ++report.notes_unplayable;
      continue;
    }
    out.push_back({n.time_s, *e, std::min(1.0f, n.velocity / 127.0f)});
  }
  std::stable_sort(out.begin(), out.end(), [](const AnimEvent& a, const AnimEvent& b) { return a.time_s < b.time_s; });
  // The same event again within the window is one stroke: keep the first, at the louder velocity.
  std::vector<AnimEvent> kept;
  kept.reserve(out.size());
  for (const AnimEvent& ev : out) {
    bool dup = false;
    for (auto it = kept.rbegin(); it != kept.rend() && ev.time_s - it->time_s <= window_s; ++it)
      if (it->event == ev.event) {
        it->velocity = std::max(it->velocity, ev.velocity);
        dup = true;
        break;
      }
    if (dup) ++report.duplicates_removed;
    else kept.push_back(ev);
  }
  return kept;
}

std::vector<std::string> PlanReport::lines() const {
  std::vector<std::string> l;
  char buf[256];
  if (notes_other_channels)
    l.push_back(std::to_string(notes_other_channels) + " notes not on the drum channel (10) ignored");
  if (notes_unplayable) l.push_back(std::to_string(notes_unplayable) + " drum notes with no piece on this kit ignored");
  if (duplicates_removed) l.push_back(std::to_string(duplicates_removed) + " double notes merged");
  for (const Item& i : chord_dropped) {
    std::snprintf(buf, sizeof buf, "%.3f s: %s not played by a hand: %s", i.time_s,
                  std::string(drum_event_name(i.event)).c_str(), i.what.c_str());
    l.emplace_back(buf);
  }
  for (const Item& i : too_fast) {
    std::snprintf(buf, sizeof buf, "%.3f s: %s faster than a human: %s", i.time_s,
                  std::string(drum_event_name(i.event)).c_str(), i.what.c_str());
    l.emplace_back(buf);
  }
  for (const Item& i : collisions) {
    std::snprintf(buf, sizeof buf, "%.3f s: the hands collide: %s", i.time_s, i.what.c_str());
    l.emplace_back(buf);
  }
  return l;
}

}  // namespace vdrum::anim
