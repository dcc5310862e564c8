"""A client for Tendril's network interface (docs/INTERFACE.md), on python3-zmq only.

    from tendril_client import TendrilClient
    with TendrilClient("127.0.0.1", 5560) as arm:
        arm.set_target([0.0, 0.0, 0.25])
        for state in arm.states(timeout=1.0):
            print(state["tip"], state["min_clearance_m"])

States arrive on PORT (PUB, topics `state` and `event`), commands go to PORT + 1 (REQ; every
request gets one reply {ok, seq, error}). A request that is not ok raises CommandError, unless
the call passes check=False.
"""

import json
import time

import zmq

__all__ = ["TendrilClient", "CommandError", "write_keypair"]


class CommandError(RuntimeError):
    """The server answered a request with ok = false; `reply` holds its whole answer."""

    def __init__(self, reply):
        super().__init__(reply.get("error", "error"))
        self.reply = reply


def write_keypair(path):
    """Writes a new CurveZMQ key pair to `path` (the format `tendril serve --server-key` and
    TendrilClient(curve_keys=...) read) and returns its public key (Z85 text)."""
    public, secret = zmq.curve_keypair()
    with open(path, "w") as f:
        f.write('public-key = "%s"\nsecret-key = "%s"\n' % (public.decode(), secret.decode()))
    return public.decode()


def _read_keypair(path):
    keys = {}
    with open(path) as f:
        for line in f:
            name, _, value = line.partition("=")
            if value:
                keys[name.strip()] = value.strip().strip('"').encode()
    return keys.get("public-key"), keys.get("secret-key")


class TendrilClient:
    """One connection to `tendril serve` or `tendril gui --listen`.

    host, port: the server's address; port carries the states, port + 1 the commands.
    timeout: seconds to wait for a reply before TimeoutError (the request socket is then
    renewed, so the client keeps working when a server comes back).
    events: also subscribe to the `event` topic (see next_event()).
    curve_keys, server_key: for a server started with --allow-remote: this client's key pair
    file and the server's public key (Z85); the client's public key must be in the server's
    allowlist.
    """

    def __init__(self, host="127.0.0.1", port=5560, timeout=2.0, events=False,
                 curve_keys=None, server_key=None):
        self.host, self.port, self.timeout = host, port, timeout
        self._ctx = zmq.Context()
        self._curve = None
        if curve_keys is not None:
            public, secret = _read_keypair(curve_keys)
            key = server_key.encode() if isinstance(server_key, str) else server_key
            self._curve = (public, secret, key)
        self._sub = self._ctx.socket(zmq.SUB)
        self._secure(self._sub)
        self._sub.setsockopt(zmq.LINGER, 0)
        self._sub.setsockopt(zmq.RCVHWM, 100)
        self._sub.setsockopt(zmq.SUBSCRIBE, b"state")
        if events:
            self._sub.setsockopt(zmq.SUBSCRIBE, b"event")
        self._sub.connect("tcp://%s:%d" % (host, port))
        self._events = []
        self._req = None
        self._new_request_socket()

    def _secure(self, sock):
        if self._curve:
            public, secret, server = self._curve
            sock.curve_publickey, sock.curve_secretkey, sock.curve_serverkey = public, secret, server

    def _new_request_socket(self):
        if self._req is not None:
            self._req.close(linger=0)
        self._req = self._ctx.socket(zmq.REQ)
        self._secure(self._req)
        self._req.setsockopt(zmq.LINGER, 0)
        self._req.connect("tcp://%s:%d" % (self.host, self.port + 1))

    def close(self):
        self._sub.close(linger=0)
        self._req.close(linger=0)
        self._ctx.term()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- requests ---------------------------------------------------------------------------

    def request(self, cmd, check=True, **keys):
        """Sends {"cmd": cmd, **keys} and returns the reply (a dict)."""
        return self.request_raw(json.dumps(dict(cmd=cmd, **keys)), check=check)

    def request_raw(self, text, check=True):
        """Sends `text` as it is (bytes or str) and returns the parsed reply."""
        self._req.send(text.encode() if isinstance(text, str) else text)
        if not self._req.poll(int(self.timeout * 1000)):
            self._new_request_socket()
            raise TimeoutError("no reply from %s:%d within %.1f s" %
                               (self.host, self.port + 1, self.timeout))
        reply = json.loads(self._req.recv())
        if check and not reply.get("ok"):
            raise CommandError(reply)
        return reply

    def set_target(self, position):
        """Holds the target at `position` (world frame, m)."""
        return self.request("set_target", position=list(position))

    def twist(self, linear, ttl=0.1):
        """Moves the target at `linear` (m/s) for `ttl` seconds unless renewed (the watchdog)."""
        return self.request("twist", linear=list(linear), ttl=ttl)

    @staticmethod
    def _obstacle_keys(obstacle_id, name):
        """The keys that name one obstacle: its stable id or its name (never its place in the
        list, which shifts when an earlier obstacle is removed; docs/INTERFACE.md)."""
        if (obstacle_id is None) == (name is None):
            raise ValueError("give the obstacle's obstacle_id or name (one of them)")
        return {"obstacle_id": obstacle_id} if obstacle_id is not None else {"name": name}

    def move_obstacle(self, obstacle_id=None, name=None, center=None, velocity=None):
        """Moves an obstacle (by its stable id or its name) to `center` (m; held there without a
        velocity) and/or gives it `velocity` (m/s)."""
        keys = self._obstacle_keys(obstacle_id, name)
        if center is not None:
            keys["center"] = list(center)
        if velocity is not None:
            keys["velocity"] = list(velocity)
        return self.request("move_obstacle", **keys)

    def add_obstacle(self, obstacle):
        """Adds an obstacle given with scenario keys, e.g. {"center": [x, y, z], "radius": r}."""
        return self.request("add_obstacle", obstacle=obstacle)

    def remove_obstacle(self, obstacle_id=None, name=None):
        """Removes an obstacle (by its stable id or its name)."""
        return self.request("remove_obstacle", **self._obstacle_keys(obstacle_id, name))

    def hold(self):
        return self.request("hold")

    def rearm(self):
        return self.request("rearm")

    def pause(self):
        return self.request("pause")

    def resume(self):
        return self.request("resume")

    def step(self, n=1):
        return self.request("step", n=n)

    def set_params(self, **params):
        """Planner parameters by the names of docs/CONVENTIONS.md (k=5.0, rho0=0.03, ...)."""
        return self.request("set_params", params=params)

    def load_scenario(self, name):
        return self.request("load_scenario", name=name)

    def get_world(self):
        """The live world as scenario JSON (the keys of a scenario file)."""
        return self.request("get_world")["world"]

    def get_state(self):
        return self.request("get_state")["state"]

    # -- publications -----------------------------------------------------------------------

    def _receive(self, timeout):
        if not self._sub.poll(int(timeout * 1000)):
            return None
        topic, body = self._sub.recv_multipart()
        return topic.decode(), json.loads(body)

    def _next(self, topic, timeout):
        """The next message on `topic` within `timeout` seconds, or None; events that arrive
        while waiting for a state are kept for next_event()."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            got = self._receive(left)
            if got is None:
                return None
            if got[0] == topic:
                return got[1]
            if got[0] == "event":
                self._events.append(got[1])

    def next_state(self, timeout=1.0):
        """The next state in order (a dict), or None after `timeout` seconds; the socket keeps
        about 0.4 s of them (see latest_state()). Events that arrive in between are kept for
        next_event()."""
        return self._next("state", timeout)

    def latest_state(self, timeout=1.0):
        """The newest state: the queued ones are skipped (their events kept); waits up to
        `timeout` seconds when none is queued. None when nothing came."""
        newest = None
        while True:
            got = self._receive(0)
            if got is None:
                break
            if got[0] == "state":
                newest = got[1]
            else:
                self._events.append(got[1])
        return newest if newest is not None else self.next_state(timeout)

    def next_event(self, timeout=1.0):
        """The next event (a dict; needs events=True), or None after `timeout` seconds."""
        if self._events:
            return self._events.pop(0)
        return self._next("event", timeout)

    def states(self, timeout=1.0):
        """Iterates over states as they arrive; ends when none comes for `timeout` seconds."""
        while True:
            s = self.next_state(timeout)
            if s is None:
                return
            yield s

    def wait_for(self, predicate, timeout=5.0):
        """The first state for which predicate(state) is true, or None after `timeout` s."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            s = self.next_state(min(1.0, max(0.0, deadline - time.monotonic())))
            if s is not None and predicate(s):
                return s
        return None

    def wait_applied(self, seq, timeout=2.0):
        """The first state that reflects the command with reply number `seq`."""
        return self.wait_for(lambda s: s["applied_command"] >= seq, timeout)
