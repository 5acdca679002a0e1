"""A private shoal server: started on a free port for one script, stopped and cleaned up after.

    with shoal_client.Server("missions/paper.json") as client:
        client.start(); client.wait()

    result = shoal_client.run("missions/paper.json", t_end=100)
    result.metrics["settling"], result.history["formation_error"].shape
"""

import json
import os
import shutil
import signal
import subprocess
import tempfile
from typing import Any, NamedTuple, Optional

from . import errors
from .client import Client


def find_shoal(shoal=None):
    """The shoal binary: `shoal`, else $SHOAL, else `shoal` on PATH."""
    found = shoal or os.environ.get("SHOAL") or shutil.which("shoal")
    if not found:
        raise errors.ShoalError("no shoal binary: pass shoal=PATH or set SHOAL")
    return found


class Server:
    """`shoal serve MISSION --port 0` (a free port) with no console and no autosave, paused,
    as fast as possible (rtf 0) unless told otherwise. `mission` is a file or a mission dict
    (written to a temporary folder, removed with the server). A context manager: leaving it
    stops the server (SIGTERM, then SIGKILL after 10 s)."""

    def __init__(self, mission, shoal=None, rtf=0, history=None, extra=(), token=None):
        self._dir = tempfile.mkdtemp(prefix="shoal-client-")
        if isinstance(mission, dict):
            path = os.path.join(self._dir, "mission.json")
            with open(path, "w") as f:
                json.dump(mission, f)
            mission = path
        args = [find_shoal(shoal), "serve", os.fspath(mission), "--port", "0", "--paused",
                "--console", "none", "--autosave", "off", "--rtf", str(rtf)]
        if history is not None:
            args += ["--history", str(history)]
        env = dict(os.environ, SHOAL_STATE_DIR=os.path.join(self._dir, "state"))
        env.pop("SHOAL_TOKEN", None)  # this server's token is `token`, or none
        if token:
            args += ["--token-file", self._token_file(token)]
        args += list(extra)
        self._stderr = open(os.path.join(self._dir, "stderr"), "w+")
        self.process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=self._stderr,
                                        text=True, env=env)
        line = self.process.stdout.readline()
        if not line.startswith("listening on "):
            self.process.wait(timeout=10)
            self._stderr.seek(0)
            message = self._stderr.read().strip()
            code = self.process.returncode
            self.close()
            raise errors.ShoalError(f"shoal serve exited {code}: {message or line.strip()}",
                                    type="server_failed")
        self.url = line.split()[-1]
        self.client = Client(self.url, token=token)

    def _token_file(self, token):
        path = os.path.join(self._dir, "token")
        with open(os.open(path, os.O_WRONLY | os.O_CREAT, 0o600), "w") as f:
            f.write(token + "\n")
        return path

    def close(self):
        """Stops the server and removes its folder; the exit code (0 for a clean stop)."""
        code = None
        if self.process is not None and self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                code = self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                code = self.process.wait()
        elif self.process is not None:
            code = self.process.returncode
        if self.process is not None and self.process.stdout:
            self.process.stdout.close()
        self.process = None
        if self._stderr is not None:
            self._stderr.close()
            self._stderr = None
        shutil.rmtree(self._dir, ignore_errors=True)
        return code

    def __enter__(self):
        return self.client

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "process", None) is not None:
            self.close()


class RunResult(NamedTuple):
    state: dict        # the last /state (fleet summary and every vehicle up to 20, else none)
    metrics: dict      # /metrics: metrics.json of the run
    history: Any       # shoal_client.history.History of the kept samples
    mission: dict      # the mission as run
    exit_code: Optional[int]


def run(mission, t_end=None, shoal=None, series=None, vehicles=None, history=None,
        timeout=None):
    """Runs `mission` (a file or a dict) on a private server to its end (or `t_end` s,
    set by a live edit of time.end before the start) and returns its state, metrics and
    history (`series` and `vehicles` select it; `history` is --history, the samples kept)."""
    server = Server(mission, shoal=shoal, history=history)
    try:
        client = server.client
        if t_end is not None:
            client.patch_mission({"time": {"end": float(t_end)}})
        client.start()
        state = client.wait(status="ended", timeout=timeout)
        many = state["followers"] > 20
        state = client.get_state(vehicles="none" if many else None)
        result = RunResult(state=state, metrics=client.get_metrics(),
                           history=client.history(series=series, vehicles=vehicles),
                           mission=client.get_mission(), exit_code=None)
    finally:
        code = server.close()
    return result._replace(exit_code=code)
