// Private to the texture module: how a file's texels become linear floats — load_image()'s
// rule, shared with the tile cache's reads, so that a tiled file decodes as the same image
// read whole does.
#pragma once

#include <OpenImageIO/imageio.h>

#include <cstddef>
#include <string>

#include "dgtex/texture/image.hpp"

namespace dgtex::texture_detail {

/// " over the texture budget of N texels (max_texture_texels)": the end of the error for a
/// file whose header asks for more (load_image(), load_texture()).
std::string over_texel_budget(std::size_t budget);

/// Whether texels of a file with `spec` are decoded from sRGB: Transfer::srgb always;
/// automatic when the file says sRGB, or is 8/16-bit integer data not marked linear.
bool decodes_srgb(const OIIO::ImageSpec& spec, Transfer transfer);

/// The colour channels (colour_channels(): not alpha) of `count` interleaved texels from sRGB
/// to linear, in place. `uint8`: the floats are OpenImageIO's of 8-bit values, decoded by a
/// 256-entry table (the same bits as srgb_to_linear()).
void decode_srgb_texels(float* texels, std::size_t count, int channels, bool uint8);

/// `count` interleaved texels of 8-bit data as the floats OpenImageIO makes of them, their
/// colour channels decoded from sRGB when `srgb`: the same bits as reading floats and then
/// decode_srgb_texels, by one table lookup a value.
void decode_uint8_texels(const unsigned char* bytes, float* texels, std::size_t count, int channels,
                         bool srgb);

}  // namespace dgtex::texture_detail
