"""Simulation, Scenario and plan_step: the summary of `tendril run`, state, HOLD, edits."""
import numpy as np
import pytest

import tendril

# Wall-clock figures: equal runs differ in them.
TIMED = {"cycle_time_us"}


@pytest.mark.parametrize("name", ["a1-moving-obstacles", "a2-base-obstacle"])
def test_run_equals_tendril_run(name, cli):
    expected = cli("run", "--scenario", name, json_out=True)
    summary = tendril.Simulation(tendril.Scenario.load(name)).run()
    assert summary["cycles"] == expected["cycles"] == 20000
    for key, value in summary.items():
        if key in TIMED:
            continue
        assert key in expected, key
        assert value == expected[key], key
    # the run's own figures are all there (the CLI adds its plant's and exit fields)
    for key in ["min_clearance_m", "min_backbone_distance_m", "collisions", "final_tip_error_m",
                "max_tip_error_m", "max_tendon_strain", "limit_violations", "tendon_jerk_rms",
                "base_travel_m", "local_minimum_events", "faults", "duration_s", "planner"]:
        assert key in summary, key


def test_step_state_and_hold():
    sc = tendril.Scenario.load("a1-moving-obstacles")
    sim = tendril.Simulation(sc)
    assert sim.total_cycles == 20000
    sim.step(100)
    assert sim.cycle == 100 and sim.time == pytest.approx(0.1)
    np.testing.assert_allclose(sim.tip, tendril.fk(sc.robot, sim.q), atol=1e-12)
    assert sim.obstacles.shape == (2, 4)
    out = sim.planner_output
    assert out["valid"] and out["qdot"].shape == (15,) and out["psps"]["position"].shape == (9, 3)
    sim.hold("test")
    assert sim.holding
    sim.step(500)  # the HOLD ramp reaches zero well within 0.5 s
    assert not sim.qdot.any()
    q_held = sim.q.copy()
    sim.step(10)
    np.testing.assert_array_equal(sim.q, q_held)
    sim.rearm()
    assert not sim.holding
    summary = sim.run()
    assert summary["cycles"] == 20000 and summary["ended_in_hold"] is False
    with pytest.raises(RuntimeError, match="finished"):
        sim.step()


def test_target_obstacles_and_params_between_steps():
    sim = tendril.Simulation(tendril.Scenario.load("a1-moving-obstacles"))
    sim.step(10)
    goal = sim.tip + np.array([0.0, 0.0, -0.01])
    sim.set_target(goal)
    i = sim.add_sphere([0.2, 0.2, 0.2], 0.01)
    assert i == 2 and sim.obstacles.shape == (3, 4) and sim.obstacle_ids == [0, 1, 2]
    sim.move_obstacle(0, [0.3, 0.3, 0.3])
    sim.set_obstacle_radius(1, 0.02)
    sim.move_obstacle(1, [0.3, -0.3, 0.3])
    sim.remove_obstacle(2)
    with pytest.raises(KeyError, match=r"no obstacle has id 5 \(the world's ids: 0, 1\)"):
        sim.move_obstacle(5, [0, 0, 0])
    with pytest.raises(KeyError, match="no obstacle is named 'door'"):
        sim.move_obstacle("door", [0, 0, 0])
    with pytest.raises(TypeError, match="its id .int. or its name .str."):
        sim.move_obstacle(0.5, [0, 0, 0])
    box = tendril.Simulation(tendril.Scenario.from_yaml(
        "name: b\nrobot: paper-sim\nsim: {duration: 1}\ntarget: {position: [0.05, 0, 0.33]}\n"
        "obstacles:\n  - {box: {size: [0.02, 0.02, 0.02]}, pose: [0.1, 0, 0.3, 0, 0, 0]}\n"))
    with pytest.raises(ValueError, match="obstacle 0 is a box, which has no radius"):
        box.set_obstacle_radius(0, 0.02)
    sim.set_param("rho0", 0.03)
    assert sim.param("rho0") == 0.03 and sim.params["rho0"] == 0.03
    with pytest.raises(ValueError, match="'k' must be > 0"):
        sim.set_param("k", -1)
    with pytest.raises(KeyError, match="unknown planner parameter 'kk'"):
        sim.set_param("kk", 1)
    sim.step(4000)
    np.testing.assert_allclose(sim.target, goal)
    assert np.linalg.norm(sim.tip - goal) < 1e-3  # the obstacles are out of the way
    np.testing.assert_allclose(sim.obstacles[0, :3], [0.3, 0.3, 0.3] + 4.0 * np.array(
        [0.01, 0, 0]), atol=1e-9)
    assert sim.obstacles[1, 3] == 0.02


def test_obstacles_are_addressed_by_id_not_by_list_position():
    # Removing an earlier obstacle shifts the list, not the ids: the id still finds its obstacle.
    sim = tendril.Simulation(tendril.Scenario.load("a1-moving-obstacles"))
    sim.step(10)
    before = sim.obstacles.copy()
    sim.remove_obstacle(0)
    assert sim.obstacle_ids == [1]
    sim.move_obstacle(1, [0.3, 0.3, 0.3])
    np.testing.assert_allclose(sim.obstacles[0, :3], [0.3, 0.3, 0.3])
    assert sim.obstacles[0, 3] == before[1, 3]
    j = sim.add_sphere([0.2, 0.2, 0.2], 0.01)
    assert j == 2  # ids are never reused
    sim.set_obstacle_velocity(j, [0, 0, 0.01])
    sim.step(1000)
    np.testing.assert_allclose(sim.obstacles[1, :3], [0.2, 0.2, 0.21], atol=1e-9)


def test_scenario_fields_and_yaml_round_trip(tmp_path):
    sc = tendril.Scenario.load("a1-moving-obstacles")
    assert sc.name == "a1-moving-obstacles" and len(sc.obstacles) == 2
    assert sc.obstacles[0]["kind"] == "sphere"
    assert sc.obstacles[0]["radius"] > 0 and "size" not in sc.obstacles[0]
    sc.set_param("mu", 0.25)
    sc.duration = 1.5
    sc.add_sphere([0.1, 0, 0.3], 0.015, velocity=[0, 0.01, 0])
    path = tmp_path / "edited.yaml"
    path.write_text(sc.to_yaml())
    back = tendril.Scenario.load(str(path))
    assert back.param("mu") == 0.25 and back.duration == 1.5 and len(back.obstacles) == 3
    np.testing.assert_array_equal(back.obstacles[2]["velocity"], [0, 0.01, 0])
    np.testing.assert_array_equal(back.initial_q, sc.initial_q)
    params = tendril.PlannerParams()
    assert set(params.keys()) == set(sc.params.to_dict())
    with pytest.raises(ValueError, match="psp_mode"):
        params["psp_mode"] = "nearest"
    bad = tmp_path / "bad.yaml"
    bad.write_text(sc.to_yaml().replace("dt: 0.001", "dt: -1"))
    with pytest.raises(tendril.ConfigError, match=r"bad\.yaml:\d+: "):
        tendril.Scenario.load(str(bad))
    with pytest.raises(ValueError, match="initial_q: expected .*shape \\(15,\\)"):
        sc.initial_q = np.zeros(3)


def test_plan_step_equals_the_simulations_first_cycle():
    sc = tendril.Scenario.load("a1-moving-obstacles")
    robot = sc.robot
    q0 = sc.initial_q
    obstacles = np.array([list(o["center"]) + [o["radius"]] for o in sc.obstacles])
    out = tendril.plan_step(robot, sc.params, q0, tendril.fk(robot, q0), sc.target, obstacles,
                            memory=tendril.PlannerMemory())
    sim = tendril.Simulation(sc)
    sim.step(1)
    np.testing.assert_array_equal(out["qdot"], sim.planner_output["qdot"])
    assert out["w"] == sim.planner_output["w"]
    assert out["min_rho"] == sim.planner_output["min_rho"]
    with pytest.raises(ValueError, match=r"obstacles: expected .*shape \(k, 4\)"):
        tendril.plan_step(robot, sc.params, q0, q0[:3], q0[:3], np.zeros((2, 3)))
    with pytest.raises(ValueError, match="radius must be > 0"):
        tendril.plan_step(robot, sc.params, q0, q0[:3], q0[:3], np.zeros((1, 4)))


def test_plants_other_than_sim_are_refused():
    with pytest.raises(ValueError, match="only 'sim'"):
        tendril.Simulation(tendril.Scenario.load("a1-moving-obstacles"), plant="prototype")


def test_load_with_settings_as_the_command_lines_set():
    sc = tendril.Scenario.load("a1-moving-obstacles", set=["planner.sigma=0.004", "sim.duration=5"])
    assert sc.param("sigma") == 0.004 and sc.duration == 5
    with pytest.raises(tendril.ConfigError, match="--set"):
        tendril.Scenario.load("a1-moving-obstacles", set=["planner.sigma=-1"])
