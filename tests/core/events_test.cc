// The hold causes and event kinds (core/loop/events.h): every cause has its name, its re-arm hint
// and its row in docs/ARCHITECTURE.md's table; names read back to the same value; a plant fault
// is the cause of the same name; the link counters' table keeps a recording's order.
#include "core/loop/events.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "core/loop/link_stats.h"
#include "core/loop/plant.h"
#include "core/loop/realistic_plant.h"
#include "core/loop/simulation.h"
#include "core/world/scenario.h"

namespace tendril {
namespace {

std::string ReadDoc(const char* name) {
  std::ifstream in(std::string(TENDRIL_SOURCE_DIR) + "/docs/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `value`'s name is new among `names`, reads back to `value` and has its row in `docs`.
template <class E>
void ExpectNamed(E value, const std::string& name, bool (*parse)(const std::string&, E*),
                 const std::string& docs, std::set<std::string>* names) {
  EXPECT_TRUE(names->insert(name).second) << "two of them named " << name;
  E back{};
  ASSERT_TRUE(parse(name, &back));
  EXPECT_EQ(back, value);
  EXPECT_NE(docs.find("| `" + name + "` |"), std::string::npos)
      << "no row for it in docs/ARCHITECTURE.md, Causes and events";
}

TEST(HoldCause, EveryCauseHasItsNameHintAndDocsRow) {
  const std::string docs = ReadDoc("ARCHITECTURE.md");
  ASSERT_FALSE(docs.empty());
  const char* generic = RearmHint(HoldCause::kNone);
  std::set<std::string> names, hints;
  for (int i = 1; i < static_cast<int>(HoldCause::kCount); ++i) {
    const HoldCause c = static_cast<HoldCause>(i);
    const std::string name = HoldCauseName(c);
    SCOPED_TRACE(name);
    EXPECT_FALSE(name.empty());
    ExpectNamed(c, name, ParseHoldCause, docs, &names);
    // Its own hint, not the generic one of a HOLD without a cause.
    const std::string hint = RearmHint(c);
    EXPECT_GT(hint.size(), 20u);
    EXPECT_STRNE(hint.c_str(), generic);
    EXPECT_TRUE(hints.insert(hint).second) << "the hint is another cause's";
  }
  HoldCause c = HoldCause::kLimit;
  EXPECT_FALSE(ParseHoldCause("no-such-cause", &c));
  EXPECT_FALSE(ParseHoldCause("", &c));
  EXPECT_EQ(c, HoldCause::kLimit);
}

TEST(HoldCause, PlantFaultsAreTheCausesOfTheirNames) {
  const std::pair<PlantFault, const char*> faults[] = {
      {PlantFault::kTrackerLost, "tracker-lost"},
      {PlantFault::kTrackerInvalid, "tracker-invalid"},
      {PlantFault::kTrackerStale, "tracker-stale"},
      {PlantFault::kDriveTimeout, "drive-timeout"},
      {PlantFault::kDriveFault, "drive-fault"},
      {PlantFault::kBadCommand, "bad-command"},
      {PlantFault::kLimit, "limit"}};
  for (const auto& [fault, name] : faults) {
    EXPECT_STREQ(PlantFaultName(fault), name);
    EXPECT_TRUE(HoldCauseTable()[static_cast<int>(ToHoldCause(fault))].fault) << name;
  }
}

TEST(EventKind, NamesReadBackAndHaveDocsRows) {
  const std::string docs = ReadDoc("ARCHITECTURE.md");
  std::set<std::string> names;
  for (int i = 0; i < static_cast<int>(EventKind::kCount); ++i) {
    const EventKind k = static_cast<EventKind>(i);
    const std::string name = EventKindName(k);
    SCOPED_TRACE(name);
    if (k != EventKind::kUnknown) ExpectNamed(k, name, ParseEventKind, docs, &names);
  }
  EventKind k = EventKind::kDrag;
  EXPECT_FALSE(ParseEventKind("unknown", &k));  // a later build's kind stays unknown
  EXPECT_EQ(k, EventKind::kUnknown);
  EXPECT_STREQ(GuideEventName(EventKind::kGuideNoPath), "no-path");
  EXPECT_STREQ(GuideEventName(EventKind::kDrag), "drag");
}

// A plant switch holds the loop but is not a fault; a fault is logged once per HOLD, typed.
TEST(HoldCause, SwitchHoldsWithoutAFaultAndFaultsAreTyped) {
  Simulation sim(LoadScenario("a1-moving-obstacles"));
  std::string error;
  ASSERT_TRUE(sim.Start(&error)) << error;
  sim.Hold(HoldCause::kOperatorHold, "stop");
  for (int i = 0; i < 3000 && sim.commanded_qdot().cwiseAbs().maxCoeff() > 0; ++i) sim.Step();
  ASSERT_EQ(sim.faults().size(), 1u);
  EXPECT_EQ(sim.faults()[0].cause, HoldCause::kOperatorHold);
  EXPECT_STREQ(sim.faults()[0].name(), "operator-hold");
  const int holds = sim.hold_count();
  ASSERT_TRUE(sim.SwitchPlant(MakeModelPlant(sim.robot(), sim.reading().q, 0, 1), &error)) << error;
  EXPECT_TRUE(sim.holding());
  EXPECT_EQ(sim.hold().cause, HoldCause::kPlantSwitch);
  EXPECT_EQ(sim.hold_count(), holds + 1);
  EXPECT_EQ(sim.faults().size(), 1u) << "a plant switch is not a fault";
  sim.Hold(HoldCause::kPlannerNan, "while held");  // already holding: not a new HOLD
  EXPECT_EQ(sim.faults().size(), 1u);
  sim.Rearm();
  sim.Hold(HoldCause::kPlannerNan, "again");
  ASSERT_EQ(sim.faults().size(), 2u);
  EXPECT_EQ(sim.faults()[1].cause, HoldCause::kPlannerNan);
}

TEST(LinkStats, TableCoversTheRecordingInOrder) {
  int n = 0, recorded = 0;
  const LinkStatsRow* rows = LinkStatsTable(&n);
  const LinkStatsRow* const* in_file = RecordedLinkRows(&recorded);
  EXPECT_EQ(recorded, 13);  // what recordings have held since host stalls were added
  std::set<std::string> names;
  LinkStats s;
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(names.insert(rows[i].name).second) << rows[i].name;
    EXPECT_EQ((rows[i].count != nullptr) + (rows[i].real != nullptr) + (rows[i].flag != nullptr), 1)
        << rows[i].name;
    rows[i].Set(i + 1, &s);  // every field its own value: two rows on one field would clash
  }
  for (int i = 0; i < n; ++i) EXPECT_EQ(rows[i].Get(s), rows[i].flag ? 1 : i + 1) << rows[i].name;
  for (int i = 0; i < recorded; ++i) {
    ASSERT_NE(in_file[i], nullptr) << "no row at recording place " << i;
    EXPECT_EQ(in_file[i]->record, i);
  }
  EXPECT_STREQ(in_file[0]->name, "drive_late_replies");
  EXPECT_STREQ(in_file[12]->name, "tracker_host_stalls");
}

}  // namespace
}  // namespace tendril
