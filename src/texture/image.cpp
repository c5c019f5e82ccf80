#include "dgtex/texture/image.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "dgtex/io/atomic_file.hpp"
#include "dgtex/io/extension.hpp"
#include "exr_header.hpp"
#include "internal/huge_page_allocator.hpp"
#include "texel_decode.hpp"

namespace dgtex {

Image make_image(int width, int height, int channels) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > kMaxImageChannels)
    throw std::invalid_argument("make_image: need positive sizes and 1-" +
                                std::to_string(kMaxImageChannels) + " channels");
  Image im;
  im.width = width, im.height = height, im.channels = channels;
  // Large images (decoded textures, their levels) as huge pages: a fresh buffer's first-touch
  // page faults, one per 4 KiB, are otherwise a large share of loading a texture.
  const std::size_t n = std::size_t(width) * height * channels;
  detail::reserve_huge_pages(im.texels, n);
  im.texels.assign(n, 0.0f);
  return im;
}

float srgb_to_linear(float e) {
  return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}

void decode_srgb(Image& image) {
  texture_detail::decode_srgb_texels(image.texels.data(), std::size_t(image.width) * image.height,
                                     image.channels, false);
}

namespace texture_detail {

std::string over_texel_budget(std::size_t budget) {
  return " over the texture budget of " + std::to_string(budget) + " texels (max_texture_texels)";
}

bool decodes_srgb(const OIIO::ImageSpec& spec, Transfer transfer) {
  if (transfer != Transfer::automatic) return transfer == Transfer::srgb;
  const std::string space = spec.get_string_attribute("oiio:ColorSpace");
  const bool integer = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                       spec.format.basetype == OIIO::TypeDesc::UINT16;
  return space == "sRGB" || (integer && space != "Linear" && space != "linear");
}

namespace {

/// 8-bit data has 256 values: decoded once, from the very floats OpenImageIO makes of them.
struct Srgb8Table {
  std::array<float, 256> as_float{}, linear{};
  Srgb8Table() {
    std::array<unsigned char, 256> bytes;
    for (int k = 0; k < 256; ++k)
      bytes[std::size_t(k)] = static_cast<unsigned char>(k);
    OIIO::convert_pixel_values(OIIO::TypeDesc::UINT8, bytes.data(), OIIO::TypeDesc::FLOAT,
                               as_float.data(), 256);
    for (int k = 0; k < 256; ++k)
      linear[std::size_t(k)] = srgb_to_linear(as_float[std::size_t(k)]);
  }
};

}  // namespace

const Srgb8Table& srgb8_table() {
  static const Srgb8Table table;
  return table;
}

void decode_uint8_texels(const unsigned char* bytes, float* texels, std::size_t count, int channels,
                         bool srgb) {
  const Srgb8Table& table = srgb8_table();
  const int colour = srgb ? colour_channels(channels) : 0;
  for (std::size_t p = 0; p < count; ++p)
    for (int c = 0; c < channels; ++c) {
      const std::size_t i = p * std::size_t(channels) + std::size_t(c);
      texels[i] = c < colour ? table.linear[bytes[i]] : table.as_float[bytes[i]];
    }
}

void decode_srgb_texels(float* texels, std::size_t count, int channels, bool uint8) {
  const int colour = colour_channels(channels);
  if (!uint8) {
    for (std::size_t p = 0; p < count; ++p)
      for (int c = 0; c < colour; ++c)
        texels[p * channels + c] = srgb_to_linear(texels[p * channels + c]);
    return;
  }
  const Srgb8Table& table = srgb8_table();
  for (std::size_t p = 0; p < count; ++p)
    for (int c = 0; c < colour; ++c) {
      float& t = texels[p * channels + c];
      const long k = std::lrint(t * 255);
      t = k >= 0 && k < 256 && table.as_float[std::size_t(k)] == t ? table.linear[std::size_t(k)]
                                                                   : srgb_to_linear(t);
    }
}

}  // namespace texture_detail

float linear_to_srgb(float l) {
  return l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1 / 2.4f) - 0.055f;
}

ImageLoad load_image(const std::string& path, Transfer transfer, ImageUse use,
                     std::size_t max_texels) {
  ImageLoad out;
  if (const std::string e = texture_detail::exr_header_problem(path); !e.empty()) {
    out.error = path + ": " + e;
    return out;
  }
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    out.error = path + ": cannot open (" + OIIO::geterror() + ")";
    return out;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels < 1) {
    out.error = path + ": empty image";
    return out;
  }
  const int channels = use == ImageUse::texture ? std::min(spec.nchannels, 4) : spec.nchannels;
  if (use == ImageUse::texture && double(spec.width) * double(spec.height) > double(max_texels)) {
    out.error = path + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                " is" + texture_detail::over_texel_budget(max_texels);
    return out;
  }
  // The header's size against a budget before anything is allocated: a hostile or corrupt
  // header must not become a multi-gigabyte allocation (or an overflowing size).
  if (channels > kMaxImageChannels ||
      double(spec.width) * double(spec.height) * channels > double(kMaxImageValues)) {
    out.error = path + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                std::to_string(spec.nchannels) + " is over the " +
                std::to_string(kMaxImageValues >> 20) + " Mi-value budget of an image";
    return out;
  }
  Image im = make_image(spec.width, spec.height, channels);
  if (spec.x != spec.full_x || spec.y != spec.full_y || spec.width != spec.full_width ||
      spec.height != spec.full_height) {
    im.x_origin = spec.x - spec.full_x, im.y_origin = spec.y - spec.full_y;
    im.full_width = spec.full_width, im.full_height = spec.full_height;
  }
  if (int(spec.channelnames.size()) >= channels)
    im.channel_names.assign(spec.channelnames.begin(), spec.channelnames.begin() + channels);
  const std::size_t count = std::size_t(im.width) * im.height;
  const bool srgb = texture_detail::decodes_srgb(spec, transfer);
  if (spec.format == OIIO::TypeDesc::UINT8 && spec.channelformats.empty()) {
    // 8-bit files (most textures) read as bytes and turned into floats by one table lookup a
    // value, instead of OIIO's conversion to float followed by a second pass to decode sRGB.
    std::vector<unsigned char> bytes(count * std::size_t(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, bytes.data())) {
      out.error = path + ": cannot read pixels (" + in->geterror() + ")";
      return out;
    }
    texture_detail::decode_uint8_texels(bytes.data(), im.texels.data(), count, channels, srgb);
    out.image = std::move(im);
    return out;
  }
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, im.texels.data())) {
    out.error = path + ": cannot read pixels (" + in->geterror() + ")";
    return out;
  }
  if (srgb) texture_detail::decode_srgb_texels(im.texels.data(), count, channels, false);
  for (float& t : im.texels)
    if (use == ImageUse::texture && !std::isfinite(t)) {
      out.error = path + ": non-finite texel values";
      return out;
    }
  out.image = std::move(im);
  return out;
}

namespace {

/// Linear values to the 8-bit sRGB bytes OpenImageIO makes of linear_to_srgb(clamp(x, 0, 1)):
/// the same bytes, by table. thresholds[k] is the least x whose byte is at least k (found once
/// by bisection over the floats, the byte being monotone in x); a 4096-bucket index over [0, 1]
/// starts each value within a step or two of its byte: no pow and no conversion per value.
struct Srgb8Encoder {
  static constexpr int kBuckets = 4096;
  std::array<float, 257> thresholds{};  ///< [0] = 0, [256] = +inf
  std::array<unsigned char, kBuckets + 1> start{};
  static unsigned char slow(float x) {
    const float e = linear_to_srgb(std::clamp(x, 0.0f, 1.0f));
    unsigned char b;
    OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, &e, OIIO::TypeDesc::UINT8, &b, 1);
    return b;
  }
  Srgb8Encoder() {
    thresholds[256] = std::numeric_limits<float>::infinity();
    for (int k = 1; k < 256; ++k) {
      float lo = 0, hi = 1;  // slow(lo) < k <= slow(hi)
      while (std::nextafter(lo, hi) < hi) {
        const float mid = lo + (hi - lo) / 2;
        const float m = mid > lo && mid < hi ? mid : std::nextafter(lo, hi);
        (slow(m) >= k ? hi : lo) = m;
      }
      thresholds[std::size_t(k)] = hi;
    }
    for (int i = 0; i <= kBuckets; ++i) {
      const float x = float(i) / kBuckets;
      int b = 0;
      while (b < 255 && thresholds[std::size_t(b) + 1] <= x)
        ++b;
      start[std::size_t(i)] = static_cast<unsigned char>(b);
    }
  }
  unsigned char operator()(float x) const {
    if (!(x > 0)) return 0;  // and NaN
    if (x >= 1) return 255;
    int b = start[std::size_t(x * kBuckets)];
    while (thresholds[std::size_t(b) + 1] <= x)
      ++b;
    return static_cast<unsigned char>(b);
  }
};

/// The colour channels (colour_channels(): not alpha) as sRGB bytes, the others as OpenImageIO
/// turns floats into bytes.
std::vector<unsigned char> encode_srgb8(const Image& im) {
  static const Srgb8Encoder encode;
  std::vector<unsigned char> bytes(im.texels.size());
  const int colour = colour_channels(im.channels);
  const std::size_t pixels = std::size_t(im.width) * im.height;
  for (std::size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < im.channels; ++c) {
      const std::size_t i = p * std::size_t(im.channels) + std::size_t(c);
      if (c < colour)
        bytes[i] = encode(im.texels[i]);
      else
        OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, &im.texels[i], OIIO::TypeDesc::UINT8,
                                   &bytes[i], 1);
    }
  return bytes;
}

}  // namespace

std::string save_image(const Image& im, const std::string& path, Transfer transfer) {
  if (im.empty()) return path + ": empty image";
  if (im.texels.size() != std::size_t(im.width) * im.height * im.channels)
    return path + ": image size does not match its texels";
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return path + ": cannot write (" + OIIO::geterror() + ")";
  // Float formats keep linear values; everything else gets 8-bit sRGB.
  const bool integer = !(has_extension(path, ".exr") || has_extension(path, ".hdr"));
  const bool encode = integer && transfer != Transfer::linear;
  OIIO::ImageSpec spec(im.width, im.height, im.channels,
                       integer ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (im.is_window()) {
    if (!has_extension(path, ".exr"))
      return path + ": a window of a larger image (a crop) needs an .exr output";
    if (im.x_origin < 0 || im.y_origin < 0 || im.x_origin + im.width > im.full_width ||
        im.y_origin + im.height > im.full_height)
      return path + ": the window does not lie inside its full image";
    spec.x = im.x_origin, spec.y = im.y_origin;
    spec.full_x = 0, spec.full_y = 0;
    spec.full_width = im.full_width, spec.full_height = im.full_height;
  }
  if (!im.channel_names.empty()) {
    if (int(im.channel_names.size()) != im.channels) return path + ": channel names do not match";
    spec.channelnames = im.channel_names;
    spec.alpha_channel = -1;
  }
  std::vector<unsigned char> bytes;
  if (encode) {
    bytes = encode_srgb8(im);
    spec.attribute("oiio:ColorSpace", "sRGB");
    // zlib level 3, not libpng's 6: a faster write for slightly larger files (bench/RESULTS.md,
    // "Renderer: the default scene").
    if (has_extension(path, ".png")) spec.attribute("png:compressionLevel", 3);
  }
  // Atomically: a temporary sibling with the same extension, then a rename over `path`.
  const std::string tmp = temporary_sibling(path);
  const auto write = [&] {
    return encode ? out->write_image(OIIO::TypeDesc::UINT8, bytes.data())
                  : out->write_image(OIIO::TypeDesc::FLOAT, im.texels.data());
  };
  if (!out->open(tmp, spec) || !write() || !out->close()) {
    const std::string e = out->geterror();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return path + ": cannot write (" + e + ")";
  }
  return commit_file(tmp, path);
}

}  // namespace dgtex
