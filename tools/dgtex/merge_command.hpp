// `dgtex merge -o full.exr crop1.exr crop2.exr …`: puts the crops of one frame (written by
// `dgtex render --crop … -o crop.exr` on a render farm's nodes) back into the full image, bit
// for bit what one full render writes.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace dgtex::cli {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string output;
};

CLI::App* add_merge_command(CLI::App& app, MergeOptions& options);
int run_merge(const MergeOptions& options);

}  // namespace dgtex::cli
