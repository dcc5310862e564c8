// Name tables with one row per enumerator (the hold causes, event kinds, obstacle kinds, target
// modes): row i is the enumerator of value i, so a lookup is an index. Checked at compile time:
//   static_assert(RowsInEnumOrder(kRows, &Row::kind), "...");
#pragma once

#include <cstddef>

namespace tendril {

template <class Row, size_t N, class Enum>
constexpr bool RowsInEnumOrder(const Row (&rows)[N], Enum Row::*key) {
  for (size_t i = 0; i < N; ++i) {
    if (static_cast<size_t>(rows[i].*key) != i) return false;
  }
  return true;
}

}  // namespace tendril
