// io::OutputFile: a write that cannot happen is an error naming the path and the reason.
#include "io/output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

const std::filesystem::path kOut = std::filesystem::path(SLIMO_TEST_OUTPUT_DIR) / "io";

std::string error_of(const auto& body) {
  try {
    body();
  } catch (const slimo::io::OutputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OutputFile, WritesAndClosesAFile) {
  std::filesystem::create_directories(kOut);
  slimo::io::write_file(kOut / "a.txt", "one\ntwo\n");
  std::ifstream in(kOut / "a.txt");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "one\ntwo\n");
}

TEST(OutputFile, AFullDeviceFailsAtCloseWithThePathAndTheReason) {
  const std::string e = error_of([] { slimo::io::write_file("/dev/full", "x"); });
  EXPECT_EQ(e, "cannot write /dev/full: No space left on device");
}

TEST(OutputFile, ADirectoryIsRefusedAtOpen) {
  std::filesystem::create_directories(kOut);
  const std::string e = error_of([] { slimo::io::OutputFile f(kOut); });
  EXPECT_EQ(e, "cannot write " + kOut.string() + ": it is a directory");
}

TEST(OutputFile, AMissingFolderIsRefusedAtOpen) {
  const std::string e = error_of([] { slimo::io::OutputFile f(kOut / "no" / "such.csv"); });
  EXPECT_EQ(e,
            "cannot write " + (kOut / "no" / "such.csv").string() + ": No such file or directory");
}

TEST(OutputFile, AWriteAfterCloseIsAnError) {
  std::filesystem::create_directories(kOut);
  slimo::io::OutputFile f(kOut / "b.txt");
  f.close();
  EXPECT_NE(error_of([&] { f.write("late"); }).find("the file is closed"), std::string::npos);
}

}  // namespace
