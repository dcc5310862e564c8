// The live world: it moves obstacles and target exactly as the scenario file says until
// someone edits it; an edit takes effect at the time it is made and the motion goes on from
// there; and saving what is on screen gives a file whose world starts where this one is.
#include "core/world/world.h"

#include <gtest/gtest.h>

#include "core/alloc/alloc_counter.h"
#include "core/loop/simulation.h"

namespace tendril {
namespace {

// The motion scenario files have always meant: centre at t = 0 plus t times the velocity.
Vec3 FileObstacleAt(const WorldObstacle& spec, double t) { return spec.center + t * spec.velocity; }

// A scenario whose target has a velocity and a start time (the shipped ones have lines).
Scenario DelayedVelocityTarget() {
  Scenario sc = LoadScenario("a1-moving-obstacles");
  sc.target.velocity = Vec3(0.001, -0.002, 0.0005);
  sc.target.start_time = 2.5;
  return sc;
}

TEST(World, ReproducesTheScenarioMotionExactly) {
  std::vector<Scenario> scenarios;
  for (const std::string& name : ListScenarios()) scenarios.push_back(LoadScenario(name));
  scenarios.push_back(DelayedVelocityTarget());
  for (const Scenario& sc : scenarios) {
    World world(sc);
    ASSERT_EQ(world.num_obstacles(), static_cast<int>(sc.obstacles.size())) << sc.name;
    for (int k = 0; k <= 4000; ++k) {
      const double t = k * 0.001 * 7.3;  // 0 .. 29.2 s, off the cycle grid too
      world.Advance(t);
      ASSERT_EQ(world.target(), sc.target.At(t)) << sc.name << " t " << t;
      size_t j = 0;  // the spheres, in obstacle order (the other kinds are in the scene)
      for (size_t b = 0; b < sc.obstacles.size(); ++b) {
        if (sc.obstacles[b].kind() != ObstacleKind::kSphere) continue;
        ASSERT_LT(j, world.spheres().size()) << sc.name;
        ASSERT_EQ(world.spheres()[j].center, FileObstacleAt(sc.obstacles[b], t))
            << sc.name << " obstacle " << b << " t " << t;
        ASSERT_EQ(world.spheres()[j].radius, std::get<SphereShape>(sc.obstacles[b].shape).radius);
        ++j;
      }
      ASSERT_EQ(j, world.spheres().size()) << sc.name;
    }
  }
}

TEST(World, AdvanceAllocatesNothingAndMeasuredObstaclesReplaceTheFirst) {
  const Scenario sc = LoadScenario("a1-moving-obstacles");
  World world(sc);
  world.Add(WorldObstacle::Sphere(Vec3(0.1, 0.1, 0.1), 0.01));  // an operator's, within reserve
  const Vec3 measured(0.5, 0.6, 0.7);
  const long long before = ThreadAllocationCount();
  for (int k = 0; k < 1000; ++k) world.Advance(k * 0.001, &measured, 1);
  EXPECT_EQ(ThreadAllocationCount() - before, 0);
  EXPECT_EQ(world.spheres()[0].center, measured);
  EXPECT_EQ(world.spheres()[1].center, FileObstacleAt(sc.obstacles[1], 0.999));
  EXPECT_EQ(world.spheres()[2].center, Vec3(0.1, 0.1, 0.1));
}

TEST(World, AnEditTakesEffectWhenMadeAndMotionGoesOnFromThere) {
  const Scenario sc = LoadScenario("a1-moving-obstacles");
  ASSERT_GE(sc.obstacles.size(), 2u);
  World world(sc);
  const double t_edit = 3.2;
  const Vec3 put(0.03, -0.02, 0.31), v(0.0, 0.004, -0.001);
  world.Move(0, put, t_edit);
  world.SetVelocity(0, v, t_edit);

  world.Advance(t_edit);
  EXPECT_EQ(world.spheres()[0].center, put);  // exactly where the operator put it, now
  for (double dt : {0.001, 0.5, 1.75, 10.0}) {
    world.Advance(t_edit + dt);
    EXPECT_LT((world.spheres()[0].center - (put + dt * v)).norm(), 1e-15) << dt;
    // The other obstacle still runs on the file's motion.
    EXPECT_EQ(world.spheres()[1].center, FileObstacleAt(sc.obstacles[1], t_edit + dt));
  }
  EXPECT_EQ(world.ObstacleAt(0, t_edit).center, put);
  EXPECT_EQ(world.obstacles()[0].motion(), ObstacleMotion::kConstantVelocity);

  // A drag holds it; the drop lets it move on from where it was dropped.
  world.SetDragged(0, true, 5.0);
  const Vec3 held = put + (5.0 - t_edit) * v;
  EXPECT_EQ(world.obstacles()[0].motion(), ObstacleMotion::kDragged);
  EXPECT_LT((world.ObstacleAt(0, 8.0).center - held).norm(), 1e-15);
  world.SetDragged(0, false, 8.0);
  EXPECT_LT((world.ObstacleAt(0, 9.0).center - (held + 1.0 * v)).norm(), 1e-15);

  // Stopping it: it stays where it is at the time of the edit.
  world.SetVelocity(0, Vec3::Zero(), 9.0);
  EXPECT_EQ(world.obstacles()[0].motion(), ObstacleMotion::kStatic);
  EXPECT_EQ(world.ObstacleAt(0, 20.0).center, world.ObstacleAt(0, 9.0).center);

  // Delete and add.
  world.Remove(0);
  ASSERT_EQ(world.num_obstacles(), 1);
  world.Advance(12.0);
  EXPECT_EQ(world.spheres().size(), 1u);
  EXPECT_EQ(world.spheres()[0].center, FileObstacleAt(sc.obstacles[1], 12.0));
  WorldObstacle added = WorldObstacle::Sphere(Vec3(0, 0.05, 0.3), 0.012);
  added.velocity = Vec3(0.001, 0, 0);
  added.time = 12.0;
  EXPECT_EQ(world.Add(added), 1);
  world.Advance(14.0);
  EXPECT_LT((world.spheres()[1].center - Vec3(0.002, 0.05, 0.3)).norm(), 1e-15);
}

TEST(World, TheTargetCanBeHeldOrGivenItsScenarioMotionBack) {
  const Scenario sc = LoadScenario("b-moving-target");
  World world(sc);
  world.SetTargetPosition(Vec3(0.01, 0.02, 0.3));
  world.Advance(7.0);
  EXPECT_EQ(world.target(), Vec3(0.01, 0.02, 0.3));
  world.SetTarget(sc.target);
  world.Advance(7.0);
  EXPECT_EQ(world.target(), sc.target.At(7.0));
}

// The world state at time t of `a` and at time s of `b`, compared: positions to the file's
// printed precision, everything else exactly.
void ExpectSameWorld(const World& a, double t, const World& b, double s) {
  ASSERT_EQ(a.num_obstacles(), b.num_obstacles());
  for (int i = 0; i < a.num_obstacles(); ++i) {
    const WorldObstacle oa = a.ObstacleAt(i, t), ob = b.ObstacleAt(i, s);
    EXPECT_LT((oa.center - ob.center).norm(), 1e-9) << "obstacle " << i << " at " << t;
    EXPECT_LT((oa.velocity - ob.velocity).norm(), 1e-12) << "obstacle " << i;
    EXPECT_EQ(oa.kind(), ob.kind());
    EXPECT_EQ(oa.Describe(), ob.Describe());  // the shape's numbers
    const auto* sa = std::get_if<SphereShape>(&oa.shape);
    const auto* sb = std::get_if<SphereShape>(&ob.shape);
    ASSERT_EQ(sa != nullptr, sb != nullptr);
    if (sa) {
      EXPECT_EQ(sa->radius, sb->radius);
      EXPECT_EQ(sa->draw_mesh, sb->draw_mesh);
    }
  }
  EXPECT_LT((a.TargetAt(t) - b.TargetAt(s)).norm(), 1e-9) << "target at " << t;
}

TEST(World, SavingWhatIsOnScreenRoundTripsToTheSameWorld) {
  const Scenario base = LoadScenario("b-moving-target");  // a target on a line, moving late
  World world(base);
  world.Move(0, Vec3(0.04, 0.03, 0.33), 3.2);
  world.SetVelocity(0, Vec3(0.002, -0.001, 0), 3.2);
  WorldObstacle extra = WorldObstacle::Sphere(Vec3(0.1, 0.0, 0.3), 0.015, "meshes/rock.stl");
  extra.time = 3.2;
  world.Add(extra);

  for (double now : {0.0, 2.0, 7.25, 400.0}) {  // 400 s: the target's line is done
    const Scenario saved = world.ToScenario(base, now);
    const Scenario back = LoadScenarioFromYaml(ScenarioToYaml(saved), base.file);
    const World loaded(back);
    for (double s : {0.0, 0.5, 3.0, 40.0}) ExpectSameWorld(world, now + s, loaded, s);
  }
}

TEST(World, TheSimulationPlansAgainstTheEditedWorld) {
  Simulation sim(LoadScenario("a1-moving-obstacles"));
  ASSERT_TRUE(sim.Start(nullptr));
  for (int c = 0; c < 100; ++c) sim.Step();
  const Vec3 put(0.0, 0.05, 0.34);
  sim.world().Move(1, put, sim.time());
  sim.world().SetVelocity(1, Vec3::Zero(), sim.time());
  sim.Step();
  EXPECT_EQ(sim.obstacles()[1].center, put);
  EXPECT_EQ(sim.scenario().obstacles[1].center,
            LoadScenario("a1-moving-obstacles").obstacles[1].center);
}

}  // namespace
}  // namespace tendril
