#include "render_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <malloc.h>
#include <unistd.h>

#include "vdrum/media/atomic_output.hpp"
#include "vdrum/media/audio_file.hpp"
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
  render::OffscreenContext ctx;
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
    enc = std::make_unique<media::VideoEncoder>(out->temp_path(), job.output, vo);
  }
  if (!job.quiet)
    std::fprintf(stderr, "vdrum-visualizer: rendering %ld frames (%.1f s at %d fps, %dx%d, %s camera) to %s\n", frames,
                 duration, job.fps, job.picture.width, job.picture.height, job.picture.camera.c_str(),
                 out ? job.output.c_str() : job.png_dir.c_str());

  std::vector<uint8_t> rgb(enc ? 0 : static_cast<size_t>(job.picture.width) * job.picture.height * 3);
  std::vector<render::DrawItem> items;
  anim::Frame frame;
  Progress progress(frames, duration, job.quiet);
  char name[64];
  for (long i = 0; i < frames; ++i) {
    if (media::interrupted()) throw std::runtime_error("interrupted: no output written");
    const double t = static_cast<double>(i) / job.fps;
    a.sample(t, frame);
    scene.pose(frame, items);
    renderer.draw_offscreen(items, director.at(t));
    if (enc) {  // read straight into the encoder's next free buffer; its thread feeds ffmpeg
      uint8_t* buf = enc->frame_buffer();
      renderer.yuv420() ? renderer.read_yuv420(buf) : renderer.read_rgb(buf);
      enc->submit_frame();
    } else {
      renderer.read_rgb(rgb.data());
      std::snprintf(name, sizeof name, "frame_%06ld.png", i + 1);
      media::write_png((fs::path(job.png_dir) / name).string(), rgb.data(), job.picture.width, job.picture.height);
    }
    progress.frame(i + 1);
  }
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
