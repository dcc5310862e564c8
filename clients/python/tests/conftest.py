"""Starts `tendril serve` on a kernel-picked loopback port for each test that asks for it."""

import os
import re
import subprocess
import sys
import tempfile

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))

from tendril_client import TendrilClient  # noqa: E402


def tendril_binary():
    path = os.environ.get("TENDRIL_BIN", os.path.join(REPO, "build", "release", "app", "tendril"))
    if not os.path.exists(path):
        # scripts/test.sh names the binary: missing then is a failure, not a skip
        if "TENDRIL_BIN" in os.environ:
            pytest.fail("TENDRIL_BIN=%s does not exist" % path)
        pytest.skip("no tendril binary at %s (build it, or set TENDRIL_BIN)" % path)
    return path


class Server:
    """A running `tendril serve`; stop() sends SIGINT and returns the exit code."""

    def __init__(self, *args, scenario="a1-moving-obstacles"):
        self.tmp = tempfile.mkdtemp(prefix="tendril-py-", dir=os.environ.get("TMPDIR"))
        self.proc = subprocess.Popen(
            [tendril_binary(), "serve", "--scenario", scenario, "--listen", "127.0.0.1:0",
             "--quit-after", "120"] + list(args),
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"state tcp://127\.0\.0\.1:(\d+) commands tcp://127\.0\.0\.1:(\d+)", line)
        if not m:
            self.proc.kill()
            err = self.proc.communicate(timeout=10)[1]
            raise RuntimeError("tendril serve did not announce its ports: %r %r" % (line, err))
        self.port = int(m.group(1))
        assert int(m.group(2)) == self.port + 1

    def client(self, **kw):
        return TendrilClient("127.0.0.1", self.port, **kw)

    def stop(self, timeout=10):
        if self.proc.poll() is None:
            self.proc.send_signal(2)
        try:
            out, _ = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise
        self.stdout_tail = out
        return self.proc.returncode


@pytest.fixture
def server():
    s = Server()
    yield s
    s.stop()
