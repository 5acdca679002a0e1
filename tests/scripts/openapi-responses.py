#!/usr/bin/python3
"""Live answers against the OpenAPI document's response schemas (python3-jsonschema).

Starts a private `shoal serve` (shoal_client.Server), calls every operation of
/api/v1/openapi.json at least once, successes and refusals alike, and validates each JSON
answer against the schema the document gives for that operation and status (OpenAPI 3.0's
schemas are JSON Schema draft 4's, exclusiveMinimum a boolean; `nullable` is read as the null
type). Also checks that every operation was called, so an operation added without a call here
fails. Usage: openapi-responses.py path/to/shoal"""
import copy
import sys

import jsonschema

import shoal_client
from shoal_client import errors

shoal = sys.argv[1]
ROOT = sys.argv[2] if len(sys.argv) > 2 else "."
failures = []
exercised = set()


def json_schema(node):
    """OpenAPI 3.0 schema objects as JSON Schema: nullable: true adds the null type."""
    if isinstance(node, list):
        return [json_schema(x) for x in node]
    if not isinstance(node, dict):
        return node
    out = {k: json_schema(v) for k, v in node.items() if k != "nullable"}
    if node.get("nullable") is True:
        if "type" in out:
            out["type"] = [out["type"], "null"]
        else:
            out = {"anyOf": [out, {"type": "null"}]}
    return out


with shoal_client.Server(f"{ROOT}/missions/paper.json", shoal=shoal) as client:
    document = client.get_openapi()
    converted = json_schema(copy.deepcopy(document))
    resolver = jsonschema.RefResolver.from_schema(converted)
    operations = {}
    for path, item in document["paths"].items():
        for method, op in item.items():
            if method != "parameters":
                operations[op["operationId"]] = (method, path, op)

    def schema_for(operation, status):
        method, path, op = operations[operation]
        responses = converted["paths"][path][method]["responses"]
        response = responses.get(str(status)) or responses.get("default")
        if response is None:
            return None
        if "$ref" in response:
            response = resolver.resolve(response["$ref"])[1]
        return response.get("content", {}).get("application/json", {}).get("schema")

    def check(operation, status, body, what=""):
        exercised.add(operation)
        schema = schema_for(operation, status)
        where = f"{operation} {status} {what}".strip()
        if schema is None:
            failures.append(f"{where}: the document gives no JSON schema for this answer")
            return
        validator = jsonschema.Draft4Validator(schema, resolver=resolver)
        problems = sorted(validator.iter_errors(body), key=lambda e: list(e.path))
        for e in problems[:5]:
            failures.append(f"{where}: {'/'.join(map(str, e.path)) or '(top)'}: {e.message}")
        print(f"  {where}: {'ok' if not problems else f'{len(problems)} problems'}")

    def call(operation, fn, *args, **kwargs):
        """A success, validated against the operation's 200 schema."""
        try:
            body = fn(*args, **kwargs)
        except errors.ShoalError as e:
            failures.append(f"{operation}: refused: {e}")
            return None
        check(operation, 200, body)
        return body

    def refusal(operation, expected, fn, *args, **kwargs):
        """A refusal of type `expected`, its error body validated against the document."""
        try:
            fn(*args, **kwargs)
        except errors.ShoalError as e:
            if e.type != expected:
                failures.append(f"{operation}: wanted {expected}, got {e.type}: {e}")
            body = {"error": {"code": e.code, "type": e.type, "message": e.message,
                              "path": e.path}}
            check(operation, e.code, body, f"({e.type})")
            return
        failures.append(f"{operation}: wanted the refusal {expected}, it was accepted")

    # Pages and documents that are not JSON: their media types have a schema, checked by
    # ApiRoutes.EveryResponseHasAComponentSchema; here they must answer.
    for op, fn in (("get_page", client.get_page), ("get_console_page", client.get_console_page)):
        exercised.add(op)
        if "<html" not in fn().lower():
            failures.append(f"{op}: not a page")
    check("get_openapi", 200, document)

    call("get_console", client.get_console)
    refusal("get_console_frame", "console_unavailable", client.get_console_frame)
    refusal("post_console_input", "console_unavailable", client.post_console_input,
            [{"type": "leave"}])
    refusal("get_console_widgets", "console_unavailable", client.get_console_widgets)

    mission = call("get_mission", client.get_mission)
    call("patch_mission", client.patch_mission, {"controller": {"kappa1": 0.2}})
    refusal("patch_mission", "invalid_mission", client.patch_mission,
            {"controller": {"kappa2": -1}})
    refusal("patch_mission", "stale_revision", client.patch_mission,
            {"controller": {"kappa1": 0.3}}, if_match=1)
    call("patch_gains", client.patch_gains, {"trigger": {"kappa4": 0.05}})
    call("put_link", client.put_link, 3, 0)
    call("delete_link", client.delete_link, 3, 0)
    refusal("put_link", "unknown_follower", client.put_link, 99, 0)
    call("put_offset", client.put_offset, "AUV1", [0, 30, 0, 0, 0])
    call("put_channel_delay", client.put_channel_delay, {"model": "constant", "value": 0.3})
    call("put_channel_link", client.put_channel_link, 1, 0, delay={"model": "constant",
                                                                   "value": 0.8}, loss=0.05)
    call("delete_channel_link", client.delete_channel_link, 1, 0)
    call("put_disturbance", client.put_disturbance, mission["disturbance"])
    call("put_mission", client.put_mission, mission)
    call("post_timeline", client.post_timeline,
         {"at": 500, "action": "link_down", "to": 2, "from": 0})
    call("get_timeline", client.get_timeline)
    call("delete_timeline_action", client.delete_timeline_action, 0)
    refusal("delete_timeline_action", "not_found", client.delete_timeline_action, 7)
    call("get_session", client.get_session)

    call("get_state", client.get_state)
    call("get_state", client.get_state, vehicles="1-2", fields="eta,events")
    refusal("get_state", "bad_query", client.get_state, wait="soon")
    call("get_bounds", client.get_bounds)
    call("get_channel_stats", client.get_channel_stats)
    call("post_control", client.speed, 0)
    call("post_control", client.step, count=3, unit="sample")
    refusal("post_control", "invalid_body", client.post_control, "fly")
    call("get_history", client.get_history, series=["formation_error", "leader"])
    refusal("get_history", "unknown_series", client.get_history, series=["nothing"])
    call("post_control", client.start)
    # The long poll: the run reaches t = 20 s, then a metrics report with settling times.
    call("get_state", client.get_state, vehicles="none", until=20, timeout=30)
    if client.headers.get("X-Wait") != "met":
        failures.append(f"get_state?until=20: X-Wait {client.headers.get('X-Wait')}")
    events = client.get_events(rate=20, vehicles="1")
    seen = set()
    for event in events:
        exercised.add("get_events")
        schema = {"state": "State", "trigger": "TriggerEvent"}[event.event]
        problems = list(jsonschema.Draft4Validator(
            converted["components"]["schemas"][schema], resolver=resolver).iter_errors(event.data))
        for e in problems[:5]:
            failures.append(f"get_events {event.event}: {'/'.join(map(str, e.path))}: {e.message}")
        seen.add(event.event)
        if seen == {"state", "trigger"}:
            break
    events.close()
    print(f"  get_events: {sorted(seen)} validated")
    metrics = call("get_metrics", client.get_metrics)
    if metrics and any(isinstance(v, str) for v in metrics["settling"].values()):
        failures.append(f"get_metrics: a settling time is a string: {metrics['settling']}")

missing = sorted(set(operations) - exercised)
if missing:
    failures.append("operations this check never called: " + ", ".join(missing))
for f in failures:
    print("FAIL", f)
print(f"openapi-responses: {len(exercised)} operations, "
      f"{'ok' if not failures else f'{len(failures)} failures'}")
sys.exit(1 if failures else 0)
