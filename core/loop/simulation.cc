#include "core/loop/simulation.h"

#include <cmath>

#include "core/loop/realistic_plant.h"

namespace tendril {

Simulation::Simulation(const Scenario& scenario, std::unique_ptr<Plant> plant)
    : scenario_(scenario),
      world_(scenario),
      params_(scenario.planner),
      plant_(plant ? std::move(plant)
                   : MakeModelPlant(scenario_.robot, scenario.initial_q, scenario.sim.tracker_noise,
                                    scenario.sim.seed)),
      ws_(scenario_.robot, static_cast<int>(scenario.obstacles.size()) + 8),
      scene_scratch_(std::make_unique<SceneQueryScratch>()),
      metrics_(scenario_.robot),
      command_(VecQ::Zero(scenario_.robot.dof())),
      script_ref_(VecQ::Zero(scenario_.robot.dof())),
      script_next_(VecQ::Zero(scenario_.robot.dof())),
      guide_(std::make_unique<GuideState>()) {
  reading_.q = scenario.initial_q;
  faults_.reserve(64);
  UpdateWorld();
}

Simulation::~Simulation() { Stop(); }

bool Simulation::Start(std::string* error) {
  if (!plant_->Start(error)) return false;
  const PlantStatus st = plant_->Read(&reading_);
  if (!st.ok()) {
    if (error) *error = st.detail;
    return false;
  }
  // `at_tip` targets start at the tip the plant measured when that is not the model's.
  if (scenario_.target.at_tip && reading_.tip_measured && !plant_->measures_model_tip()) {
    TargetSpec motion = world_.target_motion();
    motion.position = reading_.tip;
    world_.SetTarget(motion);
    UpdateWorld();
  }
  if (estimator_) estimator_->Reset(reading_);
  return true;
}

void Simulation::SetEstimator(std::unique_ptr<StateEstimator> estimator) {
  estimator_ = std::move(estimator);
  if (estimator_) estimator_->Reset(reading_);
}

void Simulation::Stop() {
  if (plant_) plant_->Stop();
}

long long Simulation::TotalCycles() const {
  return static_cast<long long>(std::llround(scenario_.sim.duration / scenario_.sim.dt));
}

void Simulation::UpdateWorld() {
  const int n = world_.num_obstacles();
  if (n > ws_.max_obstacles()) ws_.Reserve(n + 8);
  // Obstacles the plant measures itself (the prototype's obstacle coil) replace the first ones.
  world_.Advance(time_, reading_.tracked_obstacles.data(), reading_.num_tracked_obstacles);
}

void Simulation::Hold(HoldCause cause, const std::string& detail) {
  if (holding_) return;
  holding_ = true;
  hold_ = {EventKind::kFault, cause, detail, time_};
  ++hold_count_;
  if (HoldCauseTable()[static_cast<int>(cause)].fault) faults_.push_back(hold_);
}

void Simulation::Rearm() {
  holding_ = false;
  if (estimator_) estimator_->Reset(reading_);
}

bool Simulation::SwitchPlant(std::unique_ptr<Plant> next, std::string* error) {
  auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (!next) return fail("no plant to switch to");
  if (command_.size() && command_.cwiseAbs().maxCoeff() > 0) {
    return fail(std::string("switch to '") + next->Name() +
                "' refused: the arm is moving; HOLD and let it stop first");
  }
  std::string start_error;
  if (!next->Start(&start_error)) {
    return fail(std::string("plant '") + next->Name() + "' failed to start: " + start_error);
  }
  PlantReading r = reading_;
  const PlantStatus st = next->Read(&r);
  if (!st.ok() || r.q.size() != scenario_.robot.dof() || !r.q.allFinite()) {
    next->Stop();
    return fail(std::string("plant '") + next->Name() + "' gave no valid state: " + st.detail);
  }
  const std::string from = plant_->Name();
  plant_->Stop();
  plant_ = std::move(next);
  reading_ = r;
  if (estimator_) estimator_->Reset(reading_);
  ++plant_switches_;
  // Stopped, with the new state read back; motion waits for the operator. The switch is the
  // caller's event (EventKind::kPlant), not a fault; it replaces the cause of a HOLD already on.
  holding_ = false;
  Hold(HoldCause::kPlantSwitch, from + " -> " + plant_->Name());
  return true;
}

void Simulation::Step() {
  const double dt = scenario_.sim.dt;
  const PlantStatus rs = plant_->Read(&reading_);
  if (!rs.ok()) Hold(ToHoldCause(rs.fault), rs.detail);
  UpdateWorld();

  const GuideCarrot* carrot = GuideCycle();  // before t0: a headless plan is not the cycle's
  const auto t0 = std::chrono::steady_clock::now();
  PlannerInput in;
  in.q = &reading_.q;
  if (estimator_) {
    in.q = &estimator_->Update(reading_);
    if (estimator_->mismatch() && !holding_)
      Hold(HoldCause::kModelMismatch, estimator_->mismatch_reason());
  }
  in.tip_measured = reading_.tip;
  in.target = world_.target();
  in.obstacles = world_.spheres().data();
  in.num_obstacles = static_cast<int>(world_.spheres().size());
  in.scene = world_.scene();
  in.scene_scratch = scene_scratch_.get();
  in.scene_ids = world_.scene_ids().data();
  in.dt = dt;
  in.guide = carrot;
  has_carrot_ = carrot != nullptr;
  if (carrot) last_carrot_ = *carrot;  // fixed capacity: no allocation
  PlanStep(scenario_.robot, params_, in, &ws_, &memory_);
  const auto t1 = std::chrono::steady_clock::now();
  last_cycle_us_ = std::chrono::duration<double, std::micro>(t1 - t0).count();
  if (!ws_.out.valid)
    Hold(HoldCause::kPlannerNan, "planner produced a non-finite velocity; zeroed");

  if (holding_) {
    // Ramp every velocity toward zero at the hold deceleration, from no more than the tendon
    // speed limit (a huge last command would otherwise take long to ramp down).
    const double cap = scenario_.robot.limits.tendon_speed;
    const double top = command_.cwiseAbs().maxCoeff();
    if (top > cap) command_ *= cap / top;
    const double dv = kHoldDeceleration * dt;
    for (int i = 0; i < command_.size(); ++i) {
      const double v = command_[i];
      command_[i] = std::abs(v) <= dv ? 0.0 : v - std::copysign(dv, v);
    }
  } else if (!scenario_.script.empty()) {
    // A scripted scenario (docs/CALIBRATION.md, An excitation plan): the motors follow the
    // script from the encoders' lengths, within the tendon speed limit; the planner still runs
    // for its diagnostics, and a HOLD stops the script as it stops the planner.
    FollowScript(scenario_.script, time_, dt, reading_.q, scenario_.robot.limits.tendon_speed,
                 &script_ref_, &script_next_, &command_);
  } else {
    command_ = ws_.out.qdot;
  }
  const PlantStatus cs = plant_->Command(command_, dt);
  if (!cs.ok()) Hold(ToHoldCause(cs.fault), cs.detail);

  metrics_.Add(reading_.q, ws_.kin, reading_.tip, world_.target(), world_.spheres().data(),
               static_cast<int>(world_.spheres().size()), dt, last_cycle_us_, plant_->true_body(),
               world_.scene(), scene_scratch_.get());
  ++cycle_;
  time_ = cycle_ * dt;
}

}  // namespace tendril
