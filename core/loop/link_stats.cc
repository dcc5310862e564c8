#include "core/loop/link_stats.h"

#include <array>

#include "core/base/json_writer.h"

namespace tendril {
namespace {

constexpr LinkStatsRow Count(const char* name, uint64_t LinkStats::*m, int record) {
  return {name, m, nullptr, nullptr, record};
}
constexpr LinkStatsRow Real(const char* name, double LinkStats::*m, int record) {
  return {name, nullptr, m, nullptr, record};
}

using S = LinkStats;
const LinkStatsRow kRows[] = {
    Count("tracker_frames", &S::tracker_frames, 6),
    Count("crc_errors", &S::crc_errors, -1),
    Count("motor_commands", &S::motor_commands, 7),
    Count("reconnects", &S::reconnects, -1),
    Real("drive_exchange_ms", &S::drive_exchange_ms, -1),
    Real("drive_exchange_max_ms", &S::drive_exchange_max_ms, -1),
    Real("tracker_age_ms", &S::tracker_age_ms, 10),
    Count("drive_late_replies", &S::drive_late_replies, 0),
    Count("drive_lost_replies", &S::drive_lost_replies, 1),
    Count("drive_missed_exchanges", &S::drive_missed_exchanges, 2),
    Count("drive_retried_exchanges", &S::drive_retried_exchanges, 3),
    Real("drive_max_state_age_ms", &S::drive_max_state_age_ms, 8),
    Real("drive_state_age_ms", &S::drive_state_age_ms, 9),
    Real("drive_newest_fresh_s", &S::drive_newest_fresh_s, -1),
    Count("drive_host_stalls", &S::drive_host_stalls, 11),
    Real("drive_host_stall_max_ms", &S::drive_host_stall_max_ms, -1),
    Count("tracker_late_replies", &S::tracker_late_replies, 4),
    Count("tracker_lost_replies", &S::tracker_lost_replies, 5),
    Count("tracker_host_stalls", &S::tracker_host_stalls, 12),
    Real("tracker_host_stall_max_ms", &S::tracker_host_stall_max_ms, -1),
    {"realtime", nullptr, nullptr, &S::realtime, -1},
};
constexpr int kNumRows = static_cast<int>(sizeof kRows / sizeof kRows[0]);

struct Recorded {
  std::array<const LinkStatsRow*, kNumRows> rows{};
  int size = 0;
  Recorded() {
    for (const LinkStatsRow& r : kRows) {
      if (r.record < 0) continue;
      rows[r.record] = &r;
      size = r.record + 1 > size ? r.record + 1 : size;
    }
  }
};

}  // namespace

double LinkStatsRow::Get(const LinkStats& s) const {
  if (count) return static_cast<double>(s.*count);
  if (real) return s.*real;
  return s.*flag ? 1 : 0;
}

void LinkStatsRow::Set(double value, LinkStats* s) const {
  if (count) {
    s->*count = value > 0 ? static_cast<uint64_t>(value) : 0;
  } else if (real) {
    s->*real = value;
  } else {
    s->*flag = value != 0;
  }
}

const LinkStatsRow* LinkStatsTable(int* size) {
  *size = kNumRows;
  return kRows;
}

const LinkStatsRow* const* RecordedLinkRows(int* size) {
  static const Recorded recorded;
  *size = recorded.size;
  return recorded.rows.data();
}

void WriteLinkStatsFields(JsonWriter& w, const LinkStats& s, bool recorded_only) {
  for (const LinkStatsRow& r : kRows) {
    if (recorded_only && r.record < 0) continue;
    if (r.count) {
      w.Field(r.name, static_cast<long long>(s.*r.count));
    } else if (r.real) {
      w.Field(r.name, s.*r.real);
    } else {
      w.Field(r.name, s.*r.flag);
    }
  }
}

}  // namespace tendril
