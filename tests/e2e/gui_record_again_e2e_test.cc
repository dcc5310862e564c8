// End to end under Xvfb: a GUI session whose recording fails (its folder is removed), the red
// banner's "Record to another file..." clicked with xdotool, a folder typed into its path field,
// Start; the banner clears, and the new file loads and re-plans to the bit on its own with
// `tendril replay --verify` (docs/CONVENTIONS.md, Recordings: failures).
#include <filesystem>

#include "tests/e2e/gui_e2e_fixture.h"

namespace tendril::app {
namespace {

using namespace e2e;
using namespace std::chrono_literals;

TEST_F(GuiE2eTest, AFailedRecordingGoesOnInAnotherFile) {
  const std::string state = dir_ + "/state.json";
  const std::string doomed = dir_ + "/doomed";
  std::filesystem::create_directories(doomed);
  const std::string record = doomed + "/session.trec";
  const std::string win = StartApp({"gui", "--scenario", "a1-moving-obstacles", "--dump-state",
                                    state, "--record", record, "--size", "1280x800"},
                                   state, dir_ + "/app.log");
  ASSERT_FALSE(win.empty()) << "no window; see " << dir_;
  std::this_thread::sleep_for(1000ms);
  // The run bar's height (its last drawn rectangle): one row now, three with the banner.
  const auto runbar_height = [](const YAML::Node& n) {
    const YAML::Node r = n["panels"]["runbar"]["rect"];
    return r[3].as<double>() - r[1].as<double>();
  };
  YAML::Node s = ReadState(state);
  ASSERT_TRUE(s && s["panels"]) << "no panels in the dump; log in " << dir_;
  const double one_row = runbar_height(s);

  // The recording's folder goes: the banner says so, the run goes on.
  std::filesystem::remove_all(doomed);
  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && !s["recording_failure"].as<std::string>("").empty() &&
               WidgetCenter(s, "record-again");
      },
      15s))
      << "no banner with its button; log in " << dir_;
  EXPECT_NE(s["recording_failure"].as<std::string>().find(record), std::string::npos);
  const double failed_at = s["time_s"].as<double>();
  EXPECT_TRUE(WaitUntil([&] { return runbar_height(ReadState(state)) > one_row + 30; }, 5s))
      << "the run bar did not grow by the banner";

  Click(win, *WidgetCenter(s, "record-again"));
  ASSERT_TRUE(WaitUntil(
      [&] { return (s = ReadState(state)) && WidgetCenter(s, "record-again-path"); }, 10s))
      << "no path field after the click; log in " << dir_;
  // The default is beside the old file, whose folder is gone: type the test's folder instead
  // (the field opens with the keyboard in it and its text selected).
  std::this_thread::sleep_for(300ms);
  Xdo("type --delay 15 '" + dir_ + "'");
  std::this_thread::sleep_for(400ms);
  s = ReadState(state);
  ASSERT_TRUE(WidgetCenter(s, "record-again-start")) << "no Start button; log in " << dir_;
  Click(win, *WidgetCenter(s, "record-again-start"));

  // The banner clears; the dump names the new file: the next free name in the typed folder.
  const std::string again = dir_ + "/session-2.trec";
  ASSERT_TRUE(WaitUntil(
      [&] {
        s = ReadState(state);
        return s && s["recording_failure"].as<std::string>("x").empty() &&
               s["recording_path"].as<std::string>("") == again;
      },
      10s))
      << "the banner did not clear for " << again << " (" << s["panel_error"] << "); log in "
      << dir_;
  // The run bar is one row again: the banner is gone (the widgets' rectangles are the last
  // drawn, so its height tells).
  EXPECT_TRUE(WaitUntil([&] { return runbar_height(ReadState(state)) <= one_row + 1; }, 5s))
      << "the banner is still drawn";
  bool switch_event = false;
  for (const YAML::Node& e : s["events"]) {
    switch_event = switch_event || e["detail"].as<std::string>("").find("recording to " + again) !=
                                       std::string::npos;
  }
  EXPECT_TRUE(switch_event) << "no event of the switch in the session";
  std::this_thread::sleep_for(1500ms);
  Xdo("key ctrl+q");
  ASSERT_EQ(WaitExit(app_, 20s), 0) << "the GUI did not quit; log in " << dir_;
  app_ = -1;

  // The new file on its own: cycles from after the failure, the switch as its first event.
  const Recording rec = LoadRecording(again);
  ASSERT_GT(rec.cycles.size(), 1000u) << "log in " << dir_;
  EXPECT_GT(rec.cycles[0].time, failed_at);
  ASSERT_FALSE(rec.events.empty());
  EXPECT_EQ(rec.events[0].kind, EventKind::kRecording);
  EXPECT_EQ(rec.events[0].cycle_index, 0u);
  EXPECT_NE(rec.events[0].detail.find(record), std::string::npos) << rec.events[0].detail;
  // It re-plans to the bit, and verify says that it began mid-run.
  const std::string verify = dir_ + "/verify.json";
  const int rc = std::system((std::string(TENDRIL_BINARY) + " replay " + again + " --verify > " +
                              verify + " 2> " + dir_ + "/verify.log")
                                 .c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0) << "see " << verify;
  const YAML::Node v = ReadState(verify);
  EXPECT_EQ(v["cycles"].as<size_t>(0), rec.cycles.size()) << "see " << verify;
  EXPECT_EQ(v["mismatches"].as<long long>(-1), 0) << "see " << verify;
  EXPECT_EQ(v["unverified"].as<long long>(-1), 0) << "see " << verify;
  EXPECT_NEAR(v["started_at_s"].as<double>(-1), rec.cycles[0].time, 1e-6);
  // And replays: its info loads every part's scenario.
  const int info = std::system(
      (std::string(TENDRIL_BINARY) + " replay " + again + " --info > " + dir_ + "/info.json 2>&1")
          .c_str());
  EXPECT_EQ(WEXITSTATUS(info), 0) << "see " << dir_ << "/info.json";
}

}  // namespace
}  // namespace tendril::app
