#include "dgtex/math/norms.hpp"

#include <array>
#include <utility>

namespace dgtex {

namespace {
constexpr std::array<std::pair<Norm, std::string_view>, 5> kNames{{
    {Norm::l1, "L1"},
    {Norm::linf, "Linf"},
    {Norm::heckbert, "heckbert"},
    {Norm::sigma1, "sigma1"},
    {Norm::sqrt_area, "area"},
}};
}  // namespace

std::optional<Norm> parse_norm(std::string_view name) {
  for (const auto& [n, s] : kNames)
    if (s == name) return n;
  return std::nullopt;
}

std::string_view to_string(Norm n) {
  for (const auto& [m, s] : kNames)
    if (m == n) return s;
  return "unknown";
}

}  // namespace dgtex
