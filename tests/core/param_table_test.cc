// The planner parameter table: it covers every field of PlannerParams, and every row is read,
// written (to the bit), range-checked and described in a change.
#include "core/planner/param_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>

#include "core/base/config_error.h"
#include "core/record/recording.h"
#include "core/world/scenario.h"
#include "tests/temp_dir.h"

namespace tendril {
namespace {

// The number of fields of aggregate T: the most initializers `T{...}` accepts.
struct AnyField {
  template <typename U>
  operator U() const;  // never called: only used in unevaluated brace initialisation
};
template <typename T, typename, typename = void>
struct BraceInitializable : std::false_type {};
template <typename T, size_t... I>
struct BraceInitializable<T, std::index_sequence<I...>,
                          std::void_t<decltype(T{(static_cast<void>(I), AnyField{})...})>>
    : std::true_type {};
template <typename T, size_t N = 0>
constexpr size_t FieldCount() {
  if constexpr (N > 64) {
    return N;
  } else if constexpr (BraceInitializable<T, std::make_index_sequence<N + 1>>::value) {
    return FieldCount<T, N + 1>();
  } else {
    return N;
  }
}

bool BitEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every row holds the same value in `a` and `b`, bit for bit.
void ExpectSameBits(const PlannerParams& a, const PlannerParams& b, const std::string& what) {
  for (const ParamRow& row : PlannerParamTable()) {
    if (row.kind == ParamKind::kReal) {
      EXPECT_TRUE(BitEqual(a.*row.real, b.*row.real))
          << what << ": " << row.name << " " << row.Exact(a) << " vs " << row.Exact(b);
    } else {
      EXPECT_TRUE(row.Same(a, b)) << what << ": " << row.name;
    }
  }
}

// A valid value of `row` other than its default, with all 17 digits where it is a double.
void SetNonDefault(const ParamRow& row, PlannerParams* p) {
  switch (row.kind) {
    case ParamKind::kReal: {
      const double d = p->*row.real;
      double v = d == 0 ? 1.0 / 3.0 : d * (1 + 1.0 / 3.0);
      if (!row.InRange(v)) v = d * (1 - 1.0 / 3.0);
      ASSERT_TRUE(row.InRange(v)) << row.name;
      p->*row.real = v;
      break;
    }
    case ParamKind::kInteger:
      p->*row.integer = p->*row.integer + 1 <= row.max ? p->*row.integer + 1 : p->*row.integer - 1;
      break;
    case ParamKind::kChoice:
      row.choice->set(p, (row.choice->get(*p) + 1) % static_cast<int>(row.choice->names.size()));
      break;
  }
}

TEST(ParamTable, HasOneRowForEveryFieldOfPlannerParams) {
  // Fails when a field is added to PlannerParams without a row in param_table.cc.
  EXPECT_EQ(PlannerParamTable().size(), FieldCount<PlannerParams>());
  // ... and no two rows share a field: changing one row leaves every other at its default.
  const PlannerParams defaults;
  for (const ParamRow& row : PlannerParamTable()) {
    PlannerParams p;
    SetNonDefault(row, &p);
    EXPECT_FALSE(row.Same(p, defaults)) << row.name;
    for (const ParamRow& other : PlannerParamTable()) {
      if (&other != &row) {
        EXPECT_TRUE(other.Same(p, defaults)) << row.name << " moved " << other.name;
      }
    }
  }
}

TEST(ParamTable, NamesAndKeysAreUnique) {
  const std::vector<ParamRow>& t = PlannerParamTable();
  for (size_t i = 0; i < t.size(); ++i) {
    for (size_t j = i + 1; j < t.size(); ++j) {
      EXPECT_STRNE(t[i].name, t[j].name);
      const bool same_map = (t[i].group == nullptr) == (t[j].group == nullptr) &&
                            (!t[i].group || !std::strcmp(t[i].group, t[j].group));
      if (same_map) {
        EXPECT_STRNE(t[i].key, t[j].key);
      }
    }
  }
}

TEST(ParamTable, EveryRowRoundTripsANonDefaultValueToTheBit) {
  for (const ParamRow& row : PlannerParamTable()) {
    PlannerParams p;
    SetNonDefault(row, &p);
    const std::string yaml = PlannerParamsToYaml(p);
    ExpectSameBits(p, PlannerParamsFromYaml(yaml, "written"), std::string(row.name) + " " + yaml);
  }
  PlannerParams all;
  for (const ParamRow& row : PlannerParamTable()) SetNonDefault(row, &all);
  ExpectSameBits(all, PlannerParamsFromYaml(PlannerParamsToYaml(all), "written"), "all rows");
  // A value that differs from its default only in the sign bit is written too.
  PlannerParams negative_zero;
  negative_zero.zeta = -0.0;
  const PlannerParams back = PlannerParamsFromYaml(PlannerParamsToYaml(negative_zero), "written");
  EXPECT_TRUE(std::signbit(back.zeta));
}

// What the paper's recordings hold: the writer's output for the defaults is as it always was.
TEST(ParamTable, DefaultsAreWrittenAsBeforeTheTable) {
  EXPECT_EQ(PlannerParamsToYaml(PlannerParams{}),
            "{method: pf, k: 5, eta: 3e-07, rho0: 0.025, sigma: 0.04167, mu: "
            "2.5, psp_per_segment: 3, damping: 0.01, damping_threshold: 0.05, distance_from: "
            "backbone, psp_mode: fixed, escape: none, escape_speed: 0.01}");
  PlannerParams body;
  SetWholeBodyMode(&body);
  body.zeta = 0.3;
  EXPECT_EQ(PlannerParamsToYaml(body),
            "{method: pf, k: 5, eta: 3e-07, rho0: 0.025, sigma: 0.04167, mu: "
            "2.5, psp_per_segment: 3, damping: 0.01, damping_threshold: 0.05, distance_from: "
            "surface, psp_mode: closest, escape: circulate, escape_speed: 0.01, zeta: 0.3, "
            "slowdown: {clearance: 0.02, min_scale: 0.1}}");
}

// A value of `row` outside its range, as YAML text.
std::string OutOfRange(const ParamRow& row) {
  if (row.kind == ParamKind::kChoice) return "bogus";
  char buf[64];
  const double v = std::isfinite(row.max) ? (row.max_open ? row.max : row.max + 1)
                                          : (row.min_open ? row.min : row.min - 1);
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(ParamTable, AnOutOfRangeValueOfEveryRowIsRefusedWithFileLineAndKey) {
  for (const ParamRow& row : PlannerParamTable()) {
    const std::string value = OutOfRange(row);
    const std::string entry = std::string(row.key) + ": " + value;
    const std::string text = "# the planner section\n" +
                             (row.group ? std::string(row.group) + ": {" + entry + "}" : entry) +
                             "\n";
    try {
      PlannerParamsFromYaml(text, "bad.yaml");
      ADD_FAILURE() << row.name << " accepted " << value;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("bad.yaml:2:", 0), 0u) << what;
      EXPECT_NE(what.find("'" + std::string(row.key) + "'"), std::string::npos) << what;
    }
  }
}

TEST(ParamTable, TheRangeMessageSaysWhatIsAllowed) {
  try {
    PlannerParamsFromYaml("zeta: 1\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "bad.yaml:1: 'zeta' must be in [0, 1), got 1");
  }
  try {
    PlannerParamsFromYaml("psp_per_segment: 0\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "bad.yaml:1: 'psp_per_segment' must be in 1..10, got 0");
  }
  try {
    PlannerParamsFromYaml("slowdown: {clearance: 0.01, speed: 1}\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'speed'"), std::string::npos) << e.what();
  }
}

TEST(ParamTable, AChangeOfEveryRowIsDescribedByName) {
  const PlannerParams defaults;
  for (const ParamRow& row : PlannerParamTable()) {
    PlannerParams p;
    SetNonDefault(row, &p);
    EXPECT_EQ(DescribeParamChanges(defaults, p),
              std::string(row.name) + " " + row.Short(defaults) + " -> " + row.Short(p));
  }
}

TEST(ParamTable, ARecordingReplaysChangedEscapeAndRhoFloorExactly) {
  const testing_support::TempDir tmp_dir;  // unique (tests/temp_dir.h)
  const std::string path = tmp_dir.File("param_table.trec");
  Simulation sim(LoadScenario("wholebody-demo"));
  ASSERT_TRUE(sim.Start(nullptr));
  RecordingWriter w;
  std::string error;
  ASSERT_TRUE(w.Open(path, sim, &error)) << error;
  PlannerParams changed = sim.scenario().planner;
  changed.rho_floor = 1.0 / 7.0 * 1e-3;
  changed.escape_window = 1.0 / 3.0;
  changed.escape_progress = static_cast<double>(0.0031f);
  changed.escape_stall_ratio = 0.2 / 3.0;
  changed.escape_goal_tolerance = 0.004 / 3.0;
  changed.escape_timeout = 100.0 / 7.0;
  changed.escape_speed = 0.02 / 3.0;
  changed.slowdown_min_scale = 0.3 / 7.0;
  for (int c = 0; c < 20; ++c) {
    if (c == 5) w.WriteParams(sim.time(), changed);
    sim.Step();
    w.WriteCycle(sim);
  }
  w.Close();
  const Recording rec = LoadRecording(path);
  ASSERT_EQ(rec.params.size(), 1u);
  ExpectSameBits(changed, rec.params[0].params, "recorded");
  EXPECT_EQ(DescribeParamChanges(changed, rec.ParamsAt(5, sim.scenario().planner)), "no change");
}

}  // namespace
}  // namespace tendril
