#pragma once
#include <mutex>

namespace vdrum::dsp {
// FFTW's planner is not thread-safe, and hosts may init several instances at once: every plan
// made or destroyed holds this.
std::mutex& fftw_planner_mutex();
}  // namespace vdrum::dsp
