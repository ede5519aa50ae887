// vdrum-visualizer: the drummer. Reads MIDI, never links the recogniser.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "vdrum/smf.hpp"

namespace vdrum::app {

void DrummerOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--kit", kit_path, "Kit file (TOML; default: the shipped right-handed kit)")->check(CLI::ExistingFile);
  cmd.add_option("--poses", poses_path, "Pose set file (TOML; default: the shipped pose set)")->check(CLI::ExistingFile);
}

anim::Animation plan_song(const std::string& midi_path, const DrummerOptions& opt, bool quiet) {
  const MidiSong song = read_smf(midi_path);
  const anim::Drummer drummer = anim::load_drummer(opt.kit_path, opt.poses_path);
  anim::Animation a = anim::Animation::plan(drummer, song.notes);
  if (!quiet)
    for (const std::string& line : a.report().lines()) std::fprintf(stderr, "vdrum-visualizer: warning: %s\n", line.c_str());
  return a;
}

}  // namespace vdrum::app

int main(int argc, char** argv) {
  CLI::App app{"vdrum-visualizer: a 3D drummer that plays MIDI drum tracks"};
  app.require_subcommand(1);
  using Register = void (*)(CLI::App&);
  constexpr Register kCommands[] = {vdrum::app::register_export, vdrum::app::register_render, vdrum::app::register_snapshot,
                                    vdrum::app::register_video, vdrum::app::register_play, vdrum::app::register_live};
  for (Register r : kCommands) r(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "vdrum-visualizer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vdrum-visualizer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
