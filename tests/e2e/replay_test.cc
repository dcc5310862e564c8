// Record -> replay -> plot, as a user runs them.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "core/record/recording.h"
#include "platform/png_io.h"
#include "tests/e2e/tendril_process.h"

namespace {

// A directory of this process's own: ctest runs test processes side by side, and a fixed name
// under the shared temporary directory would let two of them write the same file.
std::string TestDir() {
  static const std::string dir = [] {
    const std::string d = ::testing::TempDir() + "/tendril-replay-" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0755);
    return d;
  }();
  return dir;
}

int Tendril(const std::string& args, std::string* out = nullptr) {
  const tendril::cli_testing::Result r =
      tendril::cli_testing::RunTendril(args, "env -u DISPLAY -u WAYLAND_DISPLAY ");
  if (out) *out = r.out;
  return r.code;
}

TEST(ReplayCli, RecordThenPlotEveryFigure) {
  const std::string dir = TestDir();
  const std::string rec = dir + "/e.trec";
  ASSERT_EQ(Tendril("run --scenario e-prototype-line --duration 30 --record " + rec), 0);
  std::string out;
  ASSERT_EQ(Tendril("replay " + rec + " --info", &out), 0) << out;
  EXPECT_NE(out.find("\"cycles\": 30000"), std::string::npos) << out;
  for (const char* fig : {"distances", "strains", "tip"}) {
    const std::string png = dir + "/" + fig + ".png";
    ASSERT_EQ(Tendril("plot " + rec + " --figure " + fig + " --size 600x400 --out " + png +
                          " --csv " + dir + "/" + fig + ".csv",
                      &out),
              0)
        << out;
    tendril::render::Image img;
    std::string error;
    ASSERT_TRUE(tendril::app::ReadPng(png, &img, &error)) << error;
    ASSERT_EQ(img.width, 600);
    // A white page with dark axes and coloured curves: count non-white pixels.
    int ink = 0, red = 0;
    for (int i = 0; i < img.width * img.height; ++i) {
      const unsigned char* p = &img.rgba[4 * i];
      ink += p[0] < 200 || p[1] < 200 || p[2] < 200;
      red += p[0] > 180 && p[1] < 90 && p[2] < 90;  // the first series is red
    }
    EXPECT_GT(ink, 2000) << fig;
    EXPECT_LT(ink, img.width * img.height / 3) << fig;
    EXPECT_GT(red, 100) << fig;
  }
  EXPECT_EQ(Tendril("plot " + rec + " --figure bogus --out x.png"), 2);
}

TEST(ReplayCli, RefusesForeignFiles) {
  const std::string bad = TestDir() + "/not-a-recording.trec";
  std::ofstream(bad) << "hello";
  std::string out;
  EXPECT_EQ(Tendril("replay " + bad, &out), 2);
  EXPECT_NE(out.find("not a Tendril recording"), std::string::npos) << out;
}

TEST(ReplayCli, RendersFramesHeadless) {
  const std::string dir = TestDir();
  const std::string rec = dir + "/a1.trec";
  ASSERT_EQ(Tendril("run --scenario a1-moving-obstacles --duration 2 --record " + rec), 0);
  std::string out;
  ASSERT_EQ(
      Tendril("replay " + rec + " --screenshots " + dir + "/frames --every 1 --size 320x240", &out),
      0)
      << out;
  EXPECT_NE(out.find("\"frames\": 3"), std::string::npos) << out;
}

// What the worker writes when the operator loads another robot mid-session (0.3 s of
// a1-moving-obstacles, 15 actuators, then 0.3 s of e-prototype-line, 9).
std::string RecordSwitch(const std::string& path) {
  using namespace tendril;
  RecordingWriter w;
  std::string error;
  auto sim = std::make_unique<Simulation>(LoadScenario("a1-moving-obstacles"));
  EXPECT_TRUE(sim->Start(&error)) << error;
  EXPECT_TRUE(w.Open(path, *sim, &error)) << error;
  for (int c = 0; c < 600; ++c) {
    if (c == 300) {
      sim->Stop();
      sim = std::make_unique<Simulation>(LoadScenario("e-prototype-line"));
      EXPECT_TRUE(sim->Start(&error)) << error;
      w.WriteEvent(sim->time(), EventKind::kLoad, "e-prototype-line");
      w.WriteScenario(*sim);
    }
    sim->Step();
    w.WriteCycle(*sim);
  }
  w.Close();
  return path;
}

int CountFiles(const std::string& dir) {
  int n = 0;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) n += e->d_name[0] != '.';
    closedir(d);
  }
  return n;
}

TEST(ReplayCli, RecordingThatSwitchesScenarioReplaysAndPlotsEachPart) {
  const std::string dir = TestDir();
  const std::string rec = RecordSwitch(dir + "/switch.trec");
  std::string out;
  ASSERT_EQ(Tendril("replay " + rec + " --info", &out), 0) << out;
  EXPECT_NE(out.find("\"cycles\": 600"), std::string::npos) << out;
  EXPECT_NE(out.find("\"name\": \"e-prototype-line\",\n      \"robot\": \"prototype\",\n      "
                     "\"from_cycle\": 300"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("\"duration_s\": 0.6"), std::string::npos) << out;

  // Each part from its own start (the clock restarts at the load): 0, 0.1, 0.2 s of each, and
  // the last cycle; the prototype's frames with its own one-segment robot.
  const std::string frames = dir + "/switch_frames";
  ASSERT_EQ(
      Tendril("replay " + rec + " --screenshots " + frames + " --every 0.1 --size 160x120", &out),
      0)
      << out;
  EXPECT_NE(out.find("\"frames\": 7"), std::string::npos) << out;
  EXPECT_EQ(CountFiles(frames), 7);

  // A figure is of one robot: the first part, with a warning that names the switch.
  const std::string csv = dir + "/switch_strains.csv";
  ASSERT_EQ(Tendril("plot " + rec + " --figure strains --csv " + csv, &out), 0) << out;
  EXPECT_NE(out.find("plotting cycles 0..299 of scenario 'a1-moving-obstacles'"), std::string::npos)
      << out;
  EXPECT_NE(out.find("\"series\": 9"), std::string::npos) << out;  // 3 segments x 3 tendons
}

// One command per paper figure: `plot --scenario` runs the scenario and records exactly what
// `run --record` records (same bytes), then plots it.
TEST(ReplayCli, PlotOfAScenarioRecordsTheSameRunAsRun) {
  const std::string dir = TestDir();
  const std::string a = dir + "/plot_run.trec", b = dir + "/run_run.trec";
  std::string out;
  ASSERT_EQ(Tendril("plot --scenario a1-moving-obstacles --figure distances --record " + a +
                        " --out " + dir + "/a1_distances.png",
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("\"series\": 4"), std::string::npos) << out;  // 2 obstacles x body, target
  ASSERT_EQ(Tendril("run --scenario a1-moving-obstacles --record " + b, &out), 0) << out;
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string da((std::istreambuf_iterator<char>(fa)), {});
  const std::string db((std::istreambuf_iterator<char>(fb)), {});
  ASSERT_GT(da.size(), 100000u);
  EXPECT_TRUE(da == db) << "plot --scenario and run --record differ";

  // A file and a scenario, or neither: a usage error that says so.
  EXPECT_EQ(Tendril("plot --figure tip --out x.png", &out), 2);
  EXPECT_NE(out.find("give a recording FILE or --scenario NAME"), std::string::npos) << out;
  EXPECT_EQ(Tendril("plot " + a + " --scenario a1-moving-obstacles --out x.png", &out), 2);
  EXPECT_EQ(Tendril("plot --scenario no-such-scenario --out x.png", &out), 2);
  EXPECT_NE(out.find("no-such-scenario"), std::string::npos) << out;
  EXPECT_EQ(Tendril("plot --scenario a1-moving-obstacles --planner bogus --out x.png", &out), 2);
}

// The window's options are checked before any window opens.
TEST(ReplayCli, RejectsBadWindowOptions) {
  const std::string rec = TestDir() + "/opts.trec";
  ASSERT_EQ(Tendril("run --scenario a1-moving-obstacles --duration 0.2 --record " + rec), 0);
  std::string out;
  EXPECT_NE(Tendril("replay " + rec + " --at -1", &out), 0) << out;
  EXPECT_NE(Tendril("replay " + rec + " --speed 0", &out), 0) << out;
  EXPECT_NE(Tendril("replay " + rec + " --speed 100", &out), 0) << out;
  EXPECT_NE(Tendril("replay " + rec + " --slice diagonal", &out), 0) << out;
  EXPECT_EQ(Tendril("replay " + rec + " --screenshot-at soon:x.png", &out), 2) << out;
  EXPECT_NE(out.find("expected SECONDS:FILE"), std::string::npos) << out;
  // Without a display (or with --headless) it says what it did instead of opening the window.
  ASSERT_EQ(Tendril("replay " + rec + " --headless", &out), 0) << out;
  EXPECT_NE(out.find("\"cycles\": 200"), std::string::npos) << out;
  EXPECT_NE(out.find("--screenshots DIR"), std::string::npos) << out;
}

// `replay --verify`: the recorded run re-planned cycle by cycle, every output identical. The
// GUI's default scenario follows the global guide: the recording keeps the path in effect and
// each cycle's carrot (docs/CONVENTIONS.md, Recordings), which the verify hands to the planner.
TEST(ReplayCli, VerifyReproducesARecordedRun) {
  const std::string rec = TestDir() + "/verify_cli.trec";
  ASSERT_EQ(Tendril("run --scenario wholebody-demo --duration 5 --record " + rec), 0);
  std::string out;
  ASSERT_EQ(Tendril("replay " + rec + " --verify", &out), 0) << out;
  EXPECT_NE(out.find("\"cycles\": 5000"), std::string::npos) << out;
  EXPECT_NE(out.find("\"mismatches\": 0"), std::string::npos) << out;
}

}  // namespace
