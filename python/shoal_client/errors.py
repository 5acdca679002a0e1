"""Typed errors: one class per refusal kind of the API's error body
(docs/api.md, "Errors": {"error": {"code", "type", "message", "path"}})."""


class ShoalError(Exception):
    """A refusal from a shoal server, or a failure to reach one.

    `code` is the HTTP status (0 when none came), `type` the API's name for the failure,
    `path` the offending field, parameter or header (or None)."""

    type = None

    def __init__(self, message, code=0, type=None, path=None, headers=None):
        super().__init__(message if path is None else f"{message} (at {path})")
        self.message = message
        self.code = code
        if type is not None:
            self.type = type
        self.path = path
        self.headers = dict(headers or {})


class ConnectionFailed(ShoalError):
    """The server could not be reached, or the connection broke."""


class MalformedJson(ShoalError):
    type = "malformed_json"


class BadQuery(ShoalError):
    type = "bad_query"


class UnknownSeries(BadQuery):
    type = "unknown_series"


class BadHeader(ShoalError):
    type = "bad_header"


class Unauthorized(ShoalError):
    type = "unauthorized"


class Forbidden(ShoalError):
    """forbidden_host or forbidden_origin (docs/security.md)."""
    type = "forbidden_host"


class UnknownRoute(ShoalError):
    type = "unknown_route"


class UnknownFollower(ShoalError):
    type = "unknown_follower"


class UnknownLink(ShoalError):
    type = "unknown_link"


class UnknownOverride(ShoalError):
    type = "unknown_override"


class MethodNotAllowed(ShoalError):
    type = "method_not_allowed"


class StaleRevision(ShoalError):
    """409: the mission moved on since the revision given in If-Match."""
    type = "stale_revision"


class Conflict(ShoalError):
    """409: the command cannot be taken in the run's state (a step after the end)."""
    type = "conflict"


class ReadOnly(ShoalError):
    """409: the server plays a recording back; it takes no edits."""
    type = "read_only"


class PayloadTooLarge(ShoalError):
    type = "payload_too_large"


class UriTooLong(ShoalError):
    type = "uri_too_long"


class HeadersTooLarge(ShoalError):
    type = "headers_too_large"


class RequestTimeout(ShoalError):
    type = "request_timeout"


class TooManyConnections(ShoalError):
    type = "too_many_connections"


class UnsupportedMediaType(ShoalError):
    type = "unsupported_media_type"


class InvalidMission(ShoalError):
    """422: the mission (or the edit) breaks a rule; `path` names the field."""
    type = "invalid_mission"


class InvalidBody(ShoalError):
    """422: a control or resource body that cannot be taken; `path` names the field."""
    type = "invalid_body"


class InvalidInput(ShoalError):
    type = "invalid_input"


class TooManyStreams(ShoalError):
    """503: every slot for event streams and long polls is taken (Retry-After)."""
    type = "too_many_streams"


class TooManyLongPolls(TooManyStreams):
    type = "too_many_long_polls"


class ConsoleUnavailable(ShoalError):
    type = "console_unavailable"


class RunnerBusy(ShoalError):
    type = "runner_busy"


class RunnerStopped(ShoalError):
    type = "runner_stopped"


class OutOfMemory(ShoalError):
    type = "out_of_memory"


class Internal(ShoalError):
    type = "internal"


class WaitTimeout(ShoalError, TimeoutError):
    """client.wait() gave up before the run reached what it waited for."""
    type = "wait_timeout"


class RunEnded(ShoalError):
    """client.wait() saw the run end otherwise than it waited for (diverged, not finished)."""
    type = "run_ended"


def _by_type():
    table = {}
    for cls in list(globals().values()):
        if isinstance(cls, type) and issubclass(cls, ShoalError) and cls.type:
            table[cls.type] = cls
    table["forbidden_origin"] = Forbidden
    return table


ERROR_TYPES = _by_type()


def error_from_body(code, body, headers=None):
    """The typed error of an API error body (any JSON, or none)."""
    err = body.get("error") if isinstance(body, dict) else None
    if not isinstance(err, dict):
        return ShoalError(f"HTTP {code}", code=code, headers=headers)
    kind = err.get("type") or ""
    cls = ERROR_TYPES.get(kind, ShoalError)
    return cls(err.get("message", f"HTTP {code}"), code=err.get("code", code), type=kind,
               path=err.get("path"), headers=headers)
