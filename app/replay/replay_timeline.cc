#include "app/replay/replay_timeline.h"

#include <algorithm>
#include <cmath>

namespace tendril::app {

ReplayTimeline::ReplayTimeline(size_t num_cycles, std::vector<TimelinePart> parts,
                               std::vector<TimelineEvent> events)
    : num_cycles_(std::max<size_t>(num_cycles, 1)), events_(std::move(events)) {
  double start = 0;
  for (const TimelinePart& p : parts) {
    const size_t first = parts_.empty() ? 0 : std::min(p.first_cycle, num_cycles_);
    const double dt = p.dt > 0 && std::isfinite(p.dt) ? p.dt : 1e-3;
    if (!parts_.empty()) {
      Part& last = parts_.back();
      if (first < last.first_cycle) continue;  // out of order: ignored
      if (first == last.first_cycle) {         // the earlier part has no cycles
        last.dt = dt;
        continue;
      }
      start += static_cast<double>(first - last.first_cycle) * last.dt;
    }
    parts_.push_back({first, dt, start});
  }
  if (parts_.empty()) parts_.push_back({0, 1e-3, 0});
  std::stable_sort(
      events_.begin(), events_.end(),
      [](const TimelineEvent& a, const TimelineEvent& b) { return a.cycle < b.cycle; });
  for (TimelineEvent& e : events_) e.cycle = std::min(e.cycle, num_cycles_ - 1);
}

const ReplayTimeline::Part& ReplayTimeline::PartOf(double pos) const {
  const auto it = std::upper_bound(
      parts_.begin(), parts_.end(), pos,
      [](double p, const Part& part) { return p < static_cast<double>(part.first_cycle); });
  return it == parts_.begin() ? parts_.front() : *(it - 1);
}

double ReplayTimeline::TimeAt(double pos) const {
  const Part& p = PartOf(pos);
  return p.start + (pos - static_cast<double>(p.first_cycle)) * p.dt;
}

double ReplayTimeline::PosAt(double seconds) const {
  const auto it = std::upper_bound(parts_.begin(), parts_.end(), seconds,
                                   [](double t, const Part& part) { return t < part.start; });
  const Part& p = it == parts_.begin() ? parts_.front() : *(it - 1);
  return static_cast<double>(p.first_cycle) + (seconds - p.start) / p.dt;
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
  pos_ = std::clamp(PosAt(seconds), 0.0, static_cast<double>(num_cycles_ - 1));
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
  pos_ = PosAt(TimeAt(pos_) + wall_seconds * speed_);
  const double last = static_cast<double>(num_cycles_ - 1);
  if (pos_ >= last) {
    pos_ = last;
    playing_ = false;
  }
}

}  // namespace tendril::app
