// `tendril run --plant emulator|prototype`, `--fault` and `tendril emulate` as a user runs them:
// exit codes, summary keys, error messages naming the device.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "tests/e2e/tendril_process.h"

namespace tendril {
namespace {

using cli_testing::Result;

// Runs the tendril binary with `args`; stderr is folded into the output.
Result Tendril(const std::string& args) { return cli_testing::RunTendril(args); }

bool Has(const std::string& out, const std::string& what) {
  return out.find(what) != std::string::npos;
}

TEST(CliDevices, EmulatorRunReportsLinkAndFaultTimes) {
  const Result r = Tendril(
      "run --scenario e-prototype-line --plant emulator --duration 1.5 "
      "--fault drive-fault@0.5+0.2 --rearm-after 0.2");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"plant\": \"emulator\"", "\"link\"", "\"tracker_frames\"", "\"crc_errors\"",
        "\"motor_commands\"", "\"reconnects\"", "\"motion_after_hold_m\"", "\"injected_at_s\": 0.5",
        "\"detected_as\": \"drive-fault\"", "\"hold_at_s\""}) {
    EXPECT_TRUE(Has(r.out, key)) << key << "\n" << r.out;
  }
  EXPECT_FALSE(Has(r.out, "\"detected_at_s\": null")) << r.out;
}

TEST(CliDevices, PlannerNanOnTheSimulatedPlantIsRefused) {
  const Result r =
      Tendril("run --scenario e-prototype-line --duration 0.5 --fault planner-nan@0.2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "\"name\": \"planner-nan\"")) << r.out;
  EXPECT_TRUE(Has(r.out, "\"detected_as\": \"bad-command\"")) << r.out;
  EXPECT_TRUE(Has(r.out, "\"link\": null")) << r.out;
}

TEST(CliDevices, BadDeviceOptionsAreUsageErrors) {
  Result r = Tendril("run --scenario e-prototype-line --plant emulator --fault bogus@1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "tracker-unplug")) << r.out;  // lists the known faults
  r = Tendril("run --scenario e-prototype-line --fault crc-errors@1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "--plant emulator")) << r.out;
  r = Tendril("run --scenario e-prototype-line --plant emulator --fault crc-errors@-1");
  EXPECT_EQ(r.code, 2) << r.out;
  r = Tendril("run --scenario e-prototype-line --plant prototype");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "--tracker")) << r.out;
  r = Tendril("run --scenario e-prototype-line --plant robot");
  EXPECT_EQ(r.code, 2) << r.out;
  r = Tendril("run --scenario a1-moving-obstacles --plant emulator");
  EXPECT_EQ(r.code, 2) << r.out;  // three segments: not the prototype
}

TEST(CliDevices, MissingDeviceIsARuntimeFaultNamingIt) {
  const Result r = Tendril(
      "run --scenario e-prototype-line --plant prototype --tracker /dev/tendril-no-such-tty "
      "--motors /dev/tendril-no-such-tty2 --duration 0.1");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(Has(r.out, "/dev/tendril-no-such-tty")) << r.out;
}

TEST(CliDevices, EmulatePrintsBothPtys) {
  const Result r = Tendril("emulate prototype --duration 0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "\"tracker\": \"/dev/pts/")) << r.out;
  EXPECT_TRUE(Has(r.out, "\"motors\": \"/dev/pts/")) << r.out;
  EXPECT_EQ(Tendril("emulate toaster").code, 2);
}

}  // namespace
}  // namespace tendril
