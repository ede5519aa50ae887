#include "shaders.hpp"

#include <string>

namespace vdrum::render::shaders {

// Lighting is split for llvmpipe's sake, whose cost is close to linear in a fragment shader's
// instructions, varyings and texture fetches: everything smooth (hemisphere ambient, fill and rim
// lights, the stage pool, fog, the shadow map coordinates: the light's projection is orthographic,
// so they interpolate exactly) per vertex; per fragment only the key light with one filtered shadow
// comparison, the specular highlight, the metals' reflection and the tone map. Variants of one
// source: VERTEX_LIT (the dull materials, cloth, skin, heads, and the floor and rug: the whole
// colour per vertex up to the shadow; FLOOR_TAPS: the floor's two shadow taps, UNSHADOWED: none),
// METAL (the reflection of a soft studio) and the plain rest.
const char* const kSceneVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
uniform mat4 u_light_view_projection;
uniform vec3 u_eye;
uniform vec3 u_key_dir;
uniform vec3 u_fill_dir;
uniform vec3 u_rim_dir;
uniform vec3 u_pool_centre;
uniform vec3 u_fog_color;
uniform vec3 u_base_color;
uniform float u_metal;
uniform vec3 u_key_diffuse;   // key light colour * base * (1 - 0.6 metal)
uniform vec3 u_key_specular;  // key light colour * specular * mix(1, base, metal)
uniform float u_shininess4;   // shininess / 4
out vec3 v_shadow;  // shadow map coordinates in [0, 1], the depth biased
out vec3 v_base;    // ambient + fill + rim, fogged: the colour without the key light (VERTEX_LIT: tone mapped)
#ifdef VERTEX_LIT
out vec3 v_lit;     // v_base with the key light (diffuse, specular, fogged), both tone mapped:
                    // the pixel's colour lies between them as the shadow says
vec3 tone_map(vec3 c) {  // as the fragment shader's
  c *= 0.75;
  return sqrt(clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0));
}
#else
out vec3 v_normal;
out vec3 v_view;    // towards the eye, not normalised (linear: interpolates exactly)
out float v_key;    // key light strength: the stage pool, fogged
#endif
#ifdef METAL
out float v_env;    // the studio reflection's strength
#endif
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  vec3 n = normalize(u_normal_matrix * a_normal);
  vec3 to_eye = u_eye - world.xyz;
  vec3 v = normalize(to_eye);
  float r = length(world.xz - u_pool_centre.xz);
  float pool = mix(0.06, 1.0, 1.0 - smoothstep(0.9, 3.2, r));
  vec3 ns = dot(n, v) < 0.0 ? -n : n;
  float hemi = 0.5 + 0.5 * ns.y;
  vec3 ambient = mix(vec3(0.10, 0.08, 0.07), vec3(0.20, 0.22, 0.28), hemi) * mix(0.55, 1.0, pool);
  ambient *= mix(0.55, 1.0, smoothstep(0.0, 0.35, world.y));  // creases near the floor get less sky
  vec3 fill = vec3(0.55, 0.65, 0.85) * 0.35 * max(dot(ns, u_fill_dir), 0.0);
  vec3 rim = vec3(0.9, 0.8, 1.0) * 0.35 * pow(max(dot(ns, u_rim_dir), 0.0), 2.0);
  float fres = pow(1.0 - max(dot(ns, v), 0.0), 3.0);
  rim += vec3(0.9, 0.8, 1.0) * 0.25 * fres * max(dot(ns, u_rim_dir) + 0.3, 0.0);
  float fog = clamp(1.0 - exp(-max(length(to_eye) - 4.0, 0.0) * 0.18), 0.0, 1.0);
  v_base = mix(u_base_color * (ambient + fill + rim) * (1.0 - 0.6 * u_metal), u_fog_color, fog);
  float ndl = dot(ns, u_key_dir);
  vec3 l = (u_light_view_projection * world).xyz * 0.5 + 0.5;
  v_shadow = vec3(l.xy, l.z - (0.0008 + 0.0015 * (1.0 - max(ndl, 0.0))));
#ifdef VERTEX_LIT
  float t = max(1.0 - u_shininess4 * (1.0 - max(dot(ns, normalize(u_key_dir + v)), 0.0)), 0.0);
  t *= t;
  vec3 key = (pool * (1.0 - fog) * step(0.0, ndl)) * (u_key_diffuse * ndl + u_key_specular * (t * t));
  v_lit = tone_map(v_base + key);
  v_base = tone_map(v_base);
#else
  v_normal = n;
  v_view = to_eye;
  v_key = pool * (1.0 - fog);
#endif
#ifdef METAL
  v_env = u_metal * 0.55 * mix(0.4, 1.0, pool) * (1.0 - fog);
#endif
  gl_Position = u_view_projection * world;
}
)";

const char* const kSceneFragment = R"(
in vec3 v_shadow;
in vec3 v_base;
#ifdef VERTEX_LIT
in vec3 v_lit;
#else
in vec3 v_normal;
in vec3 v_view;
in float v_key;
#endif
#ifdef METAL
in float v_env;
#endif
uniform vec3 u_key_dir;
uniform vec3 u_base_color;
uniform vec3 u_key_diffuse;
uniform vec3 u_key_specular;
uniform float u_shininess4;
uniform sampler2DShadow u_shadow_map;
out vec4 frag_color;

void main() {
  // One bilinear-filtered comparison (a texel's penumbra); outside the map its border passes.
  // An explicit level spares llvmpipe the derivatives.
#if defined(UNSHADOWED)
  float shadow = 1.0;  // the far floor: outside the shadow map's footprint, where its border passes
#elif defined(FLOOR_TAPS)
  // The floor, where the big shadows fall (and whose shading is otherwise all per vertex): two
  // comparisons a diagonal apart, a penumbra of about three texels.
  vec3 o = vec3(vec2(0.75, -0.75) / vec2(textureSize(u_shadow_map, 0)), 0.0);
  float shadow = 0.5 * (textureLod(u_shadow_map, v_shadow + o, 0.0) + textureLod(u_shadow_map, v_shadow - o, 0.0));
#else
  float shadow = textureLod(u_shadow_map, v_shadow, 0.0);
#endif
#ifdef VERTEX_LIT
  vec3 color = mix(v_base, v_lit, shadow);  // tone mapped per vertex
#else
  vec3 n = normalize(v_normal);
  vec3 v = normalize(v_view);
  float ndv = dot(n, v);
  n = ndv < 0.0 ? -n : n;  // thin parts seen from behind
  float ndl = dot(n, u_key_dir);
  // pow(x, shininess) ~ exp(-shininess (1 - x)) ~ (1 - shininess (1 - x) / 4)^4 near the
  // highlight: two multiplies instead of llvmpipe's exp2/log2 per pixel.
  float t = max(1.0 - u_shininess4 * (1.0 - max(dot(n, normalize(u_key_dir + v)), 0.0)), 0.0);
  t *= t;
  vec3 key = u_key_diffuse * max(ndl, 0.0) + u_key_specular * (t * t * step(0.0, ndl));
  vec3 color = v_base + key * (v_key * shadow);
#endif
#ifdef METAL
  // Metals mirror a soft studio: bright above, dark below, a band of light (a cheap bump, not exp).
  float ry = 2.0 * abs(ndv) * n.y - v.y;  // reflect(-v, n).y
  float band = max(1.0 - abs(ry - 0.15) * 9.0, 0.0);
  vec3 env = mix(vec3(0.05, 0.05, 0.06), vec3(0.9, 0.9, 0.95), smoothstep(-0.1, 0.6, ry)) + vec3(1.2) * band * band;
  color += (v_env * env) * u_base_color;
#endif
#ifndef VERTEX_LIT
  // Filmic tone map (ACES fit), then gamma 2 (sqrt: cheap on llvmpipe, close to sRGB).
  color *= 0.75;
  color = clamp(color * (2.51 * color + 0.03) / (color * (2.43 * color + 0.59) + 0.14), 0.0, 1.0);
  color = sqrt(color);
#endif
  frag_color = vec4(color, dot(color, vec3(0.2126, 0.7152, 0.0722)));  // BT.709 luma in alpha: FXAA, Y
}
)";

const char* const kShadowVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_view_projection;
void main() { gl_Position = u_view_projection * u_model * vec4(a_position, 1.0); }
)";

const char* const kShadowFragment = R"(#version 330 core
void main() {}
)";

const char* const kIdFragment = R"(#version 330 core
uniform float u_id;
out vec4 frag_color;
void main() { frag_color = vec4(u_id / 255.0, 0.0, 0.0, 1.0); }
)";

// A dark studio backdrop with a soft glow behind the kit and a vignette: all of it smooth, so
// computed at the corners of a 32x18 grid of cells (drawn as kBackdropVertices vertices, from
// gl_VertexID alone) and only interpolated per pixel.
const char* const kBackdropVertex = R"(#version 330 core
uniform vec3 u_fog_color;
out vec4 v_color;
void main() {
  const ivec2 cells = ivec2(32, 18);
  const ivec2 corner[6] = ivec2[6](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));
  int cell = gl_VertexID / 6;
  vec2 uv = vec2(ivec2(cell % cells.x, cell / cells.x) + corner[gl_VertexID % 6]) / vec2(cells);
  vec3 top = vec3(0.015, 0.018, 0.03);
  vec3 c = mix(u_fog_color, top, smoothstep(0.2, 1.0, uv.y));
  float glow = exp(-pow(length((uv - vec2(0.5, 0.55)) * vec2(1.2, 1.6)), 2.0) * 3.0);
  c += vec3(0.05, 0.045, 0.06) * glow;
  float vig = smoothstep(1.05, 0.35, length(uv - 0.5));
  c *= mix(0.55, 1.0, vig);
  c *= 0.75;
  c = clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
  c = sqrt(c);
  v_color = vec4(c, dot(c, vec3(0.2126, 0.7152, 0.0722)));
  gl_Position = vec4(uv * 2.0 - 1.0, 1.0, 1.0);
}
)";

const char* const kBackdropFragment = R"(#version 330 core
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; }
)";

const char* const kPostVertex = R"(#version 330 core
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

// What both FXAA variants share: the edge direction scaled by its smaller component, two
// bilinear taps along it, and the centre pixel kept where the contrast is no edge.
namespace {
const char* const kFxaaBlend = R"(
vec3 fxaa_blend(vec3 m, ivec2 ip, vec2 texel, vec2 dir, float luma_sum, float lo, float hi) {
  vec2 uv = (vec2(ip) + 0.5) * texel;
  float reduce = max(luma_sum * 0.03125, 1.0 / 128.0);
  float rcp_min = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
  dir = clamp(dir * rcp_min, vec2(-4.0), vec2(4.0)) * texel;
  float edge = step(max(0.04, hi * 0.125), hi - lo);
  vec3 a = 0.5 * (texture(u_scene, uv - dir * (1.0 / 6.0)).rgb + texture(u_scene, uv + dir * (1.0 / 6.0)).rgb);
  return mix(m, a, edge);
}
)";
}  // namespace

// FXAA (after Lottes' FXAA 3.11 "console" variant, the cheap half): luma from the scene pass's
// alpha around the pixel, an edge direction from it, and two bilinear taps along the edge.
// llvmpipe runs every branch of a shader (early exits save nothing), and a texture fetch is its
// dearest operation: so two gathers of luma, the centre and two filtered taps, no more. It also
// turns the picture top row first, so it can be read back and piped out as is.
static const std::string kPostFragmentText = std::string(R"(#version 330 core
#extension GL_ARB_gpu_shader5 : require
uniform sampler2D u_scene;
uniform int u_height;
out vec4 frag_color;
)") + kFxaaBlend + R"(
void main() {
  ivec2 ip = ivec2(int(gl_FragCoord.x), u_height - 1 - int(gl_FragCoord.y));
  vec2 texel = 1.0 / vec2(textureSize(u_scene, 0));
  vec3 m = texelFetch(u_scene, ip, 0).rgb;
  // Two gathers of luma (alpha) around the pixel's corners: x = W, y = M, z = N, w = NW; then
  // x = S, y = SE, z = E, w = M.
  vec4 a0 = textureGather(u_scene, vec2(ip) * texel, 3);
  vec4 a1 = textureGather(u_scene, (vec2(ip) + 1.0) * texel, 3);
  float lm = a0.y, w = a0.x, n = a0.z, nw = a0.w, s = a1.x, se = a1.y, e = a1.z;
  float lo = min(min(min(lm, w), min(n, nw)), min(min(s, se), e));
  float hi = max(max(max(lm, w), max(n, nw)), max(max(s, se), e));
  vec2 dir = vec2((s + se) - (nw + n), (nw + w) - (e + se));
  frag_color = vec4(fxaa_blend(m, ip, texel, dir, n + s + e + w, lo, hi), 1.0);
}
)";
const char* const kPostFragment = kPostFragmentText.c_str();

// The same without textureGather (drivers without ARB_gpu_shader5): four point fetches of luma.
static const std::string kPostFragmentNoGatherText = std::string(R"(#version 330 core
uniform sampler2D u_scene;
uniform int u_height;
out vec4 frag_color;
)") + kFxaaBlend + R"(
void main() {
  ivec2 ip = ivec2(int(gl_FragCoord.x), u_height - 1 - int(gl_FragCoord.y));
  vec3 m = texelFetch(u_scene, ip, 0).rgb;
  float nw = texelFetchOffset(u_scene, ip, 0, ivec2(-1, -1)).a;
  float ne = texelFetchOffset(u_scene, ip, 0, ivec2(1, -1)).a;
  float sw = texelFetchOffset(u_scene, ip, 0, ivec2(-1, 1)).a;
  float se = texelFetchOffset(u_scene, ip, 0, ivec2(1, 1)).a;
  float lm = dot(m, vec3(0.2126, 0.7152, 0.0722));
  float lo = min(lm, min(min(nw, ne), min(sw, se)));
  float hi = max(lm, max(max(nw, ne), max(sw, se)));
  vec2 texel = 1.0 / vec2(textureSize(u_scene, 0));
  vec2 dir = vec2((sw + se) - (nw + ne), (nw + sw) - (ne + se));
  frag_color = vec4(fxaa_blend(m, ip, texel, dir, nw + ne + sw + se, lo, hi), 1.0);
}
)";
const char* const kPostFragmentNoGather = kPostFragmentNoGatherText.c_str();

// The video's picture as planar YUV 4:2:0 (BT.709, limited range), so that ffmpeg needs no
// conversion and half the bytes cross the pipe. One fragment makes a block of 4x2 pixels: its Y
// (the picture's even and odd row, four bytes each, into two targets of (width / 4) x (height / 2))
// and its two chroma samples (U and V into two RG targets of the same size): read back, the
// targets are the planes, top row first.
//
// Y: FXAA on the luma the scene pass keeps in alpha (the eye sees aliasing in luma; chroma is
// averaged over 2x2 pixels anyway). Six gathers fetch the block's 6x4 neighbourhood, and the two
// taps along an edge (within a texel of the pixel) are interpolated from it: 0.75 texture fetch a
// pixel for the luma, 0.25 for the chroma (one bilinear fetch at the centre of each 2x2 block is
// its mean), where fetches are llvmpipe's dearest operation.
const char* const kYuvFragment = R"(
uniform sampler2D u_scene;
uniform int u_height;
layout(location = 0) out vec4 y_even;  // picture row 2r
layout(location = 1) out vec4 y_odd;   // picture row 2r + 1
layout(location = 2) out vec2 cb;
layout(location = 3) out vec2 cr;
#ifdef FXAA
float bilinear(float m, float h, float v, float d, vec2 w) { return mix(mix(m, h, w.x), mix(v, d, w.x), w.y); }
// One pixel's anti-aliased luma from its neighbourhood: rows a (y - 1), b (y), c (y + 1), each
// (x - 1, x, x + 1). As FXAA 3.11's console variant: the contrast and the edge direction from the
// diagonals and the centre, the direction scaled by its smaller component, taps at +-1/6 of it;
// flat areas (low contrast) keep their luma.
float fxaa_luma(vec3 a, vec3 b, vec3 c) {
  float lo = min(min(min(a.x, a.z), min(c.x, c.z)), b.y);
  float hi = max(max(max(a.x, a.z), max(c.x, c.z)), b.y);
  vec2 dir = vec2((c.x + c.z) - (a.x + a.z), (a.x + c.x) - (a.z + c.z));
  float reduce = max((a.x + a.z + c.x + c.z) * 0.03125, 1.0 / 128.0);
  float edge = step(max(0.04, hi * 0.125), hi - lo);
  vec2 o = clamp(dir / (min(abs(dir.x), abs(dir.y)) + reduce), vec2(-4.0), vec2(4.0)) * (edge / 6.0);
  bool px = o.x >= 0.0, py = o.y >= 0.0;
  float hp = px ? b.z : b.x, hn = px ? b.x : b.z;
  float vp = py ? c.y : a.y, vn = py ? a.y : c.y;
  float dp = py ? (px ? c.z : c.x) : (px ? a.z : a.x);
  float dn = py ? (px ? a.x : a.z) : (px ? c.x : c.z);
  vec2 w = abs(o);
  return 0.5 * (bilinear(b.y, hp, vp, dp, w) + bilinear(b.y, hn, vn, dn, w));
}
// Four pixels of a row (columns 1 to 4 of the rows a, b, c, each columns 0 to 5).
vec4 fxaa_row(float a[6], float b[6], float c[6]) {
  return vec4(fxaa_luma(vec3(a[0], a[1], a[2]), vec3(b[0], b[1], b[2]), vec3(c[0], c[1], c[2])),
              fxaa_luma(vec3(a[1], a[2], a[3]), vec3(b[1], b[2], b[3]), vec3(c[1], c[2], c[3])),
              fxaa_luma(vec3(a[2], a[3], a[4]), vec3(b[2], b[3], b[4]), vec3(c[2], c[3], c[4])),
              fxaa_luma(vec3(a[3], a[4], a[5]), vec3(b[3], b[4], b[5]), vec3(c[3], c[4], c[5])));
}
#endif
void main() {
  int x0 = int(gl_FragCoord.x) * 4;
  int s0 = u_height - 1 - 2 * int(gl_FragCoord.y);  // the scene row of picture row 2r (the scene is bottom up)
  vec2 texel = 1.0 / vec2(textureSize(u_scene, 0));
  // A gather at a texel corner (px, py): x = (px-1, py), y = (px, py), z = (px, py-1), w = (px-1, py-1).
#ifdef FXAA
  vec4 g0 = textureGather(u_scene, vec2(x0, s0 - 1) * texel, 3);
  vec4 g1 = textureGather(u_scene, vec2(x0 + 2, s0 - 1) * texel, 3);
  vec4 g2 = textureGather(u_scene, vec2(x0 + 4, s0 - 1) * texel, 3);
  vec4 h0 = textureGather(u_scene, vec2(x0, s0 + 1) * texel, 3);
  vec4 h1 = textureGather(u_scene, vec2(x0 + 2, s0 + 1) * texel, 3);
  vec4 h2 = textureGather(u_scene, vec2(x0 + 4, s0 + 1) * texel, 3);
  // Scene rows s0 - 2 ... s0 + 1, columns x0 - 1 ... x0 + 4.
  float r_m2[6] = float[6](g0.w, g0.z, g1.w, g1.z, g2.w, g2.z);
  float r_m1[6] = float[6](g0.x, g0.y, g1.x, g1.y, g2.x, g2.y);
  float r_0[6] = float[6](h0.w, h0.z, h1.w, h1.z, h2.w, h2.z);
  float r_p1[6] = float[6](h0.x, h0.y, h1.x, h1.y, h2.x, h2.y);
  vec4 l_even = fxaa_row(r_m1, r_0, r_p1), l_odd = fxaa_row(r_m2, r_m1, r_0);
#else
  vec4 g0 = textureGather(u_scene, vec2(x0 + 1, s0) * texel, 3);
  vec4 g1 = textureGather(u_scene, vec2(x0 + 3, s0) * texel, 3);
  vec4 l_even = vec4(g0.x, g0.y, g1.x, g1.y), l_odd = vec4(g0.w, g0.z, g1.w, g1.z);
#endif
  y_even = (16.0 + 219.0 * l_even) * (1.0 / 255.0);
  y_odd = (16.0 + 219.0 * l_odd) * (1.0 / 255.0);
  // BT.709: Cb = (B' - Y') / 1.8556, Cr = (R' - Y') / 1.5748; limited range 128 + 224 C (of 255).
  vec3 m0 = textureLod(u_scene, vec2(x0 + 1, s0) * texel, 0.0).rgb;
  vec3 m1 = textureLod(u_scene, vec2(x0 + 3, s0) * texel, 0.0).rgb;
  const vec3 kY = vec3(0.2126, 0.7152, 0.0722);
  const vec3 kCb = (vec3(0.0, 0.0, 1.0) - kY) * (224.0 / 255.0 / 1.8556);
  const vec3 kCr = (vec3(1.0, 0.0, 0.0) - kY) * (224.0 / 255.0 / 1.5748);
  cb = vec2(dot(m0, kCb), dot(m1, kCb)) + 128.0 / 255.0;
  cr = vec2(dot(m0, kCr), dot(m1, kCr)) + 128.0 / 255.0;
}
)";

}  // namespace vdrum::render::shaders
