// Images for texturing and data: linear-light float texels, interleaved channels (1–4 for a
// texture, up to 64 for data such as AOVs), any size within a budget, read and written through
// OpenImageIO (PNG, JPEG, EXR, TIFF, HDR; 8/16-bit and float). 8- and 16-bit images and anything
// tagged sRGB are decoded from sRGB to linear on load (filtering must happen in linear light) and
// encoded back on save for 8/16-bit formats.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dgtex/math/enum_names.hpp"

namespace dgtex {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> texels;  ///< row-major, row 0 at the top, channels interleaved
  /// Names written by save_image (e.g. EXR layers "uv.u"); empty: the format's defaults.
  std::vector<std::string> channel_names;
  /// Where this image sits in a larger picture (an EXR data window inside its display window,
  /// e.g. one crop of a render): its pixel (0, 0) is pixel (x_origin, y_origin) of a
  /// full_width × full_height image. full_width = 0 (the default): it is the whole picture.
  /// load_image() reads it from EXR files; save_image() writes it to EXR only.
  int x_origin = 0, y_origin = 0, full_width = 0, full_height = 0;
  bool is_window() const { return full_width > 0; }

  float& at(int x, int y, int c) { return texels[(std::size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const {
    return texels[(std::size_t(y) * width + x) * channels + c];
  }
  bool empty() const { return width == 0 || height == 0 || channels == 0; }
};

/// An image in memory, zero-filled. Sizes must be positive and channels 1–64 (a Texture takes
/// 1–4).
Image make_image(int width, int height, int channels);

enum class Transfer { automatic, srgb, linear };

inline constexpr std::array<NamedValue<Transfer>, 3> kTransferNames{
    {{"auto", Transfer::automatic}, {"srgb", Transfer::srgb}, {"linear", Transfer::linear}}};

/// The result of loading: the image, or an error naming the file and the problem.
struct ImageLoad {
  Image image;
  std::string error;  ///< empty on success
  bool ok() const { return error.empty(); }
};

/// The largest image load_image() allocates: width × height × channels floats (4 GiB), and at
/// most 64 channels; a file whose header asks for more is an error, not an allocation.
inline constexpr std::size_t kMaxImageValues = std::size_t(1) << 30;
inline constexpr int kMaxImageChannels = 64;

/// The default budget of a texture read whole, in texels (width × height, all its levels
/// together for a MIP-mapped file): 16384² — as RGBA floats 4 GiB, 5.3 GiB with its pyramid,
/// which a 24 GB machine survives. A header asking for more is an error naming the file and
/// the budget, before anything is allocated (the CLI's --max-texture-texels, a scene's
/// render.max_texture_texels). At most kMaxTextureTexelsLimit.
inline constexpr std::size_t kMaxTextureTexels = std::size_t(1) << 28;
inline constexpr std::size_t kMaxTextureTexelsLimit = kMaxImageValues;

/// What an image is loaded for: a texture (at most 4 channels, extra ones dropped; NaN or ±Inf
/// texels are an error, since every filter needs finite texels), or data such as the
/// renderer's AOV EXRs (every channel, NaN where there is none, kept as is).
enum class ImageUse { texture, data };

/// Reads `path`. Transfer::automatic decodes sRGB for 8/16-bit integer data unless the file
/// says it is linear, and keeps float data as is.
/// A texture (ImageUse::texture) over `max_texels` texels is refused (kMaxTextureTexels).
ImageLoad load_image(const std::string& path, Transfer transfer = Transfer::automatic,
                     ImageUse use = ImageUse::texture, std::size_t max_texels = kMaxTextureTexels);

/// Writes `image` (linear) to `path`, atomically (dgtex/io/atomic_file.hpp); 8-bit formats get
/// the sRGB encoding (Transfer::automatic or srgb), or the values as they are (linear: for
/// pictures already in display values, such as figures). Float formats (EXR, HDR) keep linear
/// values. Returns an error message naming the file, or an empty string.
std::string save_image(const Image& image, const std::string& path,
                       Transfer transfer = Transfer::automatic);

/// The channels a transfer function applies to: all but the alpha of a 2- or 4-channel image
/// (alpha is linear coverage whatever the colour's encoding).
constexpr int colour_channels(int channels) {
  return channels == 2 || channels == 4 ? channels - 1 : channels;
}

/// The sRGB transfer functions (IEC 61966-2-1).
float srgb_to_linear(float encoded);
float linear_to_srgb(float linear);

/// Every colour channel of `image` (colour_channels(): not alpha) from sRGB to linear, in
/// place: what load_image() does to sRGB files, for images that come from elsewhere.
void decode_srgb(Image& image);

}  // namespace dgtex
