// Names of enum values, one table per enum, owned by the module that owns the enum: the CLI's
// option checks, the scene parser's choices and the AOV code all read the same table, so a
// spelling exists once. A table is a constexpr std::array of {name, value}.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dgtex {

template <class E>
struct NamedValue {
  std::string_view name;
  E value;
};

/// The value spelled `name` (case-sensitive), or nullopt.
template <class E, std::size_t N>
constexpr std::optional<E> parse_name(const std::array<NamedValue<E>, N>& table,
                                      std::string_view name) {
  for (const NamedValue<E>& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

/// The name of `value` ("" for a value the table does not list).
template <class E, std::size_t N>
constexpr std::string_view name_of(const std::array<NamedValue<E>, N>& table, E value) {
  for (const NamedValue<E>& e : table)
    if (e.value == value) return e.name;
  return {};
}

/// Every name, in the table's order (for CLI checks and "expected one of …" messages).
template <class E, std::size_t N>
std::vector<std::string> all_names(const std::array<NamedValue<E>, N>& table) {
  std::vector<std::string> out;
  for (const NamedValue<E>& e : table)
    out.emplace_back(e.name);
  return out;
}

}  // namespace dgtex
