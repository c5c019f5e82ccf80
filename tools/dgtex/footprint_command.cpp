#include "footprint_command.hpp"

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/io/atomic_file.hpp"
#include "figure.hpp"

namespace dgtex::cli {

namespace {

constexpr double kPi = std::numbers::pi;

Mat2<double> rotation(double degrees) {
  const double a = degrees * kPi / 180;
  Mat2<double> r;
  r << std::cos(a), std::sin(a), -std::sin(a), std::cos(a);
  return r;
}
Mat2<double> diag(double a, double b) {
  return Eigen::Vector2d(a, b).asDiagonal();
}

struct Case {
  const char* name;
  Mat2<double> j;  ///< ∂(u,v)/∂(i,j)
};

/// upright 4:1; the same rotated 30° in texture space; thin 12:1 at 60°; and a 8:1 ellipse
/// rotated 45° in *screen* space, Heckbert's worst case.
std::vector<Case> cases() {
  return {{"upright", diag(2, 0.5)},
          {"inclined", Mat2<double>(diag(2, 0.5) * rotation(30))},
          {"thin", Mat2<double>(diag(3, 0.25) * rotation(60))},
          {"45 deg (screen)", Mat2<double>(rotation(45) * diag(2.4, 0.3))}};
}

struct Shape {
  const char* label;
  std::array<float, 3> rgb;
};
const Shape kEllipse{"ellipse (sigma1, sigma2)", {0, 0, 0}};
const Shape kParallelogram{"parallelogram Q J", {0.55f, 0.55f, 0.55f}};
const Shape kRectangle{"rectangle (du, dv)", {0.6f, 0.4f, 0.1f}};
const std::pair<Norm, Shape> kCircles[] = {
    {Norm::l1, {"L1 circle", {0.85f, 0.1f, 0.1f}}},
    {Norm::linf, {"Linf circle", {1.0f, 0.55f, 0.0f}}},
    {Norm::heckbert, {"Heckbert circle", {0.1f, 0.3f, 0.9f}}},
    {Norm::sigma1, {"sigma1 circle", {0.0f, 0.6f, 0.2f}}},
    {Norm::sqrt_area, {"sqrt|det J| circle", {0.6f, 0.2f, 0.7f}}},
};

Figure draw(const std::vector<Case>& cs) {
  const int panel = 420, top = 40;
  Figure fig;
  fig.width = panel * int(cs.size());
  fig.height = panel + top;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    Footprint<double> f;
    f.duv_dij = cs[c].j;
    f.status = Status::ok;
    // Scale so that the largest shape (the L1/L∞ circle or the rectangle) fits the panel.
    double extent = std::max(
        {f.circle_diameter(Norm::l1), f.circle_diameter(Norm::linf), f.rectangle().maxCoeff()});
    const double scale = 0.9 * panel / extent;
    const double cx = panel * (c + 0.5), cy = top + panel * 0.5;
    auto to_px = [&](double u, double v) {  // texture u right, v up
      return std::array<double, 2>{cx + scale * u, cy - scale * v};
    };
    auto add = [&](const Shape& s, std::vector<std::array<double, 2>> pts, double width) {
      fig.strokes.push_back({std::move(pts), s.rgb, width, true, s.label});
    };
    std::vector<std::array<double, 2>> pts;
    const Vec2<double> r = f.rectangle() / 2;
    add(kRectangle,
        {to_px(-r(0), -r(1)), to_px(r(0), -r(1)), to_px(r(0), r(1)), to_px(-r(0), r(1))}, 1.5);
    const auto q = f.parallelogram();
    for (int k = 0; k < 4; ++k)
      pts.push_back(to_px(q(k, 0), q(k, 1)));
    add(kParallelogram, pts, 2);
    // Circles from widest to narrowest stroke, so that coinciding circles show as nested bands.
    double width = 7;
    for (const auto& [norm, shape] : kCircles) {
      pts.clear();
      const double radius = f.circle_diameter(norm) / 2;
      for (int k = 0; k < 256; ++k) {
        const double th = 2 * kPi * k / 256;
        pts.push_back(to_px(radius * std::cos(th), radius * std::sin(th)));
      }
      add(shape, pts, width);
      width -= 1.25;
    }
    pts.clear();
    for (int k = 0; k < 256; ++k) {  // §1.10: ½[cos θ sin θ]·J, the inscribed disc's image
      const double th = 2 * kPi * k / 256;
      const Vec2<double> p = 0.5 * Vec2<double>(std::cos(th), std::sin(th)) * f.duv_dij;
      pts.push_back(to_px(p(0), p(1)));
    }
    add(kEllipse, pts, 2.5);
    fig.strokes.push_back(
        {{{panel * double(c), double(top)}, {panel * double(c), double(top + panel)}},
         {0.85f, 0.85f, 0.85f},
         1,
         false,
         "panel border"});
    fig.texts.push_back({{panel * c + 10.0, 24.0}, cs[c].name});
  }
  double y = top + 20;
  for (const auto& [norm, shape] : kCircles) {
    fig.texts.push_back({{fig.width - 190.0, y}, shape.label});
    y += 18;
  }
  return fig;
}

/// formulas.md §13's claims, measured on `n` seeded random Jacobians (half Gaussian entries,
/// half R(α)·diag(s1, s2)·R(β) with anisotropy up to 55:1).
void print_table(int n) {
  std::mt19937_64 g(74);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni(0, 1);
  int l1_below = 0, linf_below = 0, l1_biggest = 0, linf_below_heck = 0, max_ok = 0;
  double heck_min = 1e9, l1_lo = 1e9, l1_hi = 0;
  std::vector<double> heck_ratio;
  for (int k = 0; k < n; ++k) {
    Mat2<double> j;
    if (k % 2 == 0) {
      j << normal(g), normal(g), normal(g), normal(g);
    } else {
      const double s1 = 0.1 + 9.9 * uni(g), ratio = 1 + 54 * uni(g);
      j = rotation(360 * uni(g)) * diag(s1, s1 / ratio) * rotation(360 * uni(g));
    }
    const double l1 = norm_l1(j), linf = norm_linf(j), heck = norm_heckbert(j), s = sigma1(j);
    l1_below += l1 < s;
    linf_below += linf < s;
    l1_biggest += l1 >= std::max({linf, heck, s});
    linf_below_heck += linf < heck;
    max_ok += std::max(l1, linf) >= s * (1 - 1e-12);
    heck_ratio.push_back(heck / s);
    heck_min = std::min(heck_min, heck / s);
    l1_lo = std::min(l1_lo, l1 / s), l1_hi = std::max(l1_hi, l1 / s);
  }
  std::sort(heck_ratio.begin(), heck_ratio.end());
  const auto pct = [n](int c) { return 100.0 * c / n; };
  std::printf("| claim in the seed | measured on %d random Jacobians |\n|---|---|\n", n);
  std::printf("| \"L1 always circumscribes the ellipse\" | false: L1 < sigma1 in %.1f%% |\n",
              pct(l1_below));
  std::printf("| \"Linf always circumscribes the ellipse\" | false: Linf < sigma1 in %.1f%% |\n",
              pct(linf_below));
  std::printf("| max(L1, Linf) >= sigma1 | holds in %.1f%% |\n", pct(max_ok));
  std::printf("| \"L1 always yields the biggest circle\" | false: biggest in %.1f%% only |\n",
              pct(l1_biggest));
  std::printf("| \"Linf >= Heckbert\" | false: fails in %.1f%% |\n", pct(linf_below_heck));
  std::printf(
      "| \"Heckbert is very close to the major axis\" | Heckbert/sigma1: min %.4f, 5%% %.4f, "
      "median %.4f (never > 1) |\n",
      heck_min, heck_ratio[n / 20], heck_ratio[n / 2]);
  std::printf("| L1/sigma1 range | [%.3f, %.3f] (theory [1/sqrt2, sqrt2]) |\n", l1_lo, l1_hi);
}

}  // namespace

CLI::App* add_footprint_command(CLI::App& app, FootprintOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "footprint", "Draw the pixel footprint and the circles of each matrix norm (seed §13)");
  cmd->add_option("-o,--output", o.output, "Output path without extension (.svg and .png)")
      ->capture_default_str();
  cmd->add_flag("--table", o.table, "Print formulas.md §13's claims measured on random Jacobians");
  cmd->add_option("--samples", o.samples, "Random Jacobians for --table")
      ->check(CLI::Range(1000, 10000000))
      ->capture_default_str();
  return cmd;
}

int run_footprint(const FootprintOptions& o) {
  const Figure fig = draw(cases());
  const std::string svg = o.output + ".svg", png = o.output + ".png";
  if (const std::string err = write_text_atomically(svg, to_svg(fig)); !err.empty()) {
    std::cerr << "dgtex footprint: " << err << '\n';
    return 1;
  }
  if (const std::string err = write_raster(fig, png); !err.empty()) {
    std::cerr << "dgtex footprint: " << err << '\n';
    return 1;
  }
  std::cout << svg << '\n' << png << '\n';
  if (o.table) print_table(o.samples);
  return 0;
}

}  // namespace dgtex::cli
