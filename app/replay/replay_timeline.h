// The replay's playhead over a recording's cycles: play, pause, speed, scrub, step and jumps to
// events. Pure logic (no window, no GL), so that the GUI replay and its tests share it.
//
// The timeline runs over recorded cycles, one planner period each, in file order: with one
// period dt, cycle i occupies [i dt, (i + 1) dt). Simulated time is not the axis, since a GUI
// session's time jumps back to 0 on a reset and stands still while paused (no cycles are recorded
// then).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tendril::app {

// A stretch of cycles with one planner period (a recording's part: a GUI session may load a
// scenario of another dt).
struct TimelinePart {
  size_t first_cycle = 0;
  double dt = 1e-3;  // [s]
};

struct TimelineEvent {
  size_t cycle = 0;   // the first cycle run after the event
  double time = 0;    // simulated time of the event [s]
  std::string label;  // "kind: detail"
};

class ReplayTimeline {
 public:
  // Playback speeds the faster/slower steps go through.
  static constexpr double kSpeeds[] = {0.05, 0.1, 0.25, 0.5, 1, 2, 4, 10};

  ReplayTimeline(size_t num_cycles, double dt, std::vector<TimelineEvent> events)
      : ReplayTimeline(num_cycles, std::vector<TimelinePart>{{0, dt}}, std::move(events)) {}
  // Parts sorted by first cycle, the first at cycle 0.
  ReplayTimeline(size_t num_cycles, std::vector<TimelinePart> parts,
                 std::vector<TimelineEvent> events);

  size_t num_cycles() const { return num_cycles_; }
  // The planner period of the cycle shown [s].
  double dt() const { return PartOf(pos_).dt; }
  // Length of the timeline [s of recorded time].
  double duration() const { return TimeAt(static_cast<double>(num_cycles_)); }
  // The playhead [s], in [0, last_position()].
  double position() const { return TimeAt(pos_); }
  // Where the last cycle starts [s].
  double last_position() const { return TimeAt(static_cast<double>(num_cycles_ - 1)); }
  // The cycle shown: the one the playhead is in (the last one at the very end).
  size_t cycle() const;
  bool playing() const { return playing_; }
  double speed() const { return speed_; }
  bool at_end() const { return pos_ >= static_cast<double>(num_cycles_ - 1); }
  const std::vector<TimelineEvent>& events() const { return events_; }

  // Playing at the end starts again from the beginning.
  void Play();
  void Pause() { playing_ = false; }
  void TogglePlay() { playing_ ? Pause() : Play(); }
  // Clamped to [kSpeeds front, kSpeeds back]; non-finite speeds are ignored.
  void SetSpeed(double speed);
  void Faster();
  void Slower();

  // Moves the playhead to `seconds` (clamped); the play state is kept.
  void Seek(double seconds);
  void SeekCycle(size_t cycle);
  // `n` cycles forward (negative: back), clamped; pauses, since stepping is for looking closely.
  void Step(long long n);
  // To the first cycle of the next event after the current cycle / of the latest event before
  // it. False (and no move) when there is none.
  bool NextEvent();
  bool PreviousEvent();
  // The latest event at or before the shown cycle, or -1.
  int CurrentEvent() const;

  // Advances a playing playhead by `wall_seconds` x speed; stops at the end. Non-finite or
  // negative steps are ignored.
  void Advance(double wall_seconds);

 private:
  struct Part {
    size_t first_cycle;
    double dt;
    double start;  // timeline time of its first cycle [s]
  };
  const Part& PartOf(double pos) const;
  double TimeAt(double pos) const;
  double PosAt(double seconds) const;

  size_t num_cycles_;
  std::vector<Part> parts_;
  std::vector<TimelineEvent> events_;  // sorted by cycle
  double pos_ = 0;                     // playhead in cycles, in [0, num_cycles_ - 1]
  bool playing_ = false;
  double speed_ = 1;
};

}  // namespace tendril::app
