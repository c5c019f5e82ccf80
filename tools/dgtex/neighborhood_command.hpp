// `dgtex neighborhood`: the Neighborhood of a built-in surface at a point, as JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace dgtex::cli {

struct NeighborhoodOptions {
  std::string surface = "torus";
  double u = 0.125;
  double v = 0.2;
  std::vector<double> point;  ///< implicit surfaces: the point (x,y,z); default: on the surface
  std::string precision = "double";
};

/// Adds the subcommand; `options` must outlive the parse.
CLI::App* add_neighborhood_command(CLI::App& app, NeighborhoodOptions& options);

/// Prints the JSON to stdout. Returns the process exit code (0 ok, 1 invalid neighbourhood).
int run_neighborhood(const NeighborhoodOptions& options);

}  // namespace dgtex::cli
