// The checks every EnumNames table must pass: each name parses back to its value, and no two
// values share a name (the parse would pick the first).
#pragma once

#include <set>
#include <string_view>

#include <gtest/gtest.h>

#include "firmware/enum_names.hpp"

namespace slimo::testing {

template <typename E>
void expect_round_trip() {
  std::set<std::string_view> seen;
  for (const auto& e : EnumNames<E>::entries) {
    EXPECT_FALSE(e.name.empty());
    EXPECT_TRUE(seen.insert(e.name).second) << "name used twice: " << e.name;
    EXPECT_EQ(name_of(e.value), e.name);
    EXPECT_EQ(parse_name<E>(e.name), e.value) << e.name;
  }
  EXPECT_EQ(names_of<E>().size(), EnumNames<E>::entries.size());
  EXPECT_FALSE(parse_name<E>("no such name"));
}

}  // namespace slimo::testing
