#include "shaders.hpp"

#include <string>

namespace vdrum::render::shaders {

// Lighting is split for llvmpipe's sake: everything smooth (hemisphere ambient, fill and rim
// lights, the stage pool, fog) per vertex; per fragment only the key light with its shadow, the
// specular highlight, the metals' reflection and the tone map.
const char* const kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
uniform mat4 u_light_view_projection;
uniform vec3 u_eye;
uniform vec3 u_fill_dir;
uniform vec3 u_rim_dir;
uniform vec3 u_pool_centre;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_light;
out vec3 v_soft;    // ambient + fill + rim, before the base colour
out float v_pool;   // key light strength: 1 in the stage pool, dim outside
out float v_fog;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  vec3 n = normalize(u_normal_matrix * a_normal);
  v_normal = n;
  v_light = u_light_view_projection * world;
  vec3 v = normalize(u_eye - world.xyz);
  float r = length(world.xz - u_pool_centre.xz);
  v_pool = mix(0.06, 1.0, 1.0 - smoothstep(0.9, 3.2, r));
  vec3 ns = dot(n, v) < 0.0 ? -n : n;
  float hemi = 0.5 + 0.5 * ns.y;
  vec3 ambient = mix(vec3(0.10, 0.08, 0.07), vec3(0.20, 0.22, 0.28), hemi) * mix(0.55, 1.0, v_pool);
  ambient *= mix(0.55, 1.0, smoothstep(0.0, 0.35, world.y));  // creases near the floor get less sky
  vec3 fill = vec3(0.55, 0.65, 0.85) * 0.35 * max(dot(ns, u_fill_dir), 0.0);
  vec3 rim = vec3(0.9, 0.8, 1.0) * 0.35 * pow(max(dot(ns, u_rim_dir), 0.0), 2.0);
  float fres = pow(1.0 - max(dot(ns, v), 0.0), 3.0);
  rim += vec3(0.9, 0.8, 1.0) * 0.25 * fres * max(dot(ns, u_rim_dir) + 0.3, 0.0);
  v_soft = ambient + fill + rim;
  v_fog = clamp(1.0 - exp(-max(length(u_eye - world.xyz) - 4.0, 0.0) * 0.18), 0.0, 1.0);
  gl_Position = u_view_projection * world;
}
)";

const char* const kSceneFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec4 v_light;
in vec3 v_soft;
in float v_pool;
in float v_fog;
uniform vec3 u_eye;
uniform vec3 u_base_color;
uniform float u_specular;
uniform float u_shininess;
uniform float u_metal;
uniform vec3 u_key_dir;     // towards the key light
uniform vec3 u_fog_color;
uniform sampler2DShadow u_shadow_map;
uniform float u_shadow_texel;
out vec4 frag_color;

float shadow_factor(float ndl) {
  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
  if (p.x <= 0.0 || p.x >= 1.0 || p.y <= 0.0 || p.y >= 1.0 || p.z >= 1.0) return 1.0;
  float z = p.z - (0.0008 + 0.0015 * (1.0 - ndl));
  // Two bilinear-filtered comparisons a diagonal apart: a soft penumbra of about 3 texels for two
  // fetches (texture fetches are what llvmpipe pays most for).
  vec2 o = vec2(0.75, -0.75) * u_shadow_texel;
  return 0.5 * (texture(u_shadow_map, vec3(p.xy + o, z)) + texture(u_shadow_map, vec3(p.xy - o, z)));
}

void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;  // thin parts seen from behind
  vec3 base = u_base_color;
  float ndl = dot(n, u_key_dir);
  vec3 key = vec3(1.0, 0.94, 0.84) * 2.3 * v_pool;
  vec3 color = base * v_soft * (1.0 - 0.6 * u_metal);
  if (ndl > 0.0) {
    float shadow = shadow_factor(ndl);
    vec3 h = normalize(u_key_dir + v);
    // pow(x, shininess) ~ exp(-shininess (1 - x)) ~ (1 - shininess (1 - x) / 4)^4 near the
    // highlight: two multiplies instead of llvmpipe's exp2/log2 per pixel.
    float t = max(1.0 - u_shininess * (1.0 - max(dot(n, h), 0.0)) * 0.25, 0.0);
    t *= t;
    float spec = t * t * u_specular;
    color += key * shadow * (base * ndl * (1.0 - 0.6 * u_metal) + spec * mix(vec3(1.0), base, u_metal));
  }
  // Metals mirror a soft studio: bright above, dark below, a band of light. (llvmpipe runs both
  // sides of a branch, so no branch: u_metal = 0 adds nothing; the band is a cheap bump, not exp.)
  float ry = reflect(-v, n).y;
  float band = max(1.0 - abs(ry - 0.15) * 9.0, 0.0);
  vec3 env = mix(vec3(0.05, 0.05, 0.06), vec3(0.9, 0.9, 0.95), smoothstep(-0.1, 0.6, ry)) + vec3(1.2) * band * band;
  color += u_metal * env * base * 0.55 * mix(0.4, 1.0, v_pool);
  color = mix(color, u_fog_color, v_fog);
  // Filmic tone map (ACES fit), then gamma 2 (sqrt: cheap on llvmpipe, close to sRGB).
  color *= 0.75;
  color = clamp(color * (2.51 * color + 0.03) / (color * (2.43 * color + 0.59) + 0.14), 0.0, 1.0);
  color = sqrt(color);
  frag_color = vec4(color, dot(color, vec3(0.299, 0.587, 0.114)));  // luma in alpha, for FXAA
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

const char* const kBackdropVertex = R"(#version 330 core
out vec2 v_uv;
void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  v_uv = p * 0.5 + 0.5;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

// A dark studio backdrop with a soft glow behind the kit and a vignette.
const char* const kBackdropFragment = R"(#version 330 core
in vec2 v_uv;
uniform vec3 u_fog_color;
out vec4 frag_color;
void main() {
  vec3 top = vec3(0.015, 0.018, 0.03);
  vec3 c = mix(u_fog_color, top, smoothstep(0.2, 1.0, v_uv.y));
  float glow = exp(-pow(length((v_uv - vec2(0.5, 0.55)) * vec2(1.2, 1.6)), 2.0) * 3.0);
  c += vec3(0.05, 0.045, 0.06) * glow;
  float vig = smoothstep(1.05, 0.35, length(v_uv - 0.5));
  c *= mix(0.55, 1.0, vig);
  c *= 0.75;
  c = clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
  c = sqrt(c);
  frag_color = vec4(c, dot(c, vec3(0.299, 0.587, 0.114)));
}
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
  vec3 a = 0.5 * (texture(u_scene, uv - dir * (1.0 / 6.0)).rgb + texture(u_scene, uv + dir * (1.0 / 6.0)).rgb);
  float edge = step(max(0.04, hi * 0.125), hi - lo);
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
  float lm = dot(m, vec3(0.299, 0.587, 0.114));
  float lo = min(lm, min(min(nw, ne), min(sw, se)));
  float hi = max(lm, max(max(nw, ne), max(sw, se)));
  vec2 texel = 1.0 / vec2(textureSize(u_scene, 0));
  vec2 dir = vec2((sw + se) - (nw + ne), (nw + sw) - (ne + se));
  frag_color = vec4(fxaa_blend(m, ip, texel, dir, nw + ne + sw + se, lo, hi), 1.0);
}
)";
const char* const kPostFragmentNoGather = kPostFragmentNoGatherText.c_str();

}  // namespace vdrum::render::shaders
