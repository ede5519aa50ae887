#include "render_job.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <vector>

#include <malloc.h>
#include <unistd.h>

#include "vdrum/media/atomic_output.hpp"
#include "vdrum/media/audio_file.hpp"
#include "vdrum/media/frame_reorder.hpp"
#include "vdrum/media/playback_sync.hpp"
#include "vdrum/media/png_writer.hpp"
#include "vdrum/media/video_encoder.hpp"
#include "vdrum/render/gl_context.hpp"
#include "vdrum/render/renderer.hpp"
#include "vdrum/render/scene.hpp"

namespace vdrum::app {

void PictureOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--size", size, "Picture size WIDTHxHEIGHT")->default_val(size);
  cmd.add_option("--camera", camera, "auto (cuts on the music's phrases), front, drummer, overhead or side")
      ->default_val(camera);
  cmd.add_option("--samples", samples, "Anti-aliasing: 0 = FXAA (fast), 1 = none, 2 to 16 = MSAA samples per pixel")->default_val(samples)->check(CLI::Range(0, 16));
}

void VideoJob::add_to(CLI::App& cmd) {
  cmd.add_option("--fps", fps, "Frames per second")->default_val(30)->check(CLI::Range(1, 240));
  cmd.add_option("--duration", max_duration_s, "Render at most this many seconds")->check(CLI::PositiveNumber);
  cmd.add_option("--render-threads", render_threads,
                 "Frames drawn at once by Mesa's software rasteriser, 1 or 2 (0: 2 on a machine of two cores or more)")
      ->default_val(render_threads)
      ->check(CLI::Range(0, 2));
  cmd.add_flag("-q,--quiet", quiet, "No progress output");
}

void PictureOptions::resolve() {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 ||
      w > 7680 || h > 4320)
    throw std::runtime_error("--size " + size + ": expected WIDTHxHEIGHT between 16x16 and 7680x4320");
  if (w % 2 || h % 2) throw std::runtime_error("--size " + size + ": width and height must be even (H.264 4:2:0)");
  width = w;
  height = h;
  if (camera != "auto" && !render::parse_preset(camera))
    throw std::runtime_error("--camera " + camera + ": expected auto, front, drummer, overhead or side");
}

render::CameraDirector make_director(const anim::Animation& a, const std::string& camera) {
  const glm::vec3 centre = render::DrummerScene::kit_centre_of(a.kit());
  if (camera == "auto") return render::CameraDirector(a.hits(), centre, a.duration_s());
  return render::CameraDirector(*render::parse_preset(camera), centre);
}

double video_duration_s(const anim::Animation& a, const std::string& audio, double max_s) {
  double d = audio.empty() ? a.duration_s() + 1.0 : media::probe_audio(audio).duration_s();
  if (max_s > 0) d = std::min(d, max_s);
  return d;
}

namespace {

class Progress {
 public:
  Progress(long total, double duration_s, bool quiet)
      : total_(total), duration_s_(duration_s), quiet_(quiet), tty_(isatty(2)), start_(media::monotonic_s()) {}
  void frame(long done) {
    if (quiet_) return;
    const double now = media::monotonic_s();
    const int pct = static_cast<int>(100 * done / std::max(total_, 1L));
    if (done != total_ && (tty_ ? now - last_ < 0.25 : pct < next_pct_)) return;
    last_ = now;
    next_pct_ = pct / 10 * 10 + 10;
    const double el = std::max(now - start_, 1e-6);
    const double fps = static_cast<double>(done) / el;
    const double speed = duration_s_ * static_cast<double>(done) / static_cast<double>(std::max(total_, 1L)) / el;
    const double eta = fps > 0 ? static_cast<double>(total_ - done) / fps : 0.0;
    std::fprintf(stderr, "%svdrum-visualizer: frame %ld/%ld (%d%%), %.1f fps, %.2fx real time, %.0f s left%s",
                 tty_ ? "\r" : "", done, total_, pct, fps, speed, eta, tty_ ? "   " : "\n");
    if (tty_ && done == total_) std::fputc('\n', stderr);
  }
  double elapsed_s() const { return media::monotonic_s() - start_; }

 private:
  long total_;
  double duration_s_;
  bool quiet_, tty_;
  double start_, last_ = 0.0;
  int next_pct_ = 0;
};

}  // namespace

void check_video_job(const VideoJob& job) {
  if (job.output.empty() == job.png_dir.empty()) throw std::runtime_error("give either -o OUT.mp4 or --png-dir DIR");
  static const char* const kPresets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                         "medium", "slow", "slower", "veryslow"};
  if (std::find(std::begin(kPresets), std::end(kPresets), job.x264_preset) == std::end(kPresets))
    throw std::runtime_error("--x264-preset " + job.x264_preset + ": expected ultrafast, superfast, veryfast, faster, fast, medium, slow, slower or veryslow");
  if (job.fps < 1 || job.fps > 240) throw std::runtime_error("--fps " + std::to_string(job.fps) + ": expected 1 to 240");
  if (!job.output.empty() && media::container_for(job.output).empty())
    throw std::runtime_error(job.output + ": unsupported video file type (use .mp4, .mkv or .mov)");
  if (!job.audio.empty()) media::probe_audio(job.audio);
  if (!job.output.empty()) media::AtomicOutput probe(job.output);
}

namespace {

int render_thread_count(int asked) {
  if (asked > 0) return asked;
  return std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

bool software_rasteriser(const render::OffscreenContext& ctx) {
  const std::string name = ctx.renderer_name();
  return name.rfind("llvmpipe", 0) == 0 || name.rfind("softpipe", 0) == 0;
}

}  // namespace

void render_video(const anim::Animation& a, const VideoJob& job) {
  namespace fs = std::filesystem;
  check_video_job(job);
  const double duration = video_duration_s(a, job.audio, job.max_duration_s);  // checks the audio
  const long frames = std::max(1L, std::lround(duration * job.fps));

  std::unique_ptr<media::AtomicOutput> out;
  if (!job.output.empty()) out = std::make_unique<media::AtomicOutput>(job.output);  // unwritable: fails now
  if (!job.png_dir.empty()) {
    std::error_code ec;
    fs::create_directories(job.png_dir, ec);
    if (!fs::is_directory(job.png_dir)) throw std::runtime_error(job.png_dir + ": cannot create the directory");
  }

  // llvmpipe allocates and frees frame-sized buffers every frame; by default glibc gives them back
  // to the kernel each time and every page faults in again (zeroed): a fifth of the CPU time. Keep
  // the memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  // With Mesa's software rasteriser, two frames at once, each with half the cores: on two cores,
  // each rasterised on the thread that draws it, as llvmpipe's own threads leave cores idle while
  // a frame is set up and read back. Its rasteriser serves one display, so the second frame goes
  // to Mesa's software device (a display of its own). A GPU draws one frame at a time. A user's
  // LP_NUM_THREADS stands.
  int threads = static_cast<int>(std::min<long>(render_thread_count(job.render_threads), frames));
  if (threads > 1) {
    const unsigned cores = std::thread::hardware_concurrency();
    setenv("LP_NUM_THREADS", std::to_string(cores >= 4 ? cores / 2 - 1 : 0).c_str(), 0);
  }
  render::OffscreenContext ctx;
  if (!software_rasteriser(ctx)) threads = 1;
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  render::RenderOptions ro;
  ro.samples = job.picture.samples;
  ro.fxaa = job.picture.samples == 0;
  ro.yuv420 = static_cast<bool>(out);  // the video's frames as YUV 4:2:0 where the size allows; PNGs RGB
  render::Renderer renderer(scene, ro);
  renderer.set_offscreen_size(job.picture.width, job.picture.height);
  const render::CameraDirector director = make_director(a, job.picture.camera);

  std::unique_ptr<media::VideoEncoder> enc;
  if (out) {
    media::VideoOptions vo;
    vo.width = job.picture.width;
    vo.height = job.picture.height;
    vo.fps = job.fps;
    vo.audio_path = job.audio;
    vo.duration_s = static_cast<double>(frames) / job.fps;
    vo.x264_preset = job.x264_preset;
    vo.yuv420_input = renderer.yuv420();
    vo.threads = threads > 1 ? 1 : 0;  // the cores are busy drawing: x264 on one thread spends a fifth less CPU
    enc = std::make_unique<media::VideoEncoder>(out->temp_path(), job.output, vo);
  }
  if (!job.quiet)
    std::fprintf(stderr, "vdrum-visualizer: rendering %ld frames (%.1f s at %d fps, %dx%d, %s camera) to %s\n", frames,
                 duration, job.fps, job.picture.width, job.picture.height, job.picture.camera.c_str(),
                 out ? job.output.c_str() : job.png_dir.c_str());

  Progress progress(frames, duration, job.quiet);
  // Each thread takes the next frame nobody has taken, draws it and reads it back into its slot
  // (the drawing happens there); the frames go to the encoder in order, or their PNGs are counted.
  const size_t bytes = enc ? enc->frame_bytes() : static_cast<size_t>(job.picture.width) * job.picture.height * 3;
  media::FrameReorder reorder(static_cast<size_t>(2 * threads), bytes, [&](long i, const uint8_t* picture) {
    if (enc) enc->write_frame(picture);
    progress.frame(i + 1);
  });
  std::atomic<long> next_frame{0};
  auto draw_frames = [&](render::Renderer& r) {
    std::vector<render::DrawItem> items;
    anim::Frame frame;
    char name[64];
    for (long i; (i = next_frame++) < frames;) {
      if (media::interrupted()) throw std::runtime_error("interrupted: no output written");
      uint8_t* picture = reorder.slot(i);
      if (!picture) return;
      const double t = static_cast<double>(i) / job.fps;
      a.sample(t, frame);
      scene.pose(frame, items);
      r.draw_offscreen(items, director.at(t));
      if (enc) {
        r.yuv420() ? r.read_yuv420(picture) : r.read_rgb(picture);
      } else {
        r.read_rgb(picture);
        std::snprintf(name, sizeof name, "frame_%06ld.png", i + 1);
        media::write_png((fs::path(job.png_dir) / name).string(), picture, job.picture.width, job.picture.height);
      }
      reorder.done(i);
    }
  };
  auto guarded = [&](render::Renderer& r) {
    try {
      draw_frames(r);
    } catch (...) {
      reorder.stop(std::current_exception());
    }
  };
  std::thread helper;
  if (threads > 1)
    helper = std::thread([&] {
      std::unique_ptr<render::OffscreenContext> helper_ctx;
      std::unique_ptr<render::Renderer> r;
      try {  // without the second display, the first draws every frame
        helper_ctx = std::make_unique<render::OffscreenContext>(render::OffscreenContext::Display::SoftwareDevice);
        r = std::make_unique<render::Renderer>(scene, ro);
        r->set_offscreen_size(job.picture.width, job.picture.height);
        if (r->yuv420() != renderer.yuv420()) throw render::GlError("the second context makes other pictures");
      } catch (const render::GlError& e) {
        if (!job.quiet) std::fprintf(stderr, "vdrum-visualizer: drawing on one thread (%s)\n", e.what());
        return;
      }
      guarded(*r);
    });
  guarded(renderer);
  if (helper.joinable()) helper.join();
  reorder.rethrow();
  if (enc) {
    enc->finish();
    out->commit();
  }
  if (!job.quiet)
    std::fprintf(stderr, "vdrum-visualizer: wrote %s (%ld frames in %.1f s: %.2fx real time)\n",
                 out ? job.output.c_str() : job.png_dir.c_str(), frames, progress.elapsed_s(),
                 duration / std::max(progress.elapsed_s(), 1e-6));
}

}  // namespace vdrum::app
