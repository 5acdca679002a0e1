"""Server-Sent Events (GET /api/v1/events) as an iterator of Event."""

import json
from typing import Any, NamedTuple, Optional


class Event(NamedTuple):
    event: str            # "state" or "trigger"
    data: Any             # the decoded JSON data
    id: Optional[str]     # the trigger's seq ("id:" line), else None


class EventStream:
    """Iterates the events of an open response; closes it when closed or dropped."""

    def __init__(self, response):
        self._response = response

    def __iter__(self):
        return self

    def __next__(self):
        kind, data, ident = "message", [], None
        while True:
            line = self._response.readline()
            if not line:
                self.close()
                raise StopIteration
            line = line.decode("utf-8").rstrip("\r\n")
            if not line:
                if data:
                    return Event(kind, json.loads("\n".join(data)), ident)
                kind, ident = "message", None
                continue
            if line.startswith(":"):
                continue  # a comment (keep-alive)
            name, _, value = line.partition(":")
            value = value[1:] if value.startswith(" ") else value
            if name == "event":
                kind = value
            elif name == "data":
                data.append(value)
            elif name == "id":
                ident = value

    def close(self):
        if self._response is not None:
            self._response.close()
            self._response = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()


def parse_event_stream(response):
    return EventStream(response)
