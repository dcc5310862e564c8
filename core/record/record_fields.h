// The field lists of the recording's records (docs/CONVENTIONS.md, Recordings): one function
// template per record type names its fields in file order, and drives both the writer
// (PayloadOut, over const data) and the reader (PayloadIn, over the record's payload), so a
// field's place is written once. Internal to core/record; the byte sink (framing, CRC, file)
// is recording.cc's and does not see these.
#pragma once

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/base/overloaded.h"
#include "core/base/types.h"
#include "core/planner/planner.h"
#include "core/world/obstacle.h"

namespace tendril::record {

// Appends fields to a payload buffer (reserved by its owner: no allocation once it has grown).
class PayloadOut {
 public:
  explicit PayloadOut(std::vector<unsigned char>* b) : b_(b) {}
  template <typename T>
  void Num(const T& v) {
    const size_t at = b_->size();
    b_->resize(at + sizeof(T));
    std::memcpy(b_->data() + at, &v, sizeof(T));
  }
  void Flag(const bool& v) { Num<unsigned char>(v ? 1 : 0); }
  void V3(const Vec3& v) {
    for (int i = 0; i < 3; ++i) Num<double>(v[i]);
  }
  void Str(const std::string& s) {
    Num<unsigned>(static_cast<unsigned>(s.size()));
    const size_t at = b_->size();
    b_->resize(at + s.size());
    if (!s.empty()) std::memcpy(b_->data() + at, s.data(), s.size());
  }
  // A vector with its u16 length first; Values: one of the same length, values only.
  void Vector(const VecQ& v) {
    Num<unsigned short>(static_cast<unsigned short>(v.size()));
    Values(v, v);
  }
  void Values(const VecQ& v, const VecQ& /*sized_as*/) {
    for (int i = 0; i < v.size(); ++i) Num<double>(v[i]);
  }
  // A u16 length alone (the values follow later in the record).
  void Size(const VecQ& v) { Num<unsigned short>(static_cast<unsigned short>(v.size())); }
  // Reader-side sizing of a list whose length came earlier; nothing to write.
  template <typename V, typename T>
  void Resize(const V& /*v*/, size_t /*n*/, const T& /*init*/) {}
  void Kind(const ObstacleKind& k) { Num<unsigned char>(static_cast<unsigned char>(k)); }
  // Fields in file order, each by its type: numbers as they are, bool as u8, Vec3 as 3 f64,
  // strings and VecQ with their lengths first, ObstacleKind as u8.
  template <typename... F>
  void Fields(const F&... f) {
    (Field(f), ...);
  }
  // u16 count, then each element's fields.
  template <typename T, typename Fields>
  void List(const std::vector<T>& items, Fields fields) {
    Num<unsigned short>(static_cast<unsigned short>(items.size()));
    for (const T& x : items) fields(*this, x);
  }
  bool ok() const { return true; }

 private:
  template <typename T>
  void Field(const T& v) {
    Num(v);
  }
  void Field(const bool& v) { Flag(v); }
  void Field(const Vec3& v) { V3(v); }
  void Field(const std::string& s) { Str(s); }
  void Field(const VecQ& v) { Vector(v); }
  void Field(const ObstacleKind& k) { Kind(k); }

  std::vector<unsigned char>* b_;
};

// Reads fields from one record's payload, bounds-checked; ok() is false once one was missing
// or invalid, and done() whether the payload was used up exactly.
class PayloadIn {
 public:
  PayloadIn(const unsigned char* p, size_t n) : p_(p), n_(n) {}
  template <typename T>
  void Num(T& v) {
    if (!ok_ || n_ - i_ < sizeof(T)) {
      ok_ = false;
      return;
    }
    std::memcpy(&v, p_ + i_, sizeof(T));
    i_ += sizeof(T);
  }
  void Flag(bool& v) {
    unsigned char x = 0;
    Num(x);
    v = x != 0;
  }
  void V3(Vec3& v) {
    for (int i = 0; i < 3; ++i) Num(v[i]);
  }
  void Str(std::string& s) {
    unsigned len = 0;
    Num(len);
    if (!ok_ || len > n_ - i_) {
      ok_ = false;
      return;
    }
    s.assign(reinterpret_cast<const char*>(p_ + i_), len);
    i_ += len;
  }
  void Vector(VecQ& v) {
    unsigned short n = 0;
    Num(n);
    v.resize(ok_ ? n : 0);
    for (int i = 0; i < v.size(); ++i) Num(v[i]);
  }
  void Values(VecQ& v, const VecQ& sized_as) {
    v.resize(sized_as.size());
    for (int i = 0; i < v.size(); ++i) Num(v[i]);
  }
  void Size(VecQ& v) {
    unsigned short n = 0;
    Num(n);
    v.resize(ok_ ? n : 0);
  }
  template <typename V, typename T>
  void Resize(V& v, size_t n, const T& init) {
    v.assign(ok_ ? n : 0, init);
  }
  void Kind(ObstacleKind& k) {
    unsigned char x = 0;
    Num(x);
    if (x > static_cast<unsigned char>(ObstacleKind::kPointSet)) ok_ = false;
    k = static_cast<ObstacleKind>(ok_ ? x : 0);
  }
  template <typename... F>
  void Fields(F&... f) {
    (Field(f), ...);
  }
  template <typename T, typename Fields>
  void List(std::vector<T>& items, Fields fields) {
    unsigned short n = 0;
    Num(n);
    items.resize(ok_ ? n : 0);
    for (T& x : items) fields(*this, x);
  }
  bool ok() const { return ok_; }
  bool done() const { return ok_ && i_ == n_; }

 private:
  template <typename T>
  void Field(T& v) {
    Num(v);
  }
  void Field(bool& v) { Flag(v); }
  void Field(Vec3& v) { V3(v); }
  void Field(std::string& s) { Str(s); }
  void Field(VecQ& v) { Vector(v); }
  void Field(ObstacleKind& k) { Kind(k); }

  const unsigned char* p_;
  size_t n_;
  size_t i_ = 0;
  bool ok_ = true;
};

// Record type 1, a cycle: what the planner saw and did. C is RecordedCycle, or the writer's
// CycleOut view of the simulation.
template <typename Io, typename C>
void CycleFields(Io& io, C& c) {
  io.Fields(c.time, c.q);
  io.Values(c.qdot, c.q);
  io.Fields(c.tip, c.target);
  io.List(c.obstacles, [](Io& o, auto& s) { o.Fields(s.center, s.radius); });
  io.Fields(c.w, c.min_rho, c.active_repulsions, c.hold);
}

// Record type 2, an event: its kind by name (EventKindName, core/loop/events.h).
template <typename Io, typename E>
void EventFields(Io& io, E& e) {
  io.Fields(e.time, e.name, e.detail);
}

// Record types 3 (scenario) and 4 (planner parameters): the time and a YAML text.
template <typename Io, typename T>
void TextFields(Io& io, T& t) {
  io.Fields(t.time, t.text);
}

// Record type 8, the estimate of the cycle before it. E is RecordedEstimate or EstimateOut.
template <typename Io, typename E>
void EstimateFields(Io& io, E& e) {
  io.Fields(e.time, e.q, e.innovation, e.disagreement, e.sigma, e.mismatch);
}

// Record type 12, the tracker frame the cycle before it used: the coil's axis (world frame,
// unit) and the frame's time. A has `time`, a Vec3 `axis` and `frame_time`.
template <typename Io, typename A>
void TipAxisFields(Io& io, A& a) {
  io.Fields(a.time, a.axis, a.frame_time);
}

// Record type 10, the carrot of the cycle before it. C has `time` and a GuideCarrot `carrot`:
// its actuator count comes before the tip, its values after.
template <typename Io, typename C>
void CarrotFields(Io& io, C& c) {
  io.Fields(c.time);
  io.Size(c.carrot.q);
  io.Fields(c.carrot.tip);
  io.Values(c.carrot.q, c.carrot.q);
  io.Fields(c.carrot.at_end, c.carrot.goal_tip);
}

// Record type 9, a guide path: `n` waypoints of `dof` values, then their tips. P has time,
// n, dof (u16 each), waypoints and tip_curve (at least n of each).
template <typename Io, typename P>
void GuidePathFields(Io& io, P& p) {
  io.Fields(p.time, p.n, p.dof);
  io.Resize(p.waypoints, p.n, VecQ::Zero(p.dof));
  io.Resize(p.tip_curve, p.n, Vec3::Zero());
  for (int k = 0; k < p.n; ++k) io.Values(p.waypoints[k], p.waypoints[k]);
  for (int k = 0; k < p.n; ++k) io.V3(p.tip_curve[k]);
}

// One obstacle of record type 11 (the obstacle table, docs/CONVENTIONS.md, Recordings) as the
// file has it: its id, kind, whether it is held, where it is (`center`: a sphere's centre as
// the planner saw it, else its frame's origin), how it moves, every kind's shape numbers (those
// its kind has not at these defaults) and then its file (a mesh's geometry, a sphere's drawing
// mesh, a point set's points; "" for none). The triangles and points themselves are not
// recorded: they come from the file, or from the part's scenario obstacle of the same id.
struct ObstacleRow {
  int id = -1;
  ObstacleKind kind = ObstacleKind::kSphere;
  bool dragged = false;
  Vec3 center = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();
  double radius = 0.01;      // a sphere's, a capsule's, a point set's
  Vec3 size = Vec3::Zero();  // a box's
  Vec3 a = Vec3::Zero();     // a capsule's
  Vec3 b = Vec3::Zero();
  double scale = 1;  // a mesh's
};
template <typename Io, typename R, typename S>
void ObstacleFields(Io& io, R& row, S& file) {
  io.Fields(row.id, row.kind, row.dragged, row.center, row.velocity, row.rpy, row.radius, row.size,
            row.a, row.b, row.scale);
  io.Fields(file);
}

// The row of `o` with `center` (no allocation: written every cycle).
inline ObstacleRow RowOf(const WorldObstacle& o, const Vec3& center) {
  ObstacleRow row;
  row.id = o.id;
  row.kind = o.kind();
  row.dragged = o.dragged;
  row.center = center;
  row.velocity = o.velocity;
  row.rpy = o.rpy;
  std::visit(Overloaded{[&row](const SphereShape& sphere) { row.radius = sphere.radius; },
                        [&row](const CapsuleShape& capsule) {
                          row.radius = capsule.radius;
                          row.a = capsule.a;
                          row.b = capsule.b;
                        },
                        [&row](const BoxShape& box) { row.size = box.size; },
                        [&row](const MeshShape& mesh) { row.scale = mesh.scale; },
                        [&row](const PointSetShape& set) { row.radius = set.radius; }},
             o.shape);
  return row;
}
// The file of `o` in its row ("" for a kind without one).
inline const std::string& FileOf(const WorldObstacle& o) {
  static const std::string kNone;
  return std::visit(
      Overloaded{[](const SphereShape& sphere) -> const std::string& { return sphere.draw_mesh; },
                 [](const CapsuleShape&) -> const std::string& { return kNone; },
                 [](const BoxShape&) -> const std::string& { return kNone; },
                 [](const MeshShape& mesh) -> const std::string& { return mesh.file; },
                 [](const PointSetShape& set) -> const std::string& { return set.file; }},
      o.shape);
}
// The obstacle of a row read with its file (without triangles or points), at its kind's
// shape; the numbers of other kinds are dropped. False if a number is not finite or the
// scale not positive (a damaged record).
inline bool ObstacleOfRow(const ObstacleRow& row, std::string file, WorldObstacle* o) {
  if (row.id < 0 || !row.center.allFinite() || !row.velocity.allFinite() || !row.rpy.allFinite() ||
      !std::isfinite(row.radius) || !(row.scale > 0) || !row.size.allFinite() ||
      !row.a.allFinite() || !row.b.allFinite()) {
    return false;
  }
  o->id = row.id;
  o->dragged = row.dragged;
  o->center = row.center;
  o->velocity = row.velocity;
  o->rpy = row.rpy;
  switch (row.kind) {  // the file's u8, read checked (PayloadIn::Kind): the one switch of kinds
    case ObstacleKind::kSphere:
      o->shape = SphereShape{row.radius, std::move(file)};
      break;
    case ObstacleKind::kCapsule:
      o->shape = CapsuleShape{row.a, row.b, row.radius};
      break;
    case ObstacleKind::kBox:
      o->shape = BoxShape{row.size};
      break;
    case ObstacleKind::kMesh:
      o->shape = MeshShape{std::move(file), row.scale, nullptr};
      break;
    case ObstacleKind::kPointSet:
      o->shape = PointSetShape{row.radius, nullptr, std::move(file)};
      break;
  }
  return true;
}

// The names of record type 11's obstacles ("" for one without), after the list and only when
// one has a name: a u16 count (the list's) and each name. L is the table's obstacles
// (writing) or a list of names (reading).
inline const std::string& NameOf(const WorldObstacle& o) { return o.name; }
inline std::string& NameOf(std::string& name) { return name; }
template <typename Io, typename L>
void ObstacleNames(Io& io, L& list) {
  io.List(list, [](Io& i, auto& x) { i.Str(NameOf(x)); });
}

}  // namespace tendril::record
