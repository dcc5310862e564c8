"""The Python client against a real `tendril serve` over loopback (docs/INTERFACE.md)."""

import math
import os
import time

import pytest
import zmq

from conftest import Server
from tendril_client import CommandError, TendrilClient, write_keypair


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


def test_states_carry_the_wire_format(server):
    with server.client() as c:
        s = c.next_state(timeout=3)
        assert s is not None
        for key in ("v", "seq", "t", "q", "tip", "target", "tip_error_m", "min_clearance_m",
                    "holding", "feedback"):
            assert key in s
        assert s["v"] == 1 and len(s["tip"]) == 3 and len(s["feedback"]) == 3
        s2 = c.next_state(timeout=1)
        assert s2["seq"] > s["seq"] and s2["t"] >= s["t"]


def test_set_target_moves_target_and_tip(server):
    with server.client() as c:
        start = c.next_state(timeout=3)
        goal = [start["tip"][0] + 0.01, start["tip"][1], start["tip"][2] - 0.005]
        r = c.set_target(goal)
        assert r["ok"] and r["seq"] > 0
        s = c.wait_applied(r["seq"])
        assert dist(s["target"], goal) < 1e-9
        # the arm follows: the tip error falls well below its first value
        first = s["tip_error_m"]
        assert first > 0.01
        closer = c.wait_for(lambda s: s["tip_error_m"] < 0.6 * first, timeout=8)
        assert closer is not None and dist(closer["target"], goal) < 1e-9


def test_twist_moves_then_watchdog_stops(server):
    with server.client() as c:
        assert c.wait_for(lambda s: s["t"] > 0.2, timeout=5) is not None  # the worker runs
        y0 = c.latest_state()["target"][1]
        for _ in range(20):  # 0.2 s at 2 cm/s along +y
            r = c.twist([0, 0.02, 0], ttl=0.1)
            time.sleep(0.01)
        moving = c.wait_applied(r["seq"])
        assert moving["target_mode"] == "gamepad" and moving["target"][1] > y0 + 1e-4
        time.sleep(0.3)
        a = c.latest_state()
        time.sleep(0.2)
        b = c.latest_state()
        assert a["target_mode"] == "static"
        assert dist(a["target"], b["target"]) < 1e-9  # stopped, not held
        assert not b["holding"]
        # the target did not run on for more than ttl + 50 ms after the last twist
        assert a["target"][1] - moving["target"][1] < 0.02 * 0.15 + 1e-3


def test_errors_are_answered_and_the_run_goes_on(server):
    with server.client() as c:
        c.next_state(timeout=3)
        time.sleep(0.1)
        before = c.latest_state()
        cases = [
            (b"{not json", "malformed"),
            (b"[1, 2]", "one JSON object"),
            (b'{"cmd": "set_target", "position": [0, 0, 0], "speed": 1}', "unknown key 'speed'"),
            (b'{"cmd": "fly"}', "unknown command 'fly'"),
            (b'{"cmd": "set_target", "position": [0, 1e999, 0]}', "finite"),
            (b'{"cmd": "set_target", "position": [0, 99, 0]}', "within"),
            (b'{"cmd": "set_params", "params": {"rho0": -1}}', "rho0"),
            (b'{"cmd": "set_params", "params": {"nope": 1}}', "unknown parameter 'nope'"),
            (b'{"cmd": "add_obstacle", "obstacle": {"mesh": "/etc/passwd"}}', "no files"),
            (b'{"cmd": "load_scenario", "name": "../../etc/x"}', "not a path"),
            (b'{"cmd": "move_obstacle", "index": 0, "center": [0, 0, 0]}', "'obstacle_id' or 'name'"),
            (b'{"cmd": "remove_obstacle", "index": 0}', "an index shifts"),
            (b'{"cmd": "move_obstacle", "obstacle_id": 99, "center": [0, 0, 0]}', "no obstacle"),
            (b"x" * (70 * 1024), "over the limit"),
        ]
        for text, expected in cases:
            r = c.request_raw(text, check=False)
            assert r["ok"] is False, text[:60]
            assert expected in r["error"], (text[:60], r["error"])
        time.sleep(0.1)
        after = c.latest_state()
        assert after["t"] > before["t"] and not after["holding"]
        assert c.request("ping")["ok"]


def test_obstacles_by_id_add_remove_and_get_world(server):
    with server.client() as c:
        s = c.next_state(timeout=3)
        world = c.get_world()
        assert len(world["obstacles"]) == 2
        first, second = s["obstacle_ids"]
        r = c.add_obstacle({"center": [0.2, 0.2, 0.2], "radius": 0.005})
        s = c.wait_applied(r["seq"])
        assert s["obstacles"] == 3
        added = s["obstacle_ids"][2]
        assert len({first, second, added}) == 3
        # delete the first obstacle: the others move up the list, their ids stay
        r = c.remove_obstacle(obstacle_id=first)
        s = c.wait_applied(r["seq"])
        assert s["obstacles"] == 2 and s["obstacle_ids"] == [second, added]
        w = c.get_world()
        assert [0.2, 0.2, 0.2] in [o["center"] for o in w["obstacles"] if "center" in o]
        with pytest.raises(CommandError):
            c.remove_obstacle(obstacle_id=first)  # gone
        # the obstacle that was second, moved by its id, is the one that moves (now first in
        # the list); the added one stays where it was
        r = c.move_obstacle(obstacle_id=second, center=[0.21, 0.2, 0.2])
        c.wait_applied(r["seq"])
        w = c.get_world()
        assert w["obstacles"][0]["center"] == [0.21, 0.2, 0.2]
        assert w["obstacles"][1]["center"] == [0.2, 0.2, 0.2]
        r = c.move_obstacle(name="sphere-%d" % added, velocity=[0, 0, 0.001])
        s = c.wait_applied(r["seq"])
        assert s["obstacle_ids"] == [second, added]
        w = c.get_world()
        assert w["obstacles"][1]["velocity"] == [0, 0, 0.001]
        assert w["obstacles"][0].get("velocity", [0, 0, 0]) != [0, 0, 0.001]
        err = c.request("remove_obstacle", check=False, obstacle_id=12345)
        assert not err["ok"] and "12345" in err["error"]
        with pytest.raises(ValueError):
            c.move_obstacle(center=[0, 0, 0])  # neither id nor name


def test_an_obstacle_moved_from_outside_is_avoided(server):
    with server.client() as c:
        s = c.next_state(timeout=3)
        tip = s["tip"]
        first, second = s["obstacle_ids"]
        c.remove_obstacle(obstacle_id=second)
        # 30 mm beside the tip (centre to backbone): its surface 20 mm from the tip's PSP,
        # within rho0 = 25 mm, so the field pushes the tip away along -y
        center = [tip[0], tip[1] + 0.03, tip[2]]
        r = c.move_obstacle(obstacle_id=first, center=center)
        c.wait_applied(r["seq"])
        pushes = []
        for s in c.states(timeout=1):
            pushes.append(s)
            if len(pushes) >= 150:
                break
        assert len(pushes) == 150
        assert all(p["min_clearance_m"] > 0 for p in pushes)
        assert pushes[-1]["nearest"]["obstacle_id"] == first
        assert "index" not in pushes[-1]["nearest"]
        # the tip moved away from the obstacle, and the feedback pointed away from it
        assert dist(pushes[-1]["tip"], center) > dist(tip, center) + 1e-4
        assert min(p["feedback"][1] for p in pushes) < -1e-3
        assert all(math.sqrt(sum(f * f for f in p["feedback"])) <= 1 + 1e-12 for p in pushes)


def test_two_clients_and_one_that_vanishes(server):
    a, b = server.client(), server.client()
    ghost = zmq.Context().socket(zmq.REQ)
    ghost.connect("tcp://127.0.0.1:%d" % (server.port + 1))
    ghost.send(b'{"cmd": "ping"}')
    ghost.close(linger=0)  # gone before its reply
    try:
        ra = a.set_target([0.03, 0.0119, 0.3587])
        rb = b.request("ping")
        assert ra["ok"] and rb["ok"]
        assert a.next_state(timeout=2) is not None and b.next_state(timeout=2) is not None
        assert b.wait_applied(ra["seq"]) is not None
    finally:
        a.close()
        b.close()


def test_hold_rearm_pause_step_and_events(server):
    with server.client(events=True) as c:
        c.next_state(timeout=3)
        c.hold()
        assert c.wait_for(lambda s: s["holding"], timeout=2)["hold"]["fault"] == "operator-hold"
        c.rearm()
        assert c.wait_for(lambda s: not s["holding"], timeout=2) is not None
        c.pause()
        s = c.wait_for(lambda s: s["paused"], timeout=2)
        r = c.step(5)
        s2 = c.wait_applied(r["seq"])
        time.sleep(0.1)
        s3 = c.latest_state()
        assert s3["cycle"] - s["cycle"] == 5
        events = []
        while True:
            e = c.next_event(timeout=0.5)
            if e is None:
                break
            events.append(e)
        names = [e["name"] for e in events]
        assert "pause" in names and "rearm" in names
        # the worker's events of commands from outside name their source (and so the recording)
        pause = [e for e in events if e["name"] == "pause"][0]
        assert pause["kind"] == "worker" and pause["detail"].endswith("[network]")


def test_sigint_shuts_down_cleanly():
    s = Server()
    with s.client() as c:
        assert c.next_state(timeout=3) is not None
    assert s.stop() == 0
    assert "stopped (held)" in s.stdout_tail


def test_curve_server_admits_only_allowlisted_clients(tmp_path):
    server_pub = write_keypair(str(tmp_path / "server.key"))
    client_pub = write_keypair(str(tmp_path / "client.key"))
    write_keypair(str(tmp_path / "stranger.key"))
    (tmp_path / "allow.txt").write_text("# lab master\n%s\n" % client_pub)
    s = Server("--allow-remote", "--server-key", str(tmp_path / "server.key"),
               "--client-keys", str(tmp_path / "allow.txt"))
    try:
        with s.client(curve_keys=str(tmp_path / "client.key"), server_key=server_pub) as c:
            assert c.request("ping")["ok"]
            assert c.next_state(timeout=3) is not None
        with s.client(curve_keys=str(tmp_path / "stranger.key"), server_key=server_pub,
                      timeout=0.5) as c:
            with pytest.raises(TimeoutError):
                c.request("ping")
    finally:
        assert s.stop() == 0


def test_remote_bind_without_keys_is_refused():
    import subprocess
    from conftest import tendril_binary
    p = subprocess.run([tendril_binary(), "serve", "--listen", "192.0.2.1:5560", "--quit-after", "1"],
                       capture_output=True, text=True, timeout=20)
    assert p.returncode == 2 and "allow-remote" in p.stderr
    p = subprocess.run([tendril_binary(), "serve", "--listen", "192.0.2.1:5560", "--allow-remote",
                        "--quit-after", "1"], capture_output=True, text=True, timeout=20)
    assert p.returncode == 2 and "refusing to start" in p.stderr
