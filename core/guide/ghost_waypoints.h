// Which waypoints of a guide path are drawn as ghost arms (docs/USER_GUIDE.md, Global guide: its
// path in the 3-D view): one choice for the GUI's snapshots, replays and headless frames alike.
#pragma once

namespace tendril {

// Writes to out[0..) the indices of at most `count` of a path's `n` waypoints, evenly spaced
// after the start, the last the path's goal; never the start (where the arm was) and no index
// twice (a short path gives fewer). Returns how many were written. Allocation-free.
inline int GhostWaypoints(int n, int count, int* out) {
  int written = 0, last = 0;
  for (int k = 0; k < count && n > 1; ++k) {
    const int i = static_cast<int>(static_cast<long long>(k + 1) * (n - 1) / count);
    if (i == last) continue;
    last = i;
    out[written++] = i;
  }
  return written;
}

}  // namespace tendril
