// Process exit codes of every `tendril` subcommand (docs/CONVENTIONS.md, Command line).
#pragma once

namespace tendril {

inline constexpr int kExitOk = 0;     // success
inline constexpr int kExitUsage = 2;  // bad usage or bad input file
inline constexpr int kExitFault = 3;  // runtime fault
// The run went on, but its recording failed (disk full, I/O error, ...): the file holds what
// the message said (docs/CONVENTIONS.md, Recordings: failures).
inline constexpr int kExitRecordingFailed = 4;

}  // namespace tendril
