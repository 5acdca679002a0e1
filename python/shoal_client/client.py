"""A client of shoal's HTTP API (docs/api.md), standard library only.

One method per operation of GET /api/v1/openapi.json, named by its operationId
(tests/scripts/python-client-coverage.py fails when one is missing), and the conveniences a
script wants: `wait`, `edit`, `update`, `events`, `history`."""

import contextlib
import copy
import json
import time
import urllib.error
import urllib.parse
import urllib.request

from . import errors
from .events import parse_event_stream
from .merge_patch import apply_merge_patch, merge_patch_between

# The server's longest GET /state?wait= (web/limits.hpp kMaxStateWait); wait() asks in such
# slices until its own timeout.
_LONGEST_SERVER_WAIT = 60.0


class Client:
    """A shoal server at `url` (http://HOST:PORT, with or without /api/v1).

    Every method returns the decoded JSON answer and raises a subclass of ShoalError for a
    refusal. `revision` is the mission revision of the last answer (its X-Revision)."""

    def __init__(self, url="http://127.0.0.1:8080", token=None, timeout=30.0):
        url = url.rstrip("/")
        if url.endswith("/api/v1"):
            url = url[: -len("/api/v1")]
        self.url = url
        self.token = token
        self.timeout = timeout
        self.revision = None
        self.headers = {}

    # ---- transport ----------------------------------------------------------------------

    def _request(self, method, path, body=None, query=None, headers=None, content_type=None,
                 timeout=None, raw=False, stream=False):
        url = self.url + path
        if query:
            query = {k: v for k, v in query.items() if v is not None}
            if query:
                url += "?" + urllib.parse.urlencode(query, safe=",")
        data = None
        sent = {"Accept": "application/json"}
        if self.token:
            sent["Authorization"] = "Bearer " + self.token
        if body is not None:
            data = body if isinstance(body, bytes) else json.dumps(body).encode()
            sent["Content-Type"] = content_type or "application/json"
        sent.update(headers or {})
        req = urllib.request.Request(url, data=data, method=method, headers=sent)
        try:
            response = urllib.request.urlopen(req, timeout=timeout or self.timeout)
        except urllib.error.HTTPError as e:
            text = e.read()
            try:
                parsed = json.loads(text) if text else None
            except ValueError:
                parsed = None
            raise errors.error_from_body(e.code, parsed, dict(e.headers)) from None
        except (urllib.error.URLError, OSError) as e:
            raise errors.ConnectionFailed(f"{method} {url}: {e}") from None
        self.headers = dict(response.headers)
        if "X-Revision" in response.headers:
            self.revision = int(response.headers["X-Revision"])
        if stream:
            return response
        with response:
            payload = response.read()
        if response.status == 204:
            return None
        if raw:
            return payload
        return json.loads(payload) if payload else None

    @staticmethod
    def _if_match(revision):
        return None if revision is None else {"If-Match": f'"{revision}"'}

    # ---- pages and the document ---------------------------------------------------------

    def get_page(self):
        """GET /: the web console's page (HTML)."""
        return self._request("GET", "/", raw=True).decode()

    def get_console_page(self):
        """GET /console: the same page."""
        return self._request("GET", "/console", raw=True).decode()

    def get_openapi(self):
        """GET /api/v1/openapi.json: the OpenAPI 3.0 document."""
        return self._request("GET", "/api/v1/openapi.json")

    # ---- the web console -----------------------------------------------------------------

    def get_console(self):
        return self._request("GET", "/api/v1/console")

    def get_console_frame(self, after=0, wait_ms=None, viewer=None):
        """The newest frame newer than `after` as (jpeg bytes, headers), or None (204)."""
        payload = self._request("GET", "/api/v1/console/frame",
                                query={"after": after, "wait_ms": wait_ms, "viewer": viewer},
                                raw=True, timeout=max(self.timeout, 10))
        return None if payload is None else (payload, dict(self.headers))

    def post_console_input(self, events):
        return self._request("POST", "/api/v1/console/input", body={"events": list(events)})

    def get_console_widgets(self):
        return self._request("GET", "/api/v1/console/widgets")

    # ---- the mission and its live edits ----------------------------------------------------

    def get_mission(self):
        """The mission document; `revision` is its revision."""
        return self._request("GET", "/api/v1/mission")

    def put_mission(self, mission, if_match=None):
        """Replaces the mission and resets the world (paused)."""
        return self._request("PUT", "/api/v1/mission", body=mission,
                             headers=self._if_match(if_match))

    def patch_mission(self, patch, if_match=None):
        """A live edit: an RFC 7396 merge patch of the mission."""
        return self._request("PATCH", "/api/v1/mission", body=patch,
                             content_type="application/merge-patch+json",
                             headers=self._if_match(if_match))

    def put_link(self, to, frm, weight=None, if_match=None):
        """Follower `to` (1..n) hears `frm` (1..n, or 0 for the leader)."""
        return self._request("PUT", f"/api/v1/topology/links/{int(to)}/{int(frm)}",
                             body=None if weight is None else {"weight": weight},
                             headers=self._if_match(if_match))

    def delete_link(self, to, frm, if_match=None):
        return self._request("DELETE", f"/api/v1/topology/links/{int(to)}/{int(frm)}",
                             headers=self._if_match(if_match))

    def put_offset(self, name, offset, if_match=None):
        return self._request("PUT", f"/api/v1/followers/{urllib.parse.quote(name, safe='')}/offset",
                             body=list(offset), headers=self._if_match(if_match))

    def put_channel_delay(self, delay, if_match=None):
        return self._request("PUT", "/api/v1/channel/delay", body=delay,
                             headers=self._if_match(if_match))

    def put_channel_link(self, to, frm, delay=None, loss=None, if_match=None):
        body = {k: v for k, v in (("delay", delay), ("loss", loss)) if v is not None}
        return self._request("PUT", f"/api/v1/channel/links/{int(to)}/{int(frm)}", body=body,
                             headers=self._if_match(if_match))

    def delete_channel_link(self, to, frm, if_match=None):
        return self._request("DELETE", f"/api/v1/channel/links/{int(to)}/{int(frm)}",
                             headers=self._if_match(if_match))

    def put_disturbance(self, disturbance, if_match=None):
        return self._request("PUT", "/api/v1/disturbance", body=disturbance,
                             headers=self._if_match(if_match))

    def get_timeline(self):
        """The scenario timeline: planned actions and the live edits received, each with
        whether and when it took effect and the revision it made."""
        return self._request("GET", "/api/v1/mission/timeline")

    def post_timeline(self, action, if_match=None):
        """Plans an action ({"at": s, "action": name, ...}) no earlier than the run's time."""
        return self._request("POST", "/api/v1/mission/timeline", body=action,
                             headers=self._if_match(if_match))

    def delete_timeline_action(self, index, if_match=None):
        """Takes back planned action `index` (409 once it has taken effect)."""
        return self._request("DELETE", f"/api/v1/mission/timeline/{int(index)}",
                             headers=self._if_match(if_match))

    def get_session(self):
        """The session so far as a mission: running it reproduces the session bit for bit."""
        return self._request("GET", "/api/v1/mission/session")

    def patch_gains(self, patch, if_match=None):
        return self._request("PATCH", "/api/v1/gains", body=patch,
                             content_type="application/merge-patch+json",
                             headers=self._if_match(if_match))

    @contextlib.contextmanager
    def edit(self, attempts=10):
        """A read-modify-write of the mission:

            with client.edit() as mission:
                mission["controller"]["kappa1"] = 0.2

        On leaving the block, the change (the merge patch from the mission read to the one
        left) is sent with If-Match; when another edit came in between (409 stale_revision),
        the mission is read again and the same change re-applied on top of it, up to
        `attempts` times. The answer is in `client.last_edit`, its tries in
        `client.last_edit_attempts`. A change computed from values read (kappa1 *= 2) is
        re-applied as the value it computed: use update(fn) to compute it again each try."""
        original = self.get_mission()
        revision = self.revision
        mission = copy.deepcopy(original)
        yield mission
        patch = merge_patch_between(original, mission)
        self.last_edit_attempts = 0
        if not patch:
            self.last_edit = None
            return
        for attempt in range(1, attempts + 1):
            self.last_edit_attempts = attempt
            try:
                self.last_edit = self.patch_mission(patch, if_match=revision)
                return
            except errors.StaleRevision:
                if attempt == attempts:
                    raise
                current = self.get_mission()
                revision = self.revision
                # Re-applied on top of the newer mission: the same change, not the old mission.
                patch = merge_patch_between(current, apply_merge_patch(current, patch))
                if not patch:
                    self.last_edit = {"revision": revision, "message": "already so",
                                      "warnings": []}
                    return

    def update(self, change, attempts=10):
        """Calls change(mission) on the current mission (it edits the dict in place) and sends
        the result with If-Match, calling it again on a newer mission after each 409."""
        for attempt in range(1, attempts + 1):
            mission = self.get_mission()
            revision = self.revision
            edited = copy.deepcopy(mission)
            change(edited)
            patch = merge_patch_between(mission, edited)
            if not patch:
                return None
            try:
                self.last_edit_attempts = attempt
                return self.patch_mission(patch, if_match=revision)
            except errors.StaleRevision:
                if attempt == attempts:
                    raise

    # ---- the run ------------------------------------------------------------------------

    def get_state(self, vehicles=None, fields=None, wait=None, until=None, timeout=None):
        """The latest snapshot; with `wait` (finished, diverged, ended) or `until` (a time),
        a long poll of at most `timeout` s (60 at most; the server's X-Wait says how it
        ended: met, ended, timeout)."""
        query = {"vehicles": _selection(vehicles), "fields": _names(fields), "wait": wait,
                 "until": until, "timeout": timeout}
        longest = (timeout if timeout is not None else 30.0) if (wait or until is not None) else 0
        return self._request("GET", "/api/v1/state", query=query,
                             timeout=max(self.timeout, longest + 10))

    def get_metrics(self):
        return self._request("GET", "/api/v1/metrics")

    def get_channel_stats(self):
        return self._request("GET", "/api/v1/channel/stats")

    def get_bounds(self):
        return self._request("GET", "/api/v1/bounds")

    def get_history(self, series=None, since=None, vehicles=None, csv=False):
        """{series, columns, vehicles, shapes, rows}, or the CSV text with csv=True."""
        query = {"series": _names(series), "since": since, "vehicles": _selection(vehicles)}
        if csv:
            return self._request("GET", "/api/v1/history", query=query, raw=True,
                                 headers={"Accept": "text/csv"}).decode()
        return self._request("GET", "/api/v1/history", query=query)

    def history(self, series=None, since=None, vehicles=None):
        """The history as numpy arrays (shoal_client.history.History): h.t, and h[name]
        shaped [sample, follower, component] (or [sample, component] for the leader)."""
        from .history import History
        return History(self.get_history(series=series, since=since, vehicles=vehicles))

    def post_control(self, action, **fields):
        return self._request("POST", "/api/v1/control", body={"action": action, **fields})

    def start(self):
        return self.post_control("start")

    def pause(self):
        return self.post_control("pause")

    def reset(self):
        return self.post_control("reset")

    def step(self, count=1, unit="step"):
        return self.post_control("step", count=count, unit=unit)

    def speed(self, rtf):
        return self.post_control("speed", rtf=rtf)

    def wait(self, status="finished", timeout=None, until=None):
        """Waits, by long polls of GET /state, until the run's status is `status` (finished,
        diverged or ended) or, with `until`, its simulated time reaches that many seconds; the
        state then. Raises WaitTimeout after `timeout` s (None: forever) and RunEnded when the
        run ended otherwise (diverged while finished was asked for)."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            left = _LONGEST_SERVER_WAIT if deadline is None else deadline - time.monotonic()
            slice_s = max(0.0, min(_LONGEST_SERVER_WAIT, left))
            if until is not None:
                state = self.get_state(vehicles="none", until=until, timeout=slice_s)
            else:
                state = self.get_state(vehicles="none", wait=status, timeout=slice_s)
            outcome = self.headers.get("X-Wait")
            if outcome == "met":
                return state
            if outcome == "ended":
                raise errors.RunEnded(
                    f"the run {state['status']} at t = {state['t']} s"
                    + (f": {state['divergence']}" if state.get("divergence") else ""),
                    type="run_ended")
            if deadline is not None and time.monotonic() >= deadline:
                raise errors.WaitTimeout(
                    f"the run was still {state['status']} at t = {state['t']} s after {timeout} s",
                    type="wait_timeout")

    def get_events(self, rate=None, vehicles=None, fields=None, after=None):
        """The event stream, as an iterator of Event(event, data, id): 'state' events carry
        the /state document, 'trigger' events {seq, t, follower, name}. Close it (or leave
        the loop and drop it) to end the stream."""
        query = {"rate": rate, "vehicles": _selection(vehicles), "fields": _names(fields),
                 "after": after}
        response = self._request("GET", "/api/v1/events", query=query,
                                 headers={"Accept": "text/event-stream"}, stream=True)
        return parse_event_stream(response)

    events = get_events


def _names(value):
    if value is None or isinstance(value, str):
        return value
    return ",".join(value)


def _selection(value):
    """A vehicles selection (docs/api.md): a string as the API takes it, or a list of
    indexes (1-based) and names."""
    if value is None or isinstance(value, str):
        return value
    return ",".join(str(v) for v in value)
