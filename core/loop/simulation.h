// A scenario running against a plant: the world (moving obstacles and target), the planner,
// the plant, HOLD on faults, and the run's metrics. Single-threaded; the GUI's worker thread
// owns one and talks to the UI through commands and snapshots.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "core/loop/guide_state.h"
#include "core/loop/plant.h"
#include "core/loop/run_metrics.h"
#include "core/loop/state_estimator.h"
#include "core/planner/planner.h"
#include "core/world/scenario.h"
#include "core/world/world.h"

namespace tendril {

class Simulation {
 public:
  // Runs `scenario` against `plant` (when null, the plant the robot file asks for: MakeModelPlant,
  // the ideal SimulatedPlant unless the robot file has a `plant_model` block).
  explicit Simulation(const Scenario& scenario, std::unique_ptr<Plant> plant = nullptr);
  ~Simulation();

  // Connects the plant and reads its state back; false with *error on failure.
  bool Start(std::string* error);
  // One cycle at time(): world -> read -> plan -> command -> metrics.
  void Step();
  void Stop();

  // Cycles in the scenario's duration.
  long long TotalCycles() const;
  double time() const { return time_; }
  long long cycle() const { return cycle_; }

  // HOLD: tendon velocities ramp to zero; motion resumes only after Rearm().
  bool holding() const { return holding_; }
  // Latches HOLD for `cause` unless already holding; a cause that is a fault
  // (HoldCauseRow::fault) is logged in faults().
  void Hold(HoldCause cause, const std::string& detail);
  void Rearm();
  // The faults that began a HOLD (kind EventKind::kFault), oldest first.
  const std::vector<LoggedEvent>& faults() const { return faults_; }
  // The current (or last) HOLD: its cause, detail and time; hold_count() changes with it.
  const LoggedEvent& hold() const { return hold_; }
  int hold_count() const { return hold_count_; }

  // Replaces the plant between cycles (docs/ARCHITECTURE.md, Threads). Refused unless the arm is at
  // rest (HOLD ramped to zero, or never moved); the new plant is started and its state read back
  // before the old one is stopped, and the system stays in HOLD (HoldCause::kPlantSwitch, not a
  // fault) until the operator re-arms. On failure the old plant keeps running and *error says
  // why.
  bool SwitchPlant(std::unique_ptr<Plant> next, std::string* error);
  int plant_switches() const { return plant_switches_; }

  // The planner plans on `estimator`'s state instead of the encoders' (sim.estimate: observer;
  // docs/USER_GUIDE.md, Homing and the backbone observer); null: on the encoders'. Set before
  // Start or between cycles; the estimator is reset at Start, at a plant switch and at every
  // re-arm, and its latched mismatch HOLDs (HoldCause::kModelMismatch).
  void SetEstimator(std::unique_ptr<StateEstimator> estimator);
  const StateEstimator* estimator() const { return estimator_.get(); }

  // The scenario as given to the constructor (the file's spec; the live world and parameters
  // start from it and are edited below).
  const Scenario& scenario() const { return scenario_; }
  // The live world (obstacles, target, their motion) and the planner's parameters; change
  // them only between cycles (docs/ARCHITECTURE.md, Data flow of a cycle).
  World& world() { return world_; }
  const World& world() const { return world_; }
  PlannerParams& params() { return params_; }
  const PlannerParams& params() const { return params_; }

  const RobotModel& robot() const { return scenario_.robot; }
  const PlantReading& reading() const { return reading_; }
  const PlannerOutput& planner_output() const { return ws_.out; }
  // Local-minimum detector and escape state carried across cycles.
  const PlannerMemory& planner_memory() const { return memory_; }
  const KinematicsWorkspace& kinematics() const { return ws_.kin; }
  // The target and the obstacles' planning spheres of the last cycle (or of construction).
  const Vec3& target() const { return world_.target(); }
  const std::vector<Obstacle>& obstacles() const { return world_.spheres(); }
  const VecQ& commanded_qdot() const { return command_; }
  const RunMetrics& metrics() const { return metrics_; }
  Plant& plant() { return *plant_; }
  const Plant& plant() const { return *plant_; }
  double last_cycle_us() const { return last_cycle_us_; }

  // The global guide (docs/CONVENTIONS.md, Global guide: in the loop), with params().guide
  // global. By default the Simulation plans itself, in Step, with an iteration bound, and applies
  // a plan guide_latency after it was asked for (re-checked against the world of then), so a
  // headless run is deterministic. With set_external_guide(true) it does not plan: an outside
  // thread reads guide_replan_reason() and hands its paths to SetGuidePath between cycles.
  void set_external_guide(bool external);
  // Puts `path` in effect now (null or not found: none); its target is the current one.
  void SetGuidePath(std::shared_ptr<const GuidePath> path);
  std::shared_ptr<const GuidePath> guide_path() const;
  GuideReplanReason guide_replan_reason() const;
  const GuideStats& guide_stats() const;
  const std::vector<GuideEvent>& guide_events() const;
  // The carrot the last Step handed PlanStep (null: none, the attraction was eq. 7's): what a
  // recording keeps of the guide so that `replay --verify` re-plans guided cycles
  // (docs/CONVENTIONS.md, Recordings).
  const GuideCarrot* guide_carrot() const { return has_carrot_ ? &last_carrot_ : nullptr; }

 private:
  void UpdateWorld();
  // The guide's part of a cycle: replan triggers, plans, the carrot (null: no guidance).
  const GuideCarrot* GuideCycle();
  GuideReplanReason GuideReplanNeeded();
  void PlanGuide(GuideReplanReason reason);
  void ApplyPendingGuide();
  void InstallGuidePath(std::shared_ptr<const GuidePath> path, const Vec3& target);

  const Scenario scenario_;
  World world_;
  PlannerParams params_;
  std::unique_ptr<Plant> plant_;
  PlannerWorkspace ws_;
  std::unique_ptr<SceneQueryScratch> scene_scratch_;  // the exact queries of planner and metrics
  PlannerMemory memory_;
  RunMetrics metrics_;
  PlantReading reading_;
  VecQ command_;
  VecQ script_ref_, script_next_;  // the actuator script's lengths now and a cycle on
  double time_ = 0;
  long long cycle_ = 0;
  bool holding_ = false;
  std::vector<LoggedEvent> faults_;
  LoggedEvent hold_;
  int hold_count_ = 0;
  double last_cycle_us_ = 0;
  int plant_switches_ = 0;
  std::unique_ptr<StateEstimator> estimator_;
  std::unique_ptr<GuideState> guide_;
  GuideCarrot last_carrot_;  // a copy: the guide's own may change between cycles
  bool has_carrot_ = false;
};

// Tendon deceleration used to ramp velocities to zero in HOLD [m/s^2].
inline constexpr double kHoldDeceleration = 0.5;

}  // namespace tendril
