// The recording file's framing constants, shared by its writer (recording.cc) and its reader
// (recording_read.cc); docs/CONVENTIONS.md, Recordings. Not part of the public interface.
#pragma once

namespace tendril::record_format {

inline constexpr char kMagic[8] = {'T', 'E', 'N', 'D', 'R', 'I', 'L', 'R'};
inline constexpr unsigned char kCycleRecord = 1;
inline constexpr unsigned char kEventRecord = 2;
inline constexpr unsigned char kScenarioRecord = 3;   // version 2
inline constexpr unsigned char kParamsRecord = 4;     // version 2
inline constexpr unsigned char kLinkRecord = 6;       // version 2, device plants only
inline constexpr unsigned char kEstimateRecord = 8;   // version 2, runs with an estimator only
inline constexpr unsigned char kGuidePathRecord = 9;  // version 2, guided runs only
inline constexpr unsigned char kCarrotRecord = 10;    // version 2, guided runs only
inline constexpr unsigned char kTableRecord = 11;     // version 2, not spheres in order only
inline constexpr unsigned char kTipAxisRecord = 12;   // version 2, a measured coil axis only
inline constexpr unsigned kMaxRecordBytes = 1u << 24;

}  // namespace tendril::record_format
