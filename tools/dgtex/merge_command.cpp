#include "merge_command.hpp"

#include <filesystem>
#include <iostream>

#include "dgtex/io/extension.hpp"
#include "dgtex/render/renderer.hpp"
#include "same_file.hpp"

namespace dgtex::cli {

CLI::App* add_merge_command(CLI::App& app, MergeOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "merge", "Merge the .exr crops of one frame (dgtex render --crop) into the full image");
  cmd->add_option("crops", o.inputs, "The crops: disjoint, together covering the image")
      ->required();
  cmd->add_option("-o,--output", o.output, "The full image (.exr)")->required();
  return cmd;
}

int run_merge(const MergeOptions& o) {
  if (!has_extension(o.output, ".exr")) {
    std::cerr << "dgtex merge: the output must be .exr (got " << o.output << ")\n";
    return 2;
  }
  for (const std::string& in : o.inputs)
    if (same_file(in, o.output)) {
      std::cerr << "dgtex merge: the output " << o.output << " is one of the crops\n";
      return 2;
    }
  const ImageLoad merged = render::merge_crops(o.inputs);
  if (!merged.ok()) {
    std::cerr << "dgtex merge: " << merged.error << '\n';
    return 1;
  }
  if (const std::string e = save_image(merged.image, o.output); !e.empty()) {
    std::cerr << "dgtex merge: " << e << '\n';
    return 1;
  }
  std::cout << "dgtex merge: wrote " << std::filesystem::absolute(o.output).string() << " ("
            << merged.image.width << "x" << merged.image.height << " from " << o.inputs.size()
            << " crops)\n";
  return 0;
}

}  // namespace dgtex::cli
