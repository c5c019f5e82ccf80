// The Status name table: every status, in order, once (the Python package's dgtex.Status codes
// are the table's indices), and a phrase for each.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dgtex/math/status.hpp"

namespace dgtex {
namespace {

TEST(StatusTest, TheNameTableListsEveryStatusInOrder) {
  std::set<std::string> names;
  for (std::size_t k = 0; k < kStatusNames.size(); ++k) {
    EXPECT_EQ(int(kStatusNames[k].value), int(k)) << kStatusNames[k].name;
    EXPECT_TRUE(names.insert(std::string(kStatusNames[k].name)).second) << kStatusNames[k].name;
    EXPECT_EQ(parse_name(kStatusNames, kStatusNames[k].name), kStatusNames[k].value);
    EXPECT_FALSE(to_string(kStatusNames[k].value).empty());
  }
  EXPECT_EQ(kStatusNames.back().value, Status::invalid_parameter);
  EXPECT_EQ(name_of(kStatusNames, Status::edge_on), "edge_on");
}

}  // namespace
}  // namespace dgtex
