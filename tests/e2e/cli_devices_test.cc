// `tendril run --plant emulator|prototype`, `--fault` and `tendril emulate` as a user runs them:
// exit codes, summary keys, error messages naming the device.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "tests/e2e/tendril_process.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

using cli_testing::Result;

// Runs the tendril binary with `args`; stderr is folded into the output.
Result Tendril(const std::string& args) { return cli_testing::RunTendril(args); }

bool Has(const std::string& out, const std::string& what) {
  return out.find(what) != std::string::npos;
}

TEST(CliDevices, EmulatorRunReportsLinkAndFaultTimes) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string rec = tmp_dir.File("emulator_link.trec");
  const Result r = Tendril(
      "run --scenario e-prototype-line --plant emulator --duration 1.5 "
      "--fault drive-fault@0.5+0.2 --rearm-after 0.2 --record " +
      rec);
  // Re-armed after the fault and not holding at the end: a success.
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key :
       {"\"plant\": \"emulator\"", "\"link\"", "\"tracker_frames\"", "\"crc_errors\"",
        "\"motor_commands\"", "\"reconnects\"", "\"motion_after_hold_m\"", "\"injected_at_s\": 0.5",
        "\"detected_as\": \"drive-fault\"", "\"hold_at_s\"", "\"drive_late_replies\"",
        "\"drive_lost_replies\"", "\"tracker_late_replies\"", "\"tracker_lost_replies\"",
        "\"ended_in_hold\": false", "\"exit_reason\": \"re-armed after faults\""}) {
    EXPECT_TRUE(Has(r.out, key)) << key << "\n" << r.out;
  }
  EXPECT_FALSE(Has(r.out, "\"detected_at_s\": null")) << r.out;
  // The recording carries the link counts: one after a simulated second and the last ones.
  const Result info = Tendril("replay " + rec + " --info --headless");
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_TRUE(Has(info.out, "\"link_records\": 2")) << info.out;
  EXPECT_TRUE(Has(info.out, "\"drive_late_replies\": ")) << info.out;
  EXPECT_FALSE(Has(info.out, "\"motor_commands\": 0,")) << info.out;
}

// A run that ends in HOLD is a runtime fault (exit 3), and the summary says why.
TEST(CliDevices, RunEndingInHoldExitsThree) {
  const Result r = Tendril(
      "run --scenario e-prototype-line --plant emulator --duration 1.2 --fault drive-fault@0.5");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(Has(r.out, "\"ended_in_hold\": true")) << r.out;
  EXPECT_TRUE(Has(r.out, "\"exit_reason\": \"ended in HOLD (drive-fault)\"")) << r.out;
  EXPECT_FALSE(Has(r.out, "\"hold_at_s\": null")) << r.out;
}

// Reply jitter alone is no fault: counted in the link, exit 0.
TEST(CliDevices, ReplyJitterAloneIsNoFault) {
  const Result r = Tendril(
      "run --scenario e-prototype-line --plant emulator --duration 2 --fault reply-jitter@0+2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Has(r.out, "\"ended_in_hold\": false")) << r.out;
  EXPECT_TRUE(Has(r.out, "\"exit_reason\": \"completed\"")) << r.out;
}

// Durations and sizes a run cannot hold are bad input (exit 2), never an abort.
TEST(CliDevices, UnrunnableDurationsAreUsageErrors) {
  for (const char* d : {"1e12", "2e6", "nan", "-1", "inf"}) {
    const Result r = Tendril(std::string("run --scenario e-prototype-line --duration ") + d);
    EXPECT_EQ(r.code, 2) << d << ": " << r.out;
    EXPECT_TRUE(Has(r.out, "--duration")) << d << ": " << r.out;
  }
  Result r = Tendril("run --scenario e-prototype-line --duration 2e5 --csv /dev/null");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "--csv")) << r.out;
  const testing_support::TempDir shots("shots");
  r = Tendril("run --scenario e-prototype-line --duration 10 --screenshots " + shots.path() +
              " --every 1e-5");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Has(r.out, "--every")) << r.out;
}

// `tendril emulate` on pseudo-terminals and `tendril run --plant prototype` as two processes,
// as with real devices: every fault kind reaches HOLD, its time is in the summary, exit 3.
TEST(CliDevices, PrototypePlantReportsHoldForEveryFaultKind) {
  for (const char* fault :
       {"tracker-unplug", "crc-errors", "stale-frames", "tracker-error-reply",
        "obstacle-coil-missing", "motor-timeout", "drive-fault", "motor-silence"}) {
    const std::string cmd = std::string(TENDRIL_BINARY) +
                            " emulate prototype --scenario e-prototype-line --duration 4 --fault " +
                            fault + "@2 2>/dev/null";
    FILE* emu = popen(cmd.c_str(), "r");
    ASSERT_NE(emu, nullptr);
    std::array<char, 512> line{};
    ASSERT_NE(fgets(line.data(), line.size(), emu), nullptr) << fault;
    const std::string json = line.data();
    auto field = [&](const std::string& key) {
      const size_t k = json.find("\"" + key + "\": \"");
      if (k == std::string::npos) return std::string();
      const size_t b = k + key.size() + 5;
      return json.substr(b, json.find('"', b) - b);
    };
    const Result r = Tendril("run --scenario e-prototype-line --plant prototype --tracker " +
                             field("tracker") + " --motors " + field("motors") + " --duration 3");
    pclose(emu);
    EXPECT_EQ(r.code, 3) << fault << ": " << r.out;
    EXPECT_TRUE(Has(r.out, "\"ended_in_hold\": true")) << fault << ": " << r.out;
    EXPECT_TRUE(Has(r.out, "\"hold_at_s\": ")) << fault << ": " << r.out;
    EXPECT_FALSE(Has(r.out, "\"hold_at_s\": null")) << fault << ": " << r.out;
    // The onset to zero velocity at every drive, reported with the fault.
    EXPECT_TRUE(Has(r.out, "\"zero_velocity_ms\": ")) << fault << ": " << r.out;
    EXPECT_FALSE(Has(r.out, "\"zero_velocity_ms\": null")) << fault << ": " << r.out;
    EXPECT_FALSE(Has(r.out, "\"detected_at_s\": null")) << fault << ": " << r.out;
  }
}

// A planner NaN on the simulated plant holds the run to its end: exit 3 (was 0 before runs
// reported their faults in the exit code).
TEST(CliDevices, PlannerNanOnTheSimulatedPlantIsRefused) {
  const Result r =
      Tendril("run --scenario e-prototype-line --duration 0.5 --fault planner-nan@0.2");
  ASSERT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(Has(r.out, "\"ended_in_hold\": true")) << r.out;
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
