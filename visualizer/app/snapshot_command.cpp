// vdrum-visualizer snapshot IN.mid --at 12.5 -o frame.png [--size WxH] [--camera ...]
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "commands.hpp"
#include "render_job.hpp"
#include "vdrum/media/atomic_output.hpp"
#include "vdrum/media/png_writer.hpp"
#include "vdrum/render/gl_context.hpp"
#include "vdrum/render/renderer.hpp"

namespace vdrum::app {

void register_snapshot(CLI::App& app) {
  struct Args {
    std::string input, output;
    double at_s = 0.0;
    PictureOptions picture;
    DrummerOptions drummer;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("snapshot", "Render one frame of a MIDI drum track to a PNG file");
  cmd->add_option("input", a->input, "Standard MIDI File")->required()->check(CLI::ExistingFile);
  cmd->add_option("--at", a->at_s, "Song time in seconds")->required()->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", a->output, "OUT.png")->required();
  cmd->add_flag("-q,--quiet", a->quiet, "No messages");
  a->picture.add_to(*cmd);
  a->drummer.add_to(*cmd);
  cmd->callback([a] {
    a->picture.resolve();
    { media::AtomicOutput probe(a->output); }  // an unwritable path fails before any work
    const anim::Animation anim = plan_song(a->input, a->drummer, a->quiet);
    render::OffscreenContext ctx;
    const render::DrummerScene scene(anim.kit(), anim.poses().skeleton);
    render::RenderOptions ro;
    ro.samples = a->picture.samples;
    ro.fxaa = a->picture.samples == 0;
    render::Renderer renderer(scene, ro);
    renderer.set_offscreen_size(a->picture.width, a->picture.height);
    const render::CameraDirector director = make_director(anim, a->picture.camera);
    anim::Frame frame;
    anim.sample(a->at_s, frame);
    std::vector<render::DrawItem> items;
    scene.pose(frame, items);
    renderer.draw_offscreen(items, director.at(a->at_s));
    std::vector<uint8_t> rgb(static_cast<size_t>(a->picture.width) * a->picture.height * 3);
    renderer.read_rgb(rgb.data());
    media::write_png(a->output, rgb.data(), a->picture.width, a->picture.height);
    if (!a->quiet) std::fprintf(stderr, "vdrum-visualizer: wrote %s (%dx%d at %.3f s)\n", a->output.c_str(),
                                a->picture.width, a->picture.height, a->at_s);
  });
}

}  // namespace vdrum::app
