#pragma once
// Subcommands of vdrum-visualizer. To add one: write NAME_command.cpp defining
// register_NAME(CLI::App&) (it adds a subcommand whose callback does the work and throws
// std::exception on failure), declare it here, list it in kCommands in main.cpp and in CMakeLists.txt.
#include <CLI/CLI.hpp>

#include <string>

#include "vdrum/animation/animation.hpp"

namespace vdrum::app {

void register_export(CLI::App& app);
void register_render(CLI::App& app);    // render_command.cpp
void register_snapshot(CLI::App& app);  // snapshot_command.cpp
void register_video(CLI::App& app);     // video_command.cpp
void register_play(CLI::App& app);      // play_command.cpp
void register_live(CLI::App& app);      // live_command.cpp

// Shared by subcommands: the --kit and --poses options, and loading a song into a plan.
struct DrummerOptions {
  std::string kit_path, poses_path;
  void add_to(CLI::App& cmd);
};
// Reads the MIDI file, plans it and prints the plan's report lines to stderr as warnings.
anim::Animation plan_song(const std::string& midi_path, const DrummerOptions& opt, bool quiet);

}  // namespace vdrum::app
