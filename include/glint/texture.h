// Texturing as OpenGL 2.1 §3.8 defines it for a 2D RGBA8 texture: images and their mipmaps,
// wrapping, filtering, level-of-detail selection, and the texture environment.
#pragma once
#include <glint/scene.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace glint {

// The largest width or height a texture image may have (Mesa llvmpipe's GL_MAX_TEXTURE_SIZE).
// Larger images are refused with an error naming the file.
constexpr int kMaxTextureSize = 16384;

// Appends the mipmap levels below image.levels[0] (which must be set; any others are replaced),
// down to 1x1: level k+1 has size max(1, floor(size_k / 2)) per axis, and its texel (i, j) is the
// mean of texels (2i + a, 2j + b), a, b in {0, 1}, of level k (a dimension of 1 repeats its one
// texel; an odd dimension's last row or column is not read), rounded to nearest: (sum + 2) / 4.
// GL leaves glGenerateMipmap's filter to the implementation; glint uploads these same levels to
// OpenGL, so that every backend samples the same texels.
void buildMipmaps(TextureImage& image);

// The image with its RGB decoded from sRGB (IEC 61966-2-1) to linear values, rounded to 8 bits
// (alpha kept), and its mipmaps rebuilt from that level 0, so that they average linear light: for
// images whose texels are sRGB-encoded colours that are added rather than modulated (glTF's
// emissive texture). Named `name` + " (linear)".
std::shared_ptr<const TextureImage> linearizedImage(const TextureImage& image);

// An image file (PNG, JPEG, and the other formats stb_image reads) as a texture: RGBA8 (grey and
// RGB gain alpha 1), rows flipped so that row 0 is the picture's bottom (t = 0), mipmaps built.
// Throws glint::Error (ErrorKind::Io) naming the file: unreadable, undecodable, empty, or wider
// or taller than kMaxTextureSize.
std::shared_ptr<const TextureImage> loadTextureImage(const std::filesystem::path& path);
// The same from encoded bytes in memory (a glTF data URI or .glb buffer view); `name` is the
// image's name for messages (e.g. "model.glb#images/0").
std::shared_ptr<const TextureImage> decodeTextureImage(const unsigned char* data, std::size_t size,
                                                       const std::string& name);

// The level of detail lambda = log2(rho) of §3.8.8 (eq. 3.17 and 3.18, without bias) from the
// derivatives of (s, t) along window x and y: rho = max(|(du/dx, dv/dx)|, |(du/dy, dv/dy)|),
// u = s * width, v = t * height of level 0. -infinity for zero derivatives.
float textureLod(const TextureImage& image, float dsdx, float dtdx, float dsdy, float dtdy);

// The filtered texel at (s, t) for level of detail lambda (§3.8.8 and §3.8.9): magnification
// (lambda <= c, c = 0.5 when the mag filter is Linear and the min filter NEAREST_MIPMAP_NEAREST or
// LINEAR_MIPMAP_NEAREST, else 0) samples level 0 with the mag filter; minification the min
// filter's level(s), lambda clamped to [0, q] (q the last level), the nearest level
// ceil(lambda + 0.5) - 1, or levels floor(lambda) and floor(lambda) + 1 weighted by frac(lambda).
// Nearest: texel (floor(u), floor(v)) after wrapping; Linear: the 2x2 texels around (u - 1/2,
// v - 1/2), each index wrapped. RGBA in [0, 1].
glm::vec4 sampleTexture(const Texture& texture, float s, float t, float lambda);

// A material's GGX material maps (Material::metallicRoughnessTexture and the others; `base` its
// texture as the base colour map), each null when absent or without an image.
struct MaterialMaps {
  const Texture *base = nullptr, *metallicRoughness = nullptr, *normal = nullptr, *occlusion = nullptr;
  float normalScale = 1.0f, occlusionStrength = 1.0f;  // pbr.normalScale, pbr.occlusionStrength
  bool any() const { return base || metallicRoughness || normal || occlusion; }
  bool operator==(const MaterialMaps&) const = default;
};
MaterialMaps materialMaps(const Material& material);

// The texture environment (Table 3.22, RGBA base format): the fragment's primary colour and the
// texel combined per TextureEnv.
inline glm::vec4 applyTextureEnv(TextureEnv env, const glm::vec4& f, const glm::vec4& t) {
  switch (env) {
    case TextureEnv::Modulate: return f * t;
    case TextureEnv::Replace: return t;
    case TextureEnv::Decal: return glm::vec4(glm::vec3(f) * (1.0f - t.a) + glm::vec3(t) * t.a, f.a);
  }
  return f;
}

}  // namespace glint
