#pragma once
// GLSL 330 core sources of the renderer's passes.
namespace vdrum::render::shaders {
extern const char* const kSceneVertex;
extern const char* const kSceneFragment;
extern const char* const kShadowVertex;
extern const char* const kShadowFragment;
extern const char* const kIdFragment;
extern const char* const kBackdropVertex;
extern const char* const kBackdropFragment;
inline constexpr int kBackdropVertices = 32 * 18 * 6;
extern const char* const kPostVertex;
extern const char* const kPostFragment;
extern const char* const kPostFragmentNoGather;
extern const char* const kYuvFragment;  // no #version line: FXAA or not
}  // namespace vdrum::render::shaders
