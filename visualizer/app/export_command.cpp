// vdrum-visualizer export IN.mid -o OUT.glb|OUT.gltf|OUT.bvh [--kit FILE] [--poses FILE] [--fps N]
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "vdrum/animation/export.hpp"

namespace vdrum::app {
namespace {

struct ExportArgs {
  std::string input, output;
  DrummerOptions drummer;
  double fps = 60.0;
  bool no_meshes = false, quiet = false;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void run(const ExportArgs& a) {
  const bool glb = ends_with(a.output, ".glb"), gltf = ends_with(a.output, ".gltf"), bvh = ends_with(a.output, ".bvh");
  if (!glb && !gltf && !bvh) throw std::runtime_error(a.output + ": unknown output type (use .glb, .gltf or .bvh)");
  const anim::Animation anim = plan_song(a.input, a.drummer, a.quiet);
  if (bvh) anim::write_bvh(anim, a.output, a.fps);
  else anim::write_gltf(anim, a.output, glb, {a.fps, !a.no_meshes});
  if (!a.quiet) std::fprintf(stderr, "vdrum-visualizer: wrote %s (%.1f s, %zu hits)\n", a.output.c_str(), anim.duration_s(), anim.hits().size());
}

}  // namespace

void register_export(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "Plan a MIDI drum track and write the animation as glTF 2.0 or BVH");
  cmd->add_option("input", args->input, "Standard MIDI File")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "OUT.glb, OUT.gltf or OUT.bvh")->required();
  args->drummer.add_to(*cmd);
  cmd->add_option("--fps", args->fps, "Samples per second (key frames are also sampled exactly)")->check(CLI::Range(1.0, 1000.0));
  cmd->add_flag("--no-meshes", args->no_meshes, "glTF: nodes and animation only");
  cmd->add_flag("-q,--quiet", args->quiet, "No warnings or summary");
  cmd->callback([args] { run(*args); });
}

}  // namespace vdrum::app
