#include "app/plant/rearm.h"

namespace tendril::app {

void Rearm::Request(Simulation* sim) {
  if (pending_) return;
  pending_ = true;
  plant_ = sim->plant().held();
  if (plant_) sim->plant().RequestRearm();
}

Rearm::State Rearm::Poll(Simulation* sim) {
  if (!pending_) return State::kIdle;
  if (plant_) {
    std::string why;
    const RearmProgress p = sim->plant().PollRearm(&why);
    if (p == RearmProgress::kPending) return State::kPending;
    pending_ = false;
    if (p == RearmProgress::kRefused) {
      message_ = "refused by the devices: " + why;
      return State::kRefused;
    }
  }
  pending_ = false;
  if (!sim->holding()) return State::kNothing;
  sim->Rearm();
  message_ = "motion re-armed by the operator";
  return State::kDone;
}

}  // namespace tendril::app
