// A rendered frame at a note's time shows the stick on the drum head (the beater on the kick),
// and a frame between notes does not. Checked in the ID and depth buffers of the real renderer
// under Mesa (EGL surfaceless), against the animation's own strike points.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render_fixture.hpp"
#include "vdrum/render/director.hpp"
#include "vdrum/render/floor_cover.hpp"

using namespace vdrum;
using vdrum::render::ObjectId;
using vdrum::test::drum_note;

namespace {

const std::set<uint8_t> kSticks{static_cast<uint8_t>(ObjectId::LeftStick), static_cast<uint8_t>(ObjectId::RightStick)};

// A close camera looking down at p from above and in front-right, where no other piece is in the way.
render::Camera look_at(glm::vec3 p, glm::vec3 from_offset) {
  render::Camera c;
  c.target = p;
  c.eye = p + from_offset;
  c.fov_y_deg = 24.0f;
  c.near_m = 0.05f;
  c.far_m = 10.0f;
  return c;
}

struct Case {
  const char* name;
  int note;
  KitPiece piece;
  glm::vec3 offset;  // camera position relative to the strike point
};

}  // namespace

TEST_CASE("at a hand note's time the stick tip is on the playing surface - between notes it is up", "[render][contact]") {
  const Case cases[] = {
      {"snare", 38, KitPiece::Snare, {-0.30f, 0.85f, 0.50f}},
      {"closed hi-hat", 42, KitPiece::HiHat, {0.45f, 0.85f, 0.45f}},
      {"high tom", 48, KitPiece::TomHigh, {0.10f, 0.85f, 0.55f}},
      {"floor tom", 41, KitPiece::TomFloor, {-0.50f, 0.60f, -0.35f}},
      {"crash", 49, KitPiece::Crash, {0.45f, 0.85f, 0.35f}},
      {"ride", 51, KitPiece::Ride, {-0.55f, 0.85f, 0.30f}},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const std::vector<NoteEvent> notes{drum_note(1.0, c.note), drum_note(2.0, c.note)};
      const anim::Animation a = anim::Animation::plan(test::drummer(), notes);
      REQUIRE(a.hits().size() == 2);
      const anim::PlannedHit& hit = a.hits()[0];
      REQUIRE(hit.limb >= 0);
      const auto limb = static_cast<anim::Limb>(hit.limb);
      const glm::vec3 p = a.strike_point(limb, hit.event);
      test::IdRenderer r(a, 480, 360);
      const render::Camera cam = look_at(p, c.offset);
      const uint8_t surface = render::surface_id(c.piece);

      const test::IdPicture before = r.at(0.3, cam);
      const test::IdPicture on = r.at(hit.time_s, cam);
      const test::IdPicture off = r.at(1.5, cam);
      if (std::getenv("VDRUM_TEST_DUMP")) {
        on.dump(std::string("/tmp/contact_") + c.name + "_on.pgm");
        off.dump(std::string("/tmp/contact_") + c.name + "_off.pgm");
      }
      // The playing surface is visible around the strike point (else the test would prove
      // nothing); seen before the first hit, when cymbals are still.
      INFO(c.name);
      CHECK(before.nearest(p, {surface}, 6) < 0.01f);
      // At the note: a stick pixel within 1.5 cm of the strike point, in 3D.
      CHECK(on.nearest(p, kSticks, 12) < 0.015f);
      // Between the notes: no stick anywhere near it.
      CHECK(off.nearest(p, kSticks, 40) > 0.06f);
    }
  }
}

TEST_CASE("at a kick note's time the beater is on the kick's head - between kicks it is back", "[render][contact]") {
  const std::vector<NoteEvent> notes{drum_note(1.0, 36), drum_note(2.0, 36)};
  const anim::Animation a = anim::Animation::plan(test::drummer(), notes);
  const glm::vec3 head = a.kit().event(DrumEvent::Bass).hit_world;
  test::IdRenderer r(a, 480, 360);
  // From low on the drummer's right, under the floor tom, looking across the batter head.
  const render::Camera cam = look_at(head + glm::vec3(0, 0.0f, -0.03f), {-0.40f, -0.16f, -0.55f});
  const std::set<uint8_t> beater{static_cast<uint8_t>(ObjectId::Beater)};
  const test::IdPicture on = r.at(1.0, cam);
  const test::IdPicture off = r.at(1.5, cam);
  if (std::getenv("VDRUM_TEST_DUMP")) {
    on.dump("/tmp/contact_kick_on.pgm");
    off.dump("/tmp/contact_kick_off.pgm");
  }
  CHECK(on.nearest(head, beater, 30) < 0.015f);
  CHECK(off.nearest(head, beater, 30) > 0.06f);
}

TEST_CASE("the scene stays within the triangle budget and every part is drawn", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  CHECK(scene.triangle_count() <= 10000);  // llvmpipe draws ~10k triangles at 60 fps at 720p
  CHECK(scene.triangle_count() > 3000);
  // From the front, the picture shows the avatar, both sticks, the kit's shells and heads.
  test::IdRenderer r(a, 640, 360);
  const test::IdPicture pic = r.at(0.5, render::preset_camera(render::CameraPreset::Front, scene.kit_centre()));
  CHECK(pic.count(static_cast<uint8_t>(ObjectId::Body)) > 2000);
  CHECK(pic.count(static_cast<uint8_t>(ObjectId::Shell)) > 2000);
  CHECK(pic.count(render::surface_id(KitPiece::Crash)) > 200);
  CHECK(pic.count(render::surface_id(KitPiece::Ride)) > 200);
  CHECK(pic.count(static_cast<uint8_t>(ObjectId::LeftStick)) + pic.count(static_cast<uint8_t>(ObjectId::RightStick)) > 30);
}

TEST_CASE("the lit picture is a picture: a dark backdrop, a lit drummer, anti-aliased edges", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  test::IdRenderer r(a, 320, 180);
  const render::Camera cam = render::preset_camera(render::CameraPreset::Front, r.scene().kit_centre());
  anim::Frame f;
  a.sample(0.5, f);
  std::vector<render::DrawItem> items;
  r.scene().pose(f, items);
  r.renderer().draw_offscreen(items, cam);
  std::vector<uint8_t> rgb(320 * 180 * 3);
  r.renderer().read_rgb(rgb.data());
  auto lum = [&](int x, int y) { const uint8_t* p = &rgb[(y * 320 + x) * 3]; return (p[0] + p[1] + p[2]) / 3; };
  CHECK(lum(5, 5) < 40);  // top corner: the dark backdrop
  int bright = 0, mid = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 320; ++x) {
      const int l = lum(x, y);
      bright += l > 120;
      mid += l > 40 && l < 120;
    }
  CHECK(bright > 500);  // lit parts
  CHECK(mid > 2000);    // shading and edges, not flat colours
}

namespace {
// The lit picture (RGB, top row first) of the scene at t, from the front, with these options.
std::vector<uint8_t> lit_picture(const anim::Animation& a, const render::DrummerScene& scene, render::RenderOptions ro,
                                 int w, int h, double t) {
  render::Renderer r(scene, ro);
  r.set_offscreen_size(w, h);
  anim::Frame f;
  a.sample(t, f);
  std::vector<render::DrawItem> items;
  scene.pose(f, items);
  r.draw_offscreen(items, render::preset_camera(render::CameraPreset::Front, scene.kit_centre()));
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  r.read_rgb(rgb.data());
  return rgb;
}
render::RenderOptions aa(int samples, bool fxaa) {
  render::RenderOptions ro;
  ro.samples = samples;
  ro.fxaa = fxaa;
  return ro;
}
}  // namespace

TEST_CASE("the lit picture lines up with the ID pass with FXAA, MSAA and no anti-aliasing", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  constexpr int w = 320, h = 180;
  test::IdRenderer ids(a, w, h);
  const test::IdPicture pic = ids.at(0.5, render::preset_camera(render::CameraPreset::Front, ids.scene().kit_centre()));
  for (const auto& [name, ro] : {std::pair{"fxaa", aa(0, true)}, std::pair{"none", aa(1, false)}, std::pair{"msaa", aa(4, false)}}) {
    INFO(name);
    const std::vector<uint8_t> rgb = lit_picture(a, ids.scene(), ro, w, h, 0.5);
    int shell = 0, shell_red = 0, back = 0, back_dark = 0, flipped_red = 0;
    for (int i = 0; i < w * h; ++i) {
      const int r = rgb[i * 3], g = rgb[i * 3 + 1], b = rgb[i * 3 + 2];
      const int j = (h - 1 - i / w) * w + i % w;  // the same pixel in the picture upside down
      if (pic.ids[j] == static_cast<uint8_t>(ObjectId::Shell)) flipped_red += r > g + 30 && r > b + 30;
      if (pic.ids[i] == static_cast<uint8_t>(ObjectId::Shell)) {
        ++shell;
        shell_red += r > g + 30 && r > b + 30;  // the wine-red lacquer
      } else if (pic.ids[i] == static_cast<uint8_t>(ObjectId::Background)) {
        ++back;
        back_dark += (r + g + b) / 3 < 60;
      }
    }
    REQUIRE(shell > 500);
    REQUIRE(back > 5000);
    // Most of the shells' pixels are red (the rest are highlights, lugs' shadows, dark sides);
    // upside down, few would be.
    CHECK(shell_red > shell * 2 / 5);
    CHECK(flipped_red < shell_red / 3);
    CHECK(back_dark > back * 9 / 10);
  }
}

TEST_CASE("the backdrop copied in under the scene is the backdrop drawn behind it (MSAA draws it)", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  constexpr int w = 320, h = 180;
  test::IdRenderer ids(a, w, h);
  const test::IdPicture pic = ids.at(0.5, render::preset_camera(render::CameraPreset::Front, ids.scene().kit_centre()));
  const std::vector<uint8_t> copied = lit_picture(a, ids.scene(), aa(1, false), w, h, 0.5);
  const std::vector<uint8_t> drawn = lit_picture(a, ids.scene(), aa(4, false), w, h, 0.5);
  auto background = [&](int x, int y) {  // and its neighbours: no edge, which MSAA would blend
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = std::clamp(x + dx, 0, w - 1), v = std::clamp(y + dy, 0, h - 1);
        if (pic.ids[v * w + u] != static_cast<uint8_t>(ObjectId::Background)) return false;
      }
    return true;
  };
  int n = 0, worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!background(x, y)) continue;
      ++n;
      for (int c = 0; c < 3; ++c) {
        const size_t i = (static_cast<size_t>(y) * w + x) * 3 + c;
        worst = std::max(worst, std::abs(copied[i] - drawn[i]));
      }
    }
  REQUIRE(n > 5000);
  CHECK(worst <= 1);
  // And it is the backdrop, not black: brighter at the glow behind the kit than in the corner.
  const size_t corner = 0, glow = (static_cast<size_t>(h) * 45 / 100 * w + w / 2) * 3;
  CHECK(copied[corner] + copied[corner + 1] + copied[corner + 2] > 0);
  if (background(w / 2, h * 45 / 100)) CHECK(copied[glow + 1] > copied[corner + 1]);
}

TEST_CASE("shadows fall on the rug alone, in every pose of a song on every drum: the renderer's reach is the casters' own", "[render]") {
  test::gl();
  // Every drum and cymbal in turn, so that the arms reach every piece.
  const int kNotes[] = {36, 38, 42, 46, 44, 50, 47, 45, 43, 41, 49, 57, 51, 59, 53, 55, 52, 37, 40};
  std::vector<NoteEvent> notes;
  for (int i = 0; i < 60; ++i) notes.push_back(drum_note(0.5 + 0.23 * i, kNotes[i % std::size(kNotes)]));
  const anim::Animation a = anim::Animation::plan(test::drummer(), notes);
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  const render::Renderer r(scene);
  const glm::mat4 inv = glm::inverse(r.light_view_projection());
  auto world = [&](float z) {
    const glm::vec4 p = inv * glm::vec4(0.0f, 0.0f, z, 1.0f);
    return glm::vec3(p) / p.w;
  };
  const glm::vec3 ray = glm::normalize(world(1.0f) - world(-1.0f));  // the shadow camera's view: the key light's rays
  REQUIRE(ray.y < -0.1f);
  const render::MeshData& mesh = scene.mesh();
  anim::Frame f;
  std::vector<render::DrawItem> items;
  float farthest = 0.0f, worst_mismatch = 0.0f;
  for (double t = 0.0; t < a.duration_s(); t += 1.0 / 30.0) {
    a.sample(t, f);
    scene.pose(f, items);
    float here = 0.0f;  // every caster's every triangle corner, along the light's rays onto the floor
    for (const render::DrawItem& it : items) {
      if (!it.casts_shadow) continue;
      for (uint32_t i = it.first_index; i < it.first_index + it.index_count; ++i) {
        const glm::vec3 p = glm::vec3(it.model * glm::vec4(mesh.vertices[mesh.indices[i]].position, 1.0f));
        const glm::vec3 on_floor = p - ray * (p.y / ray.y);
        here = std::max(here, glm::length(glm::vec2(on_floor.x - render::kRugCentre.x, on_floor.z - render::kRugCentre.z)));
      }
    }
    worst_mismatch = std::max(worst_mismatch, std::abs(here - r.shadow_reach(items)));
    farthest = std::max(farthest, here);
  }
  CHECK(worst_mismatch < 1e-3f);
  // The rug is a polygon: its inscribed circle, less the shadow taps' filter.
  const float rug = render::rug_inscribed_radius_m() - 0.03f;
  INFO("shadows reach " << farthest << " m from the rug's centre; the rug's edge is at " << rug << " m");
  CHECK(farthest > 1.0f);  // not nothing: the kit's shadows spread over the rug
  CHECK(farthest < rug);   // so the floor around the rug is drawn unshadowed
}

// The RGB picture (top row first) of the song at time t from a camera preset, drawn by `r`
// (whose offscreen size is w x h).
std::vector<uint8_t> draw_picture(render::Renderer& r, const render::DrummerScene& scene, const anim::Animation& a,
                                  double t, render::CameraPreset preset, int w, int h) {
  anim::Frame f;
  a.sample(t, f);
  std::vector<render::DrawItem> items;
  scene.pose(f, items);
  r.draw_offscreen(items, render::preset_camera(preset, scene.kit_centre()));
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  r.read_rgb(rgb.data());
  return rgb;
}

// How two pictures of the same size differ, byte for byte.
struct PictureDifference {
  size_t bytes = 0, differ = 0, far = 0;  // far: more than 12 levels off
  int worst = 0;
  double mean = 0.0;
};
PictureDifference difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  REQUIRE(a.size() == b.size());
  PictureDifference d;
  d.bytes = a.size();
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const int e = std::abs(a[i] - b[i]);
    d.differ += e != 0;
    d.far += e > 12;
    d.worst = std::max(d.worst, e);
    sum += e;
  }
  d.mean = sum / static_cast<double>(std::max<size_t>(a.size(), 1));
  return d;
}

// The picture drawn with the default options and with `reference`, from every preset at three
// moments of a song (crash, snare, floor tom), 320x180 RGB: how they differ, handed to `compare`.
template <class Compare>
void compare_with_reference(const render::RenderOptions& reference, Compare compare) {
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(0.5, 49), drum_note(1.0, 38), drum_note(1.5, 43)});
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  constexpr int w = 320, h = 180;
  for (double t : {0.5, 1.0, 1.5}) {
    for (int p = 0; p < render::kCameraPresetCount; ++p) {
      const auto preset = static_cast<render::CameraPreset>(p);
      INFO("t " << t << ", " << render::preset_name(preset));
      render::Renderer fast(scene), slow(scene, reference);
      fast.set_offscreen_size(w, h);
      slow.set_offscreen_size(w, h);
      compare(difference(draw_picture(fast, scene, a, t, preset, w, h), draw_picture(slow, scene, a, t, preset, w, h)));
    }
  }
}

TEST_CASE("the floor drawn without the shadow map where no shadow reaches is the floor drawn with it", "[render]") {
  test::gl();
  render::RenderOptions exact;
  exact.shadow_whole_floor = true;
  compare_with_reference(exact, [](const PictureDifference& d) {
    // The same but for a filtered tap's rounding (measured: one byte, one level, overhead).
    CHECK(d.differ <= d.bytes / 3000);
    CHECK(d.worst <= 1);
  });
}

TEST_CASE("the dull materials lit per vertex look as they do lit per pixel", "[render]") {
  test::gl();
  render::RenderOptions reference;
  reference.light_every_pixel = true;
  compare_with_reference(reference, [](const PictureDifference& d) {
    // Measured: a mean of 0.09-0.41 levels, 0.1-0.7% of the bytes more than 12 levels off (the
    // broad highlights, which per vertex lose their peaks). With half their key light, 15 of the 36
    // checks fail.
    CHECK(d.mean < 0.8);
    CHECK(d.far < d.bytes * 15 / 1000);
  });
}

TEST_CASE("FXAA softens edges and leaves flat areas as they are", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  constexpr int w = 480, h = 270;
  const std::vector<uint8_t> plain = lit_picture(a, scene, aa(1, false), w, h, 0.5);
  const std::vector<uint8_t> fxaa = lit_picture(a, scene, aa(0, true), w, h, 0.5);
  auto lum = [&](const std::vector<uint8_t>& p, int x, int y) {
    const uint8_t* q = &p[(static_cast<size_t>(y) * w + x) * 3];
    return (q[0] * 299 + q[1] * 587 + q[2] * 114) / 1000.0;
  };
  // Edge energy: the sum of squared steps between neighbours; anti-aliasing spreads hard steps.
  auto energy = [&](const std::vector<uint8_t>& p) {
    double e = 0;
    for (int y = 0; y + 1 < h; ++y)
      for (int x = 0; x + 1 < w; ++x) {
        const double c = lum(p, x, y), dx = lum(p, x + 1, y) - c, dy = lum(p, x, y + 1) - c;
        e += dx * dx + dy * dy;
      }
    return e;
  };
  int same = 0;
  double mean_plain = 0, mean_fxaa = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      same += std::abs(lum(plain, x, y) - lum(fxaa, x, y)) < 1.0;
      mean_plain += lum(plain, x, y);
      mean_fxaa += lum(fxaa, x, y);
    }
  CHECK(energy(fxaa) < 0.85 * energy(plain));
  CHECK(same > w * h * 7 / 10);                                  // flat areas untouched
  CHECK(std::abs(mean_fxaa - mean_plain) < 0.02 * mean_plain);   // no overall blur or shift of tone
}

namespace {
// BT.709 limited range ("tv") from 8-bit R'G'B', as ffmpeg decodes a tagged video.
struct Ycc {
  double y, cb, cr;
};
Ycc bt709_tv(double r, double g, double b) {
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  return {16.0 + 219.0 * y / 255.0, 128.0 + 224.0 * (b - y) / 1.8556 / 255.0, 128.0 + 224.0 * (r - y) / 1.5748 / 255.0};
}
}  // namespace

TEST_CASE("the video's YUV 4:2:0 picture is the RGB picture in BT.709 limited range, top row first", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  constexpr int w = 320, h = 180;
  for (const auto& [name, samples] : {std::pair{"fxaa", 0}, std::pair{"msaa", 4}}) {
    INFO(name);
    render::RenderOptions ro = aa(samples, samples == 0);
    ro.yuv420 = true;
    render::Renderer r(scene, ro);
    r.set_offscreen_size(w, h);
    REQUIRE(r.yuv420());
    anim::Frame f;
    a.sample(0.5, f);
    std::vector<render::DrawItem> items;
    scene.pose(f, items);
    r.draw_offscreen(items, render::preset_camera(render::CameraPreset::Front, scene.kit_centre()));
    std::vector<uint8_t> yuv(w * h * 3 / 2), rgb(w * h * 3);
    r.read_yuv420(yuv.data());
    r.read_rgb(rgb.data());  // the RGB picture of the same frame (its own FXAA pass)
    auto at = [&](int x, int y) {
      const uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      return bt709_tv(p[0], p[1], p[2]);
    };
    double y_err = 0, y_err_flipped = 0, c_err = 0;
    int y_far = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double d = std::abs(yuv[y * w + x] - at(x, y).y);
        y_err += d;
        y_far += d > 6;
        y_err_flipped += std::abs(yuv[y * w + x] - at(x, h - 1 - y).y);
      }
    const uint8_t* u = &yuv[w * h];
    const uint8_t* v = u + w * h / 4;
    int red_blocks = 0;
    for (int y = 0; y < h / 2; ++y)
      for (int x = 0; x < w / 2; ++x) {
        double cb = 0, cr = 0;  // the 2x2 block's mean
        for (int k = 0; k < 4; ++k) {
          const Ycc c = at(2 * x + k % 2, 2 * y + k / 2);
          cb += c.cb / 4;
          cr += c.cr / 4;
        }
        c_err += std::abs(u[y * w / 2 + x] - cb) + std::abs(v[y * w / 2 + x] - cr);
        red_blocks += v[y * w / 2 + x] > 160;  // the wine-red shells: Cr well above neutral
      }
    y_err /= w * h;
    y_err_flipped /= w * h;
    c_err /= w * h / 2;
    CHECK(y_err < 1.5);              // FXAA on luma alone differs from FXAA on RGB only at edges
    CHECK(y_far < w * h / 20);      // (edges are a few percent of a small picture)
    CHECK(y_err_flipped > 4 * y_err);
    CHECK(c_err < 1.5);
    CHECK(red_blocks > 200);
  }
  // A size the YUV pass does not fit: RGB only.
  render::RenderOptions ro;
  ro.yuv420 = true;
  render::Renderer r(scene, ro);
  r.set_offscreen_size(322, 180);
  CHECK_FALSE(r.yuv420());
  CHECK_THROWS_AS(r.read_yuv420(nullptr), render::GlError);
}

TEST_CASE("the rows said to be the floor's show no backdrop, from every camera preset and the director's shots", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38), drum_note(30.0, 49)});
  constexpr int w = 320, h = 180;
  test::IdRenderer ids(a, w, h);
  std::vector<render::Camera> cams;
  for (int p = 0; p < render::kCameraPresetCount; ++p)
    cams.push_back(render::preset_camera(static_cast<render::CameraPreset>(p), ids.scene().kit_centre()));
  const render::CameraDirector director(a.hits(), ids.scene().kit_centre(), a.duration_s());
  for (double t = 0.0; t < a.duration_s(); t += 1.3) cams.push_back(director.at(t));
  int covered_rows = 0, open_rows = 0;
  for (const render::Camera& cam : cams) {
    const test::IdPicture pic = ids.at(0.5, cam);
    const render::RowSpan rows = render::rows_covered_by_floor(ids.scene().floor_outline(), pic.vp, cam.eye, h);
    for (int gl_row = 0; gl_row < h; ++gl_row) {
      const int y = h - 1 - gl_row;  // the ID picture is top row first
      int backdrop = 0;
      for (int x = 0; x < w; ++x) backdrop += pic.ids[y * w + x] == static_cast<uint8_t>(ObjectId::Background);
      if (gl_row >= rows.first && gl_row < rows.end) {
        INFO("eye " << cam.eye.x << " " << cam.eye.y << " " << cam.eye.z << ", row " << gl_row);
        CHECK(backdrop == 0);
        ++covered_rows;
      } else if (backdrop > 0) {
        ++open_rows;
      }
    }
  }
  // Both happen: most rows need no backdrop, the upper ones do.
  CHECK(covered_rows > static_cast<int>(cams.size()) * h / 3);
  CHECK(open_rows > 0);
  // From below the floor (which is culled there) no row is covered.
  render::Camera under = cams.front();
  under.eye.y = -0.5f;
  CHECK(render::rows_covered_by_floor(ids.scene().floor_outline(), under.view_projection(16.0f / 9.0f), under.eye, h).empty());
}

TEST_CASE("a picture drawn after another is the picture drawn alone (no row keeps the last frame's pixels)", "[render]") {
  test::gl();
  const anim::Animation a = anim::Animation::plan(test::drummer(), {drum_note(1.0, 38)});
  const render::DrummerScene scene(a.kit(), a.poses().skeleton);
  constexpr int w = 320, h = 180;
  for (int p = 0; p < render::kCameraPresetCount; ++p)
    for (int q = 0; q < render::kCameraPresetCount; ++q) {
      if (p == q) continue;
      INFO(render::preset_name(static_cast<render::CameraPreset>(p)) << " then "
                                                                      << render::preset_name(static_cast<render::CameraPreset>(q)));
      render::Renderer twice(scene), once(scene);
      twice.set_offscreen_size(w, h);
      once.set_offscreen_size(w, h);
      const std::vector<uint8_t> first = draw_picture(twice, scene, a, 0.3, static_cast<render::CameraPreset>(p), w, h);
      const std::vector<uint8_t> after = draw_picture(twice, scene, a, 0.6, static_cast<render::CameraPreset>(q), w, h);
      const std::vector<uint8_t> alone = draw_picture(once, scene, a, 0.6, static_cast<render::CameraPreset>(q), w, h);
      CHECK(after == alone);
      CHECK(first != alone);  // the first picture differs: stale pixels would show
    }
}
