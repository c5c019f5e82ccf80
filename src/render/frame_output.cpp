#include "dgtex/io/extension.hpp"
#include "dgtex/render/renderer.hpp"

#include <algorithm>
#include <stdexcept>

namespace dgtex::render {

std::string save_frame(const Frame& frame, const std::string& path) {
  const bool exr = has_extension(path, ".exr");
  if (!exr && !frame.aovs.empty()) return path + ": AOVs need an .exr output";
  if (!exr) return save_image(frame.color, path);
  if (frame.aovs.empty()) {
    Image color = frame.color;  // (a copy, for the channel names)
    color.channel_names = {"R", "G", "B"};
    return save_image(color, path);
  }
  // One EXR: R, G, B, then the AOVs' named channels, interleaved per pixel.
  const int channels = 3 + frame.aovs.channels;
  Image all{frame.color.width,
            frame.color.height,
            channels,
            std::vector<float>(std::size_t(frame.color.width) * frame.color.height * channels),
            {"R", "G", "B"}};
  all.x_origin = frame.color.x_origin, all.y_origin = frame.color.y_origin;
  all.full_width = frame.color.full_width, all.full_height = frame.color.full_height;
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

namespace {

Image cut(const Image& im, const std::array<int, 4>& w) {
  Image out{w[2] - w[0], w[3] - w[1], im.channels,
            std::vector<float>(std::size_t(w[2] - w[0]) * (w[3] - w[1]) * im.channels),
            im.channel_names};
  for (int y = w[1]; y < w[3]; ++y)
    std::copy_n(&im.texels[(std::size_t(y) * im.width + w[0]) * im.channels],
                std::size_t(out.width) * im.channels,
                &out.texels[std::size_t(y - w[1]) * out.width * im.channels]);
  out.x_origin = w[0], out.y_origin = w[1];
  out.full_width = im.width, out.full_height = im.height;
  return out;
}

}  // namespace

Frame crop_frame(const Frame& frame, const std::array<int, 4>& window) {
  if (!window_inside(window, frame.color.width, frame.color.height))
    throw std::invalid_argument("crop_frame: the window is not a non-empty part of the frame");
  Frame out;
  out.color = cut(frame.color, window);
  if (!frame.aovs.empty()) out.aovs = cut(frame.aovs, window);
  out.seconds = frame.seconds;
  return out;
}

ImageLoad merge_crops(const std::vector<std::string>& paths) {
  ImageLoad out;
  if (paths.empty()) {
    out.error = "no crops to merge";
    return out;
  }
  Image full;
  std::vector<int> owner;  // per pixel: which crop wrote it (−1: none yet)
  for (std::size_t k = 0; k < paths.size(); ++k) {
    ImageLoad l = load_image(paths[k], Transfer::linear, ImageUse::data);
    if (!l.ok()) {
      out.error = l.error;
      return out;
    }
    const Image& c = l.image;
    const int fw = c.is_window() ? c.full_width : c.width;
    const int fh = c.is_window() ? c.full_height : c.height;
    if (k == 0) {
      full = Image{fw, fh, c.channels, std::vector<float>(std::size_t(fw) * fh * c.channels),
                   c.channel_names};
      owner.assign(std::size_t(fw) * fh, -1);
    } else if (fw != full.width || fh != full.height || c.channels != full.channels ||
               c.channel_names != full.channel_names) {
      out.error = paths[k] + ": a crop of a " + std::to_string(fw) + "x" + std::to_string(fh) +
                  " image with " + std::to_string(c.channels) + " channels, but " + paths[0] +
                  " is of a " + std::to_string(full.width) + "x" + std::to_string(full.height) +
                  " image with " + std::to_string(full.channels) + " (or other channel names)";
      return out;
    }
    if (c.x_origin < 0 || c.y_origin < 0 || c.x_origin + c.width > fw ||
        c.y_origin + c.height > fh) {
      out.error = paths[k] + ": its data window lies outside its display window";
      return out;
    }
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        const std::size_t p = std::size_t(y + c.y_origin) * fw + (x + c.x_origin);
        if (owner[p] >= 0) {
          out.error = paths[k] + ": overlaps " + paths[std::size_t(owner[p])] + " at pixel (" +
                      std::to_string(x + c.x_origin) + ", " + std::to_string(y + c.y_origin) + ")";
          return out;
        }
        owner[p] = int(k);
        std::copy_n(&c.texels[(std::size_t(y) * c.width + x) * c.channels], c.channels,
                    &full.texels[p * c.channels]);
      }
  }
  for (std::size_t p = 0; p < owner.size(); ++p)
    if (owner[p] < 0) {
      out.error = "the crops do not cover pixel (" + std::to_string(p % std::size_t(full.width)) +
                  ", " + std::to_string(p / std::size_t(full.width)) + ") of the " +
                  std::to_string(full.width) + "x" + std::to_string(full.height) + " image";
      return out;
    }
  out.image = std::move(full);
  return out;
}

}  // namespace dgtex::render
