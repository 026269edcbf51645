// A drive on its own axis (`slimo identify --bus B` without --sil, issue 17): the host
// downloads the set, enables the drive, starts the experiment and records what the drive
// streams; the fit is a log's. On QEMU's mps2-an386, which has no power stage: the plain
// drive image, whose encoders read a motor at rest, and the emulated-axis image, the same
// drive on an emulated rigid axis (hal/mps2_an386/emulated_axis.hpp: T_m = 0.5 s, no
// friction, an ideal current loop).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "can/bus_factory.hpp"
#include "sil/pil/qemu_target.hpp"
#include "tests/support/run_slimo.hpp"

namespace slimo {
namespace {

namespace fs = std::filesystem;
using testing::run_slimo;

const fs::path kImages = SLIMO_TARGET_IMAGE_DIR;
const fs::path kOut = SLIMO_TEST_OUTPUT_DIR;

pil::QemuSettings image(const char* name) {
  pil::QemuSettings q;
  q.image = kImages / name;
  return q;
}

// The set the experiment runs with: the design for a rigid axis of T_m 0.5 s (its gains are
// not used; T_E, k_i and the limits are).
fs::path experiment_set() {
  fs::path set = kOut / "own_axis_set.toml";
  const auto d = run_slimo("design --set T_m=0.5 --speed-limit fixed --params-out " + set.string());
  EXPECT_EQ(d.status, 0) << d.err;
  return set;
}

TEST(OwnAxis, TheEmulatedAxisIsIdentifiedByItsDrive) {
  pil::QemuTarget target(image("slimo-mps2-an386-emulated-axis.elf"));
  const fs::path log = kOut / "own_axis.log";
  const auto r = run_slimo("identify --bus " + target.bus() + " --kind rigid --params " +
                           experiment_set().string() + " --candump " + log.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err << target.log();
  const auto j = r.json();
  EXPECT_EQ(j["source"], "drive");
  EXPECT_EQ(j["drive_bus"], target.bus());
  EXPECT_EQ(j["experiment"]["samples"], 1200);
  // The targets: T_m within 2 %, the Coulomb friction (none) within 0.003.
  EXPECT_NEAR(j["parameters"]["T_m"].get<double>(), 0.5, 0.01);
  EXPECT_NEAR(j["parameters"]["coulomb"].get<double>(), 0.0, 0.003);
  // The session's log is a candump log that decodes whole: the download, the enable, the
  // experiment's set and every sample the drive streamed.
  const auto decoded = run_slimo("decode " + log.string());
  EXPECT_EQ(decoded.status, 0) << decoded.err;
  std::size_t samples = 0;
  for (std::size_t at = 0; (at = decoded.out.find("IdentificationSample", at)) != std::string::npos;
       ++at) {
    ++samples;
  }
  EXPECT_EQ(samples, 1200U);
  EXPECT_NE(decoded.out.find("ParameterCommit"), std::string::npos);
  // The experiment over, the drive is left disabled, its bridge inhibited.
  const auto monitor = run_slimo("monitor --bus " + target.bus() + " --duration 0.6 --plain");
  EXPECT_NE(monitor.out.find("state=0 (Disabled)"), std::string::npos) << monitor.out;
  EXPECT_NE(monitor.out.find("bridge_enabled=0"), std::string::npos) << monitor.out;
}

// `slimo commission --bus B` without --sil: identified on the drive's own axis, designed,
// downloaded and verified by a step the drive makes from where the axis stands, its figures
// from the drive's telemetry; the prediction is the identified model's in the SIL.
TEST(OwnAxis, TheEmulatedAxisIsCommissionedOnItsDrive) {
  pil::QemuTarget target(image("slimo-mps2-an386-emulated-axis.elf"));
  const fs::path log = kOut / "own_axis_commission.log";
  const auto r = run_slimo("commission --bus " + target.bus() + " --kind rigid --params " +
                           experiment_set().string() + " --candump " + log.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err << target.log();
  const auto j = r.json();
  EXPECT_EQ(j["verdict"], "commissioned");
  EXPECT_FALSE(j.contains("true_axis"));  // only the SIL knows the axis
  EXPECT_NEAR(j["identified"]["parameters"]["T_m"].get<double>(), 0.5, 0.01);
  const auto& measured = j["measured"];
  const auto& predicted = j["predicted"];
  EXPECT_EQ(measured["outcome"], "settled");
  EXPECT_NEAR(measured["overshoot_pct"].get<double>(), predicted["overshoot_pct"].get<double>(),
              1.0);
  const double rise = predicted["rise_time_90_s"].get<double>();
  EXPECT_NEAR(measured["rise_time_90_s"].get<double>(), rise, 0.1 * rise);
  // The verification's log: the designed set's download, the step's set point, the telemetry
  // of every step (the run's duration over T_E), decoded whole.
  const auto decoded =
      run_slimo("decode " + (kOut / "own_axis_commission-verification.log").string());
  EXPECT_EQ(decoded.status, 0) << decoded.err;
  EXPECT_NE(decoded.out.find("ParameterCommit"), std::string::npos);
  EXPECT_NE(decoded.out.find("PositionSetpoint"), std::string::npos);
}

// An experiment whose window is too small faults on the drive (exit 3, with what to change);
// the next run finds the fault latched and names it, and clears it only when asked.
TEST(OwnAxis, AFaultFromBeforeIsNamedAndClearedOnlyWhenAsked) {
  pil::QemuTarget target(image("slimo-mps2-an386-emulated-axis.elf"));
  const fs::path narrow = kOut / "own_axis_narrow.toml";
  {
    std::ofstream f(narrow);
    f << "[experiment]\ntravel = 0.005\n";
  }
  const std::string run =
      "identify --bus " + target.bus() + " --kind rigid --params " + experiment_set().string();
  const auto faulted = run_slimo(run + " --experiment " + narrow.string());
  EXPECT_EQ(faulted.status, 3) << faulted.err << target.log();
  EXPECT_NE(faulted.err.find("widen the experiment's travel"), std::string::npos) << faulted.err;
  const auto latched = run_slimo(run);
  EXPECT_EQ(latched.status, 2) << latched.err;
  EXPECT_NE(latched.err.find("is FAULT with identification left its travel (10) from before"),
            std::string::npos)
      << latched.err;
  const auto cleared = run_slimo(run + " --clear-faults --json");
  ASSERT_EQ(cleared.status, 0) << cleared.err;
  EXPECT_NE(cleared.json()["warnings"].dump().find("cleared (--clear-faults)"), std::string::npos);
}

// The plain drive image's encoders read a motor at rest: the experiment runs, the drive
// streams its samples, and the identification says the axis did not move (exit 5).
TEST(OwnAxis, AnAxisThatDoesNotMoveIsNotIdentified) {
  pil::QemuTarget target(image("slimo-mps2-an386-drive.elf"));
  const auto r = run_slimo("identify --bus " + target.bus() + " --kind rigid --params " +
                           experiment_set().string());
  EXPECT_EQ(r.status, 5) << r.err << target.log();
  EXPECT_NE(r.err.find("the axis moved 0 counts"), std::string::npos) << r.err;
}

// A fresh board holds no parameter set: without --params the drive cannot run the experiment,
// and the message says what to give. Flags of the simulated axis are refused.
TEST(OwnAxis, ADriveWithoutASetOrASimulatedFlagIsRefused) {
  pil::QemuTarget target(image("slimo-mps2-an386-drive.elf"));
  const auto no_set = run_slimo("identify --bus " + target.bus() + " --kind rigid");
  EXPECT_EQ(no_set.status, 2) << no_set.err;
  EXPECT_NE(no_set.err.find("holds no valid parameter set"), std::string::npos) << no_set.err;
  EXPECT_NE(no_set.err.find("give --params FILE"), std::string::npos) << no_set.err;
  const auto friction =
      run_slimo("identify --bus " + target.bus() + " --kind rigid --friction 0.02");
  EXPECT_EQ(friction.status, 2);
  EXPECT_NE(friction.err.find("--friction describes the simulated axis"), std::string::npos)
      << friction.err;
  const auto no_kind = run_slimo("identify --bus " + target.bus());
  EXPECT_EQ(no_kind.status, 2);
  EXPECT_NE(no_kind.err.find("give --kind"), std::string::npos) << no_kind.err;
}

}  // namespace
}  // namespace slimo
