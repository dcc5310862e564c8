#include "core/loop/realistic_plant.h"

#include <algorithm>
#include <cmath>

#include "core/model/tendon_routing.h"

namespace tendril {
namespace {

// Fixed-point passes of the tendon tension (compliance) and of the gravity moment (sag).
constexpr int kTensionPasses = 3;
constexpr int kSagPasses = 3;

}  // namespace

void EffectiveTendons(const RobotModel& model, const VecQ& tendon_q, VecQ* effective_q) {
  const PlantModelConfig& pm = model.plant_model;
  *effective_q = tendon_q;
  // With a true routing the motors pull by the model's routing and the arm bends by its own,
  // each tendon through its own slack (docs/CALIBRATION.md, The model).
  VecQ routed = tendon_q;
  if (!pm.routing.empty()) {
    VecQ pulls;
    PullsFromLengths(model, model.routing, tendon_q, &pulls);
    if (!LengthsFromPulls(model, pm.routing, pulls, true, tendon_q, &routed)) routed = tendon_q;
  }
  for (int i = 0; i < model.num_segments(); ++i) {
    const SegmentSpec& spec = model.segments[i];
    Vec3 rest;
    for (int j = 0; j < 3; ++j) {
      const int t = TendonIndex(i, j);
      rest[j] = pm.routing.empty()
                    ? spec.normal_length + DeadBand(tendon_q[t] - spec.normal_length, pm.slack)
                    : routed[t];
    }
    Vec3 l = rest;
    if (pm.tendon_stiffness > 0) {
      // Tension: the pretension plus the least non-negative tensions whose moment about the
      // backbone, sum_j t_j d e_j, holds the elastic moment EI u (e_j: tendon directions).
      Vec3 tension = Vec3::Constant(pm.pretension);
      for (int pass = 0; pass < kTensionPasses; ++pass) {
        l = rest.cwiseProduct(Vec3::Ones() + tension / pm.tendon_stiffness);
        const SegmentShape sh = ShapeFromTendons(spec, l);
        Vec3 proj;
        for (int j = 0; j < 3; ++j) {
          const double b = 2 * M_PI * j / 3 + spec.tendon_offset;
          proj[j] = sh.ux * std::cos(b) + sh.uy * std::sin(b);
        }
        const double gain = 2.0 / 3.0 * pm.bending_stiffness / spec.tendon_radius;
        tension = Vec3::Constant(pm.pretension) + gain * (proj - Vec3::Constant(proj.minCoeff()));
      }
      l = rest.cwiseProduct(Vec3::Ones() + tension / pm.tendon_stiffness);
    }
    for (int j = 0; j < 3; ++j) (*effective_q)[TendonIndex(i, j)] = l[j];
  }
}

void TrueBody::Update(const RobotModel& model, const VecQ& effective_q, KinematicsWorkspace* kin,
                      int steps) {
  UpdateKinematics(model, effective_q, kin);
  num_segments_ = model.num_segments();
  steps_per_segment_ = std::clamp(steps, 1, kSagSteps);
  steps_ = num_segments_ * steps_per_segment_;
  for (int k = 0; k < steps_; ++k) {
    const SegmentShape& sh = kin->shape[k / steps_per_segment_];
    ux_[k] = sh.ux;
    uy_[k] = sh.uy;
    h_[k] = sh.s / steps_per_segment_;
  }
  Integrate(*kin);
  if (!model.plant_model.Sags()) return;
  for (int pass = 0; pass < kSagPasses; ++pass) {
    AddGravityCurvature(model, *kin);
    Integrate(*kin);
  }
}

void TrueBody::Integrate(const KinematicsWorkspace& kin) {
  R_[0] = kin.frame_R[0];
  p_[0] = kin.frame_o[0];
  Vec3 dp;
  Mat3 dR;
  for (int k = 0; k < steps_; ++k) {
    ArcTransform(ux_[k], uy_[k], h_[k], &dp, &dR);
    p_[k + 1] = p_[k] + R_[k] * dp;
    R_[k + 1] = R_[k] * dR;
  }
}

// Kirchhoff rod statics, small deflection: the internal moment at a step is the moment of the
// weight beyond it, m = sum (c' - c) x f' (lumped at step midpoints), and the body-frame curvature
// grows by R^T m / EI (bending only: torsion is taken as rigid). Evaluated on the current shape.
void TrueBody::AddGravityCurvature(const RobotModel& model, const KinematicsWorkspace& kin) {
  const PlantModelConfig& pm = model.plant_model;
  Vec3 force = Vec3::Zero();   // weight beyond the current step [N]
  Vec3 moment = Vec3::Zero();  // sum of c' x f' beyond it [N m]
  for (int k = steps_ - 1; k >= 0; --k) {
    const Vec3 c = 0.5 * (p_[k] + p_[k + 1]);
    const Vec3 m_world = moment - c.cross(force);
    const Vec3 m_body = R_[k].transpose() * m_world;
    const SegmentShape& sh = kin.shape[k / steps_per_segment_];
    // Body angular rate (-uy, ux, 0) gains m_body / EI.
    ux_[k] = sh.ux + m_body.y() / pm.bending_stiffness;
    uy_[k] = sh.uy - m_body.x() / pm.bending_stiffness;
    const Vec3 f = pm.mass_per_length * h_[k] * pm.gravity;
    force += f;
    moment += c.cross(f);
  }
}

Vec3 TrueBody::Point(int segment, double xi) const {
  const double x = std::clamp(xi, 0.0, 1.0) * steps_per_segment_;
  const int local = std::min(static_cast<int>(x), steps_per_segment_ - 1);
  const int k = segment * steps_per_segment_ + local;
  Vec3 dp;
  ArcTransform(ux_[k], uy_[k], (x - local) * h_[k], &dp, nullptr);
  return p_[k] + R_[k] * dp;
}

void ModelEquivalentTendons(const RobotModel& model, const VecQ& motor_q, int steps, TrueBody* body,
                            KinematicsWorkspace* kin, VecQ* equivalent_q) {
  EffectiveTendons(model, motor_q, equivalent_q);
  if (!model.plant_model.Sags()) return;
  body->Update(model, *equivalent_q, kin, steps);
  for (int i = 0; i < model.num_segments(); ++i) {
    // Relative rotation of the segment's end frame: exp([w]), w = s (-uy, ux, 0) for an arc.
    const Mat3 rel = body->segment_rotation(i).transpose() * body->segment_rotation(i + 1);
    const Eigen::AngleAxisd aa(rel);
    const Vec3 w = aa.angle() * aa.axis();
    const double s = kin->shape[i].s;
    const SegmentShape arc{s, w.y() / s, -w.x() / s};
    equivalent_q->segment<3>(TendonIndex(i, 0)) = TendonsFromShape(model.segments[i], arc);
  }
}

RealisticPlant::RealisticPlant(const RobotModel& model, const VecQ& initial_q, Options options)
    : model_(model),
      options_(std::move(options)),
      motors_(model, initial_q),
      tendon_side_(initial_q),
      effective_(initial_q),
      encoder_offset_(VecQ::Zero(initial_q.size())),
      rng_(options_.seed) {
  if (options_.encoder_start.size() == initial_q.size()) {
    encoder_offset_ = options_.encoder_start - initial_q;
  }
}

bool RealisticPlant::Start(std::string* error) {
  if (!motors_.Start(error)) return false;
  if (options_.encoder_start.size() != 0 && options_.encoder_start.size() != model_.dof()) {
    if (error) *error = "realistic plant: encoder start state has the wrong size";
    return false;
  }
  if (!(options_.tracker_period >= 0 && options_.tracker_latency >= 0)) {
    if (error) *error = "realistic plant: tracker period and latency must be >= 0";
    return false;
  }
  UpdateBody();
  return true;
}

void RealisticPlant::UpdateBody() {
  const VecQ& m = motors_.q();
  const double b = model_.plant_model.backlash;
  for (int i = 0; i < kBaseDof; ++i) tendon_side_[i] = m[i];
  for (int i = kBaseDof; i < model_.dof(); ++i) {
    tendon_side_[i] = std::clamp(tendon_side_[i], m[i] - b, m[i] + b);
  }
  EffectiveTendons(model_, tendon_side_, &effective_);
  body_.Update(model_, effective_, &kin_);
  Sample& s = history_[samples_ % kHistory];
  s.time = time_;
  s.tip = body_.tip();
  s.axis = body_.tip_axis();
  ++samples_;
}

// The tracker's frame of the true tip at `sample_time` (the newest history sample not after it),
// with noise drawn once per frame.
void RealisticPlant::EmitFrame(double sample_time) {
  const long long oldest = std::max(0LL, samples_ - kHistory);
  long long k = samples_ - 1;
  while (k > oldest && history_[k % kHistory].time > sample_time + 1e-12) --k;
  frame_ = history_[k % kHistory];
  const double sp = options_.tracker_noise;
  const double sa = model_.plant_model.tracker_axis_noise;
  for (int i = 0; i < 3; ++i) {
    if (sp > 0) frame_.tip[i] += sp * normal_(rng_);
  }
  if (sa > 0) {
    for (int i = 0; i < 3; ++i) frame_.axis[i] += sa * normal_(rng_);
    frame_.axis.normalize();
  }
  has_frame_ = true;
}

PlantStatus RealisticPlant::Read(PlantReading* r) {
  if (samples_ == 0) UpdateBody();  // read before Start: the body at the initial state
  r->time_s = time_;
  r->q = motors_.q() + encoder_offset_;
  const double visible = time_ - options_.tracker_latency;
  double sample_time = visible;
  if (options_.tracker_period > 0) {
    sample_time = std::floor(visible / options_.tracker_period + 1e-9) * options_.tracker_period;
  }
  if (sample_time >= 0 && (!has_frame_ || sample_time > frame_.time + 1e-12)) {
    EmitFrame(sample_time);
  }
  r->tip_measured = has_frame_;
  r->tip = frame_.tip;
  r->tip_axis_measured = has_frame_;
  r->tip_axis = frame_.axis;
  r->tip_time_s = frame_.time;
  r->num_tracked_obstacles = 0;
  return {};
}

PlantStatus RealisticPlant::Command(const VecQ& qdot, double dt) {
  PlantStatus st = motors_.Command(qdot, dt);
  if (!st.ok()) {
    st.detail = "realistic plant: non-finite or mis-sized command refused";
    return st;
  }
  time_ += dt;
  UpdateBody();
  return {};
}

std::unique_ptr<Plant> MakeModelPlant(const RobotModel& model, const VecQ& initial_q,
                                      double tracker_noise_m, unsigned long long seed) {
  if (model.plant_model.Ideal()) {
    return std::make_unique<SimulatedPlant>(model, initial_q, tracker_noise_m, seed);
  }
  RealisticPlant::Options o;
  o.tracker_noise = tracker_noise_m;
  o.seed = seed;
  return std::make_unique<RealisticPlant>(model, initial_q, std::move(o));
}

}  // namespace tendril
