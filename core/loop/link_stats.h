// A device plant's link counters and ages (docs/DEVICES.md, Timing), one type for the plant that
// fills it, the worker's snapshot, the `tendril run` summary and the recording (record type 6).
// `LinkStatsTable()` lists every field once with its name in JSON and its place in a recording,
// so a new counter is a field here, its row in link_stats.cc and the line in
// devices/prototype_plant.cc that fills it.
#pragma once

#include <cstdint>

namespace tendril {

class JsonWriter;

struct LinkStats {
  uint64_t tracker_frames = 0;
  uint64_t crc_errors = 0;
  uint64_t motor_commands = 0;
  uint64_t reconnects = 0;
  // Latency: the drive period's bus exchange (last, and slowest since start) and the age of the
  // newest tracker pose when the stats were taken (-1: none yet) [ms].
  double drive_exchange_ms = 0;
  double drive_exchange_max_ms = 0;
  double tracker_age_ms = -1;
  // Timing budget per link (docs/DEVICES.md, Timing): replies after the reply timeout, requests
  // never answered; drive exchanges skipped for either, and the oldest drive state seen.
  uint64_t drive_late_replies = 0, drive_lost_replies = 0, drive_missed_exchanges = 0;
  uint64_t drive_retried_exchanges = 0;
  uint64_t tracker_late_replies = 0, tracker_lost_replies = 0;
  double drive_max_state_age_ms = 0;
  // The newest of the three drives' last complete exchanges (plant clock, -1: none) [s].
  double drive_newest_fresh_s = -1;
  // The age of the oldest drive's state when the stats were taken (-1: none yet) [ms]; HOLD at
  // drives.stale_limit (docs/DEVICES.md, Timing).
  double drive_state_age_ms = -1;
  // Drive exchange steps answered but slower than the reply timeout: the host's link thread was
  // not scheduled (a loaded machine), not a drive that was late; the longest [ms].
  uint64_t drive_host_stalls = 0;
  double drive_host_stall_max_ms = 0;
  // The same for the tracker link's thread: its sleep, a wait for bytes, or its work between
  // polls that ran over 10 ms longer than it should have (docs/DEVICES.md, Timing).
  uint64_t tracker_host_stalls = 0;
  double tracker_host_stall_max_ms = 0;
  // Both link threads run under SCHED_FIFO (docs/DEVICES.md, Decisions: Threads).
  bool realtime = false;
};

// One field of LinkStats: exactly one of the member pointers is set.
struct LinkStatsRow {
  const char* name;  // the JSON key ("drive_late_replies")
  uint64_t LinkStats::*count;
  double LinkStats::*real;
  bool LinkStats::*flag;
  // Its place in a recording's link record (0, 1, ...; append only: older recordings hold the
  // first ones), or -1 when recordings do not keep it.
  int record;
  double Get(const LinkStats& s) const;
  void Set(double value, LinkStats* s) const;
};

// Every field of LinkStats once, in the order the JSON summary writes them.
const LinkStatsRow* LinkStatsTable(int* size);
// The rows a recording keeps, by their `record` place; *size of them.
const LinkStatsRow* const* RecordedLinkRows(int* size);
// Every field (or only those a recording keeps) as a key of the current JSON object.
void WriteLinkStatsFields(JsonWriter& w, const LinkStats& s, bool recorded_only = false);

}  // namespace tendril
