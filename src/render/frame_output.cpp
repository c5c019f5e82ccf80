#include "dgtex/io/extension.hpp"
#include "dgtex/render/renderer.hpp"

namespace dgtex::render {

std::string save_frame(const Frame& frame, const std::string& path) {
  const bool exr = has_extension(path, ".exr");
  if (!exr && !frame.aovs.empty()) return path + ": AOVs need an .exr output";
  if (!exr || frame.aovs.empty()) {
    Image color = frame.color;
    if (exr) color.channel_names = {"R", "G", "B"};
    return save_image(color, path);
  }
  // One EXR: R, G, B, then the AOVs' named channels, interleaved per pixel.
  const int channels = 3 + frame.aovs.channels;
  Image all{frame.color.width,
            frame.color.height,
            channels,
            std::vector<float>(std::size_t(frame.color.width) * frame.color.height * channels),
            {"R", "G", "B"}};
  all.channel_names.insert(all.channel_names.end(), frame.aovs.channel_names.begin(),
                           frame.aovs.channel_names.end());
  const std::size_t pixels = std::size_t(all.width) * all.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c)
      all.texels[p * all.channels + c] = frame.color.texels[p * 3 + c];
    for (int c = 0; c < frame.aovs.channels; ++c)
      all.texels[p * all.channels + 3 + c] = frame.aovs.texels[p * frame.aovs.channels + c];
  }
  return save_image(all, path);
}

}  // namespace dgtex::render
