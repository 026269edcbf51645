// io::check_distinct and io::check_input_file: two files of a command on one path, and a
// folder given as a file, are refused with the names the user gave.
#include "io/output_paths.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace {

namespace fs = std::filesystem;
const fs::path kOut = fs::path(SLIMO_TEST_OUTPUT_DIR) / "io_paths";

std::string error_of(const auto& body) {
  try {
    body();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OutputPaths, TwoSpellingsOfOneFileAreRefused) {
  fs::create_directories(kOut / "sub");
  const fs::path a = kOut / "a.csv";
  const fs::path b = kOut / "sub" / ".." / "a.csv";  // not created yet: still one file
  EXPECT_EQ(
      error_of([&] {
        slimo::io::check_distinct({{"--trace", a}, {"--candump", b}});
      }),
      "--trace and --candump name one file, " + a.string() + ": give each output its own path");
}

TEST(OutputPaths, DistinctEmptyAndDevicePathsPass) {
  const fs::path a = kOut / "a.csv";
  EXPECT_EQ(error_of([&] {
              slimo::io::check_distinct({{"--trace", a},
                                         {"--candump", kOut / "b.log"},
                                         {"--plot", ""},
                                         {"--params", ""},
                                         {"--x", "/dev/null"},
                                         {"--y", "/dev/null"}});
            }),
            "(no error)");
}

TEST(OutputPaths, AFolderOrAMissingFileIsNamed) {
  fs::create_directories(kOut);
  EXPECT_EQ(error_of([] { slimo::io::check_input_file(kOut); }),
            kOut.string() + ": is a folder, not a file; name the file in it");
  EXPECT_EQ(error_of([] { slimo::io::check_input_file(kOut / "none.toml"); }),
            (kOut / "none.toml").string() + ": no such file");
}

}  // namespace
