// docs/units.md names every plant parameter, gain, limit, trace column and result key that
// the code has (issue 16, 1): a name added to the code and not to the page fails here.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "plant_models/plant_parameters.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;

const std::string& units_page() {
  static const std::string text = testing::slurp(fs::path(SLIMO_SOURCE_DIR) / "docs" / "units.md");
  return text;
}

void expect_named(const std::string& name, const std::string& where) {
  EXPECT_NE(units_page().find("`" + name + "`"), std::string::npos)
      << "docs/units.md does not name `" << name << "` (" << where << ")";
}

TEST(UnitsDoc, NamesEveryPlantParameter) {
  ASSERT_FALSE(units_page().empty());
  for (const auto& d : plant_models::parameter_descriptors()) {
    expect_named(std::string(d.name), "a plant parameter");
  }
}

TEST(UnitsDoc, NamesEveryGainAndLimitOfEveryMotorStructure) {
  for (const char* design :
       {"--structure speed", "--structure position", "--structure position-integrator",
        "--plant two-mass --structure two-mass-complete",
        "--plant two-mass --structure two-mass-partial",
        "--plant two-mass --structure two-mass-load"}) {
    for (const char* units : {"pu", "si"}) {
      const auto r = run_slimo(std::string("design --json --units ") + units + " " + design);
      ASSERT_EQ(r.status, 0) << design << ": " << r.err;
      const auto j = r.json();
      for (const auto& [name, value] : j["gains"].items()) {
        expect_named(name, design);
      }
      for (const auto& [name, value] : j["limits"].items()) {
        if (name != "speed_limit") {  // the limiter's kind, not a quantity
          expect_named(name, design);
        }
      }
    }
  }
}

TEST(UnitsDoc, NamesEveryTraceColumnAndResultKey) {
  for (const std::string run : {"--plant rigid", "--plant two-mass", "--plant rigid --units si",
                                "--plant two-mass --units si", "--structure speed --units si"}) {
    const fs::path trace = fs::path(SLIMO_TEST_OUTPUT_DIR) / "units_doc_trace.csv";
    const auto r = run_slimo("sil --duration 0.02 --json " + run + " --trace " + trace.string());
    ASSERT_EQ(r.status, 0) << run << ": " << r.err;
    std::ifstream f(trace);
    std::string header;
    std::getline(f, header);
    std::size_t start = 0;
    while (start <= header.size()) {
      const std::size_t end = std::min(header.find(',', start), header.size());
      expect_named(header.substr(start, end - start), "a trace column of sil " + run);
      start = end + 1;
    }
    const auto result = r.json();
    for (const auto& [key, value] : result.items()) {
      expect_named(key, "a key of slimo sil --json " + run);
    }
  }
}

// The README's complete SI plant file is the example file itself, every line of it.
TEST(UnitsDoc, TheReadmesPlantFileIsTheExampleFile) {
  const std::string readme = testing::slurp(fs::path(SLIMO_SOURCE_DIR) / "README.md");
  const std::string file =
      testing::slurp(fs::path(SLIMO_SOURCE_DIR) / "scenarios/plants/maxon-f2260-881.toml");
  EXPECT_NE(readme.find("```toml\n" + file + "```"), std::string::npos);
}

}  // namespace
}  // namespace slimo
