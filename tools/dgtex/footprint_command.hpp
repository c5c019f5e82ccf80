// `dgtex footprint`: the §13 norm figures — for a few Jacobians, the pixel's ellipse,
// parallelogram and rectangle and the circles of L1, L∞, Heckbert, σ1 and √|det| in texture
// space (SVG and PNG) — and the table of formulas.md §13's claims measured on random Jacobians.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dgtex::cli {

struct FootprintOptions {
  std::string output = "footprint";  ///< writes output.svg and output.png
  bool table = false;                ///< print the measured-claims table (markdown)
  int samples = 100000;
};

CLI::App* add_footprint_command(CLI::App& app, FootprintOptions& options);
int run_footprint(const FootprintOptions& options);

}  // namespace dgtex::cli
