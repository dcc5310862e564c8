#include "app/replay_timeline.h"

#include <algorithm>
#include <cmath>

namespace tendril::app {

ReplayTimeline::ReplayTimeline(size_t num_cycles, double dt, std::vector<TimelineEvent> events)
    : num_cycles_(std::max<size_t>(num_cycles, 1)),
      dt_(dt > 0 && std::isfinite(dt) ? dt : 1e-3),
      events_(std::move(events)) {
  std::stable_sort(
      events_.begin(), events_.end(),
      [](const TimelineEvent& a, const TimelineEvent& b) { return a.cycle < b.cycle; });
  for (TimelineEvent& e : events_) e.cycle = std::min(e.cycle, num_cycles_ - 1);
}

size_t ReplayTimeline::cycle() const {
  return std::min(static_cast<size_t>(std::floor(pos_)), num_cycles_ - 1);
}

void ReplayTimeline::Play() {
  if (at_end()) pos_ = 0;
  playing_ = true;
}

void ReplayTimeline::SetSpeed(double speed) {
  if (!std::isfinite(speed)) return;
  speed_ = std::clamp(speed, kSpeeds[0], kSpeeds[std::size(kSpeeds) - 1]);
}

void ReplayTimeline::Faster() {
  for (double s : kSpeeds) {
    if (s > speed_ * 1.0001) {
      speed_ = s;
      return;
    }
  }
}

void ReplayTimeline::Slower() {
  for (size_t i = std::size(kSpeeds); i-- > 0;) {
    if (kSpeeds[i] < speed_ / 1.0001) {
      speed_ = kSpeeds[i];
      return;
    }
  }
}

void ReplayTimeline::Seek(double seconds) {
  if (!std::isfinite(seconds)) return;
  pos_ = std::clamp(seconds / dt_, 0.0, static_cast<double>(num_cycles_ - 1));
}

void ReplayTimeline::SeekCycle(size_t cycle) {
  pos_ = static_cast<double>(std::min(cycle, num_cycles_ - 1));
}

void ReplayTimeline::Step(long long n) {
  playing_ = false;
  const long long target = static_cast<long long>(cycle()) + n;
  SeekCycle(static_cast<size_t>(std::max(0LL, target)));
}

bool ReplayTimeline::NextEvent() {
  const size_t now = cycle();
  for (const TimelineEvent& e : events_) {
    if (e.cycle > now) {
      SeekCycle(e.cycle);
      return true;
    }
  }
  return false;
}

bool ReplayTimeline::PreviousEvent() {
  const size_t now = cycle();
  for (size_t i = events_.size(); i-- > 0;) {
    if (events_[i].cycle < now) {
      SeekCycle(events_[i].cycle);
      return true;
    }
  }
  return false;
}

int ReplayTimeline::CurrentEvent() const {
  const size_t now = cycle();
  int found = -1;
  for (size_t i = 0; i < events_.size() && events_[i].cycle <= now; ++i) {
    found = static_cast<int>(i);
  }
  return found;
}

void ReplayTimeline::Advance(double wall_seconds) {
  if (!playing_ || !std::isfinite(wall_seconds) || wall_seconds <= 0) return;
  pos_ += wall_seconds * speed_ / dt_;
  const double last = static_cast<double>(num_cycles_ - 1);
  if (pos_ >= last) {
    pos_ = last;
    playing_ = false;
  }
}

}  // namespace tendril::app
