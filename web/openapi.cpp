// The OpenAPI 3.0 description of /api/v1, kept as data. tests/test_api.cpp checks that every
// route of Api::routes() appears here with its method, so the two cannot drift apart silently.
#include <cctype>
#include <stdexcept>

#include "sim/live/sample_series.hpp"
#include "sim/mission/mission_docs.hpp"
#include "sim/report/metrics.hpp"
#include "web/api.hpp"
#include "web/limits.hpp"

namespace shoal {

namespace {

constexpr const char* kDocument = R"json(
{
  "openapi": "3.0.3",
  "info": {
    "title": "shoal",
    "version": "1",
    "description": "Live multi-AUV formation simulation: read the state, edit the mission between two steps, pace the run. On a server with a token, every /api/v1 route but this document needs 'Authorization: Bearer <token>' (the routes marked with the bearer security requirement). Hosts other than loopback, the listen address and --allow-host names are refused (403), and so are changes from another site's page. Every error is {\"error\": {\"code\", \"type\", \"message\", \"path\"}}. Responses carry the mission revision in X-Revision; edits accept If-Match with the revision the client saw. Reference: docs/api.md."
  },
  "servers": [{"url": "http://127.0.0.1:8080"}],
  "components": {
    "securitySchemes": {"bearer": {"type": "http", "scheme": "bearer"}},
    "parameters": {
      "IfMatch": {"name": "If-Match", "in": "header", "required": false, "schema": {"type": "string"},
                  "description": "the mission revision the edit is based on (7, \"7\" or W/\"7\"); 409 when the mission has moved on"},
      "Vehicles": {"name": "vehicles", "in": "query", "required": false, "schema": {"type": "string"},
                   "description": "followers: 1-based indexes, ranges such as 1-50 and names, comma-separated (at most 256 items), or all, or none; default all (for /events of a fleet over 20, none)"},
      "Fields": {"name": "fields", "in": "query", "required": false, "schema": {"type": "string"},
                 "description": "per-vehicle fields of the state, comma-separated: eta, v, p_hat, v_hat, d_hat, d_true, U, U_event, formation_error, events (default all)"},
      "To": {"name": "to", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 1},
             "description": "receiving follower, 1..n"},
      "From": {"name": "from", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 0},
               "description": "sending follower 1..n, or 0 for the leader"}
    },
    "schemas": {
      "Error": {
        "type": "object",
        "properties": {
          "error": {
            "type": "object",
            "properties": {
              "code": {"type": "integer", "description": "the HTTP status"},
              "type": {"type": "string", "description": "e.g. malformed_json, unknown_route, unknown_follower, method_not_allowed, stale_revision, payload_too_large, unsupported_media_type, invalid_mission, invalid_body, invalid_input, unauthorized, console_unavailable"},
              "message": {"type": "string"},
              "path": {"type": "string", "nullable": true, "description": "JSON path of the offending field (e.g. controller.kappa1), or the parameter or header"}
            },
            "required": ["code", "type", "message", "path"]
          }
        }
      },
      "Mission": {"type": "object", "description": "a mission document, as in missions/*.json (docs/missions.md)"},
      "MergePatch": {"type": "object", "description": "an RFC 7396 JSON merge patch of the mission document"},
      "Edit": {
        "type": "object",
        "required": ["revision", "message", "warnings"],
        "additionalProperties": false,
        "properties": {
          "revision": {"type": "integer", "description": "the mission revision after the edit"},
          "message": {"type": "string"},
          "warnings": {"type": "array", "items": {"type": "string"}, "description": "theorem conditions the mission breaks"}
        }
      },
      "Vec5": {"type": "array", "items": {"type": "number", "nullable": true}, "minItems": 5, "maxItems": 5,
               "description": "x y z theta psi"},
      "Delay": {
        "type": "object",
        "properties": {
          "model": {"type": "string", "enum": ["constant", "expression", "acoustic"]},
          "value": {"type": "number"},
          "expression": {"type": "string"},
          "sound_speed": {"type": "number"},
          "processing": {"type": "number"}
        }
      },
      "Summary": {"type": "object", "properties": {"min": {"type": "number", "nullable": true}, "median": {"type": "number", "nullable": true}, "p95": {"type": "number", "nullable": true}, "max": {"type": "number", "nullable": true}, "count": {"type": "integer"}}},
      "Fleet": {
        "type": "object",
        "description": "per-follower quantities summarised over the fleet (sim/report/fleet_summary.hpp)",
        "properties": {
          "followers": {"type": "integer"},
          "formation_error": {"$ref": "#/components/schemas/Summary"},
          "velocity_error": {"$ref": "#/components/schemas/Summary"},
          "leader_estimate_error": {"$ref": "#/components/schemas/Summary"},
          "disturbance_estimate_error": {"$ref": "#/components/schemas/Summary"},
          "events": {"$ref": "#/components/schemas/Summary"},
          "worst": {"type": "array", "items": {"type": "object", "required": ["index", "name", "formation_error"], "properties": {"index": {"type": "integer"}, "name": {"type": "string"}, "formation_error": {"type": "number", "nullable": true}}}}
        }
      },
      "Vehicle": {
        "type": "object",
        "required": ["index", "name"],
        "additionalProperties": false,
        "properties": {
          "index": {"type": "integer", "description": "1-based"},
          "name": {"type": "string"},
          "eta": {"$ref": "#/components/schemas/Vec5"},
          "v": {"$ref": "#/components/schemas/Vec5"},
          "p_hat": {"$ref": "#/components/schemas/Vec5"},
          "v_hat": {"$ref": "#/components/schemas/Vec5"},
          "d_hat": {"$ref": "#/components/schemas/Vec5"},
          "d_true": {"allOf": [{"$ref": "#/components/schemas/Vec5"}], "description": "the true lumped disturbance over the previous step: five nulls until two steps have been taken"},
          "U": {"$ref": "#/components/schemas/Vec5"},
          "U_event": {"$ref": "#/components/schemas/Vec5"},
          "formation_error": {"$ref": "#/components/schemas/Vec5"},
          "events": {"type": "integer"}
        }
      },
      "Html": {"type": "string", "description": "an HTML page"},
      "Jpeg": {"type": "string", "format": "binary", "description": "a JPEG image"},
      "Csv": {"type": "string", "description": "CSV with a header line"},
      "EventStream": {"type": "string", "description": "text/event-stream: 'event: state' with the State document as data, 'event: trigger' with a TriggerEvent, each trigger with 'id: seq'"},
      "TriggerEvent": {"type": "object", "required": ["seq", "t", "follower", "name"], "additionalProperties": false, "properties": {
        "seq": {"type": "integer"}, "t": {"type": "number"}, "follower": {"type": "integer", "description": "1-based"}, "name": {"type": "string"}}},
      "OpenApi": {"type": "object", "required": ["openapi", "info", "paths", "components"], "properties": {
        "openapi": {"type": "string"}, "info": {"type": "object"}, "paths": {"type": "object"}, "components": {"type": "object"}}},
      "ConsoleStatus": {
        "type": "object",
        "required": ["available", "reason"],
        "additionalProperties": false,
        "properties": {
          "available": {"type": "boolean"},
          "reason": {"type": "string", "nullable": true, "description": "why the console is not available, else null"},
          "viewers": {"type": "integer"}, "frames_drawn": {"type": "integer"}, "frames_sent": {"type": "integer"},
          "input_seq": {"type": "integer"}, "fps": {"type": "number", "nullable": true}, "render_ms": {"type": "number", "nullable": true},
          "width": {"type": "integer"}, "height": {"type": "integer"}, "errors": {"type": "integer"},
          "last_error": {"type": "string", "nullable": true}
        }
      },
      "InputAccepted": {"type": "object", "required": ["input_seq"], "additionalProperties": false, "properties": {"input_seq": {"type": "integer", "description": "the seq of the batch's last event (compare X-Input-Seq)"}}},
      "Rect": {"type": "object", "required": ["x", "y", "w", "h"], "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "w": {"type": "number"}, "h": {"type": "number"}}},
      "Widgets": {"type": "object", "required": ["frame_seq", "width", "height", "widgets"], "properties": {
        "frame_seq": {"type": "integer"}, "width": {"type": "integer"}, "height": {"type": "integer"},
        "widgets": {"type": "object", "additionalProperties": {"$ref": "#/components/schemas/Rect"}}}},
      "Control": {
        "type": "object",
        "required": ["action", "revision", "paused", "t", "step", "status"],
        "additionalProperties": false,
        "properties": {
          "action": {"type": "string", "enum": ["start", "pause", "step", "reset", "speed"]},
          "revision": {"type": "integer"}, "paused": {"type": "boolean"}, "t": {"type": "number"},
          "step": {"type": "integer"}, "status": {"type": "string", "enum": ["running", "finished", "diverged"]}
        }
      },
      "Bounds": {
        "type": "object",
        "required": ["n", "lambda2", "lambda_min", "leader_weight_min", "varpi", "T_d", "T_e", "T_s", "omega", "warnings", "revision"],
        "additionalProperties": false,
        "properties": {
          "n": {"type": "integer"}, "lambda2": {"type": "number", "nullable": true}, "lambda_min": {"type": "number", "nullable": true},
          "leader_weight_min": {"type": "number", "nullable": true},
          "varpi": {"type": "array", "items": {"type": "number", "nullable": true}, "minItems": 6, "maxItems": 6},
          "T_d": {"type": "number", "nullable": true, "description": "Theorem 1, s"}, "T_e": {"type": "number", "nullable": true, "description": "Theorem 2, s"},
          "T_s": {"type": "number", "nullable": true, "description": "Theorem 3, s"}, "omega": {"type": "number"},
          "warnings": {"type": "array", "items": {"type": "string"}}, "revision": {"type": "integer"}
        }
      },
      "MetricBounds": {"type": "object", "required": ["T_d", "T_e", "T_s", "lambda2", "lambda_min", "leader_weight_min", "n"], "additionalProperties": false, "properties": {
        "T_d": {"type": "number", "nullable": true}, "T_e": {"type": "number", "nullable": true}, "T_s": {"type": "number", "nullable": true},
        "lambda2": {"type": "number", "nullable": true}, "lambda_min": {"type": "number", "nullable": true}, "leader_weight_min": {"type": "number", "nullable": true}, "n": {"type": "integer"}}},
      "FollowerMetrics": {
        "type": "object",
        "required": ["name", "events", "samples", "saving_rate", "min_interval", "mean_interval", "rmse_e1_z", "rmse_formation", "settling", "settled", "steady"],
        "additionalProperties": false,
        "properties": {
          "name": {"type": "string"}, "events": {"type": "integer"}, "samples": {"type": "integer"},
          "saving_rate": {"type": "number", "nullable": true}, "min_interval": {"type": "number", "nullable": true, "description": "s; null with fewer than two events"},
          "mean_interval": {"type": "number", "nullable": true}, "rmse_e1_z": {"type": "number", "nullable": true},
          "rmse_formation": {"type": "array", "items": {"type": "number", "nullable": true}, "minItems": 3, "maxItems": 3},
          "settling": {"$ref": "#/components/schemas/Settling"}, "settled": {"$ref": "#/components/schemas/Settled"},
          "steady": {"$ref": "#/components/schemas/Steady"},
          "current_speed": {"type": "object", "required": ["mean", "max"], "description": "m/s: the water's speed at the follower over the run (null in still water)", "properties": {
            "mean": {"type": "number", "nullable": true}, "max": {"type": "number", "nullable": true}}}
        }
      },
      "Timeline": {"type": "object", "required": ["revision", "actions"], "additionalProperties": false, "properties": {
        "revision": {"type": "integer"},
        "actions": {"type": "array", "items": {"type": "object", "required": ["at", "action", "source", "index", "applied", "applied_t", "revision"], "properties": {
          "at": {"type": "number"}, "action": {"type": "string"}, "source": {"type": "string", "enum": ["plan", "edit"]},
          "index": {"type": "integer", "nullable": true}, "applied": {"type": "boolean"},
          "applied_t": {"type": "number", "nullable": true}, "revision": {"type": "integer", "nullable": true}}}}}},
      "ActionReport": {"type": "object", "required": ["index", "t", "action", "cut_off", "restored", "peak_error", "recovery", "recovered"], "additionalProperties": false, "properties": {
        "index": {"type": "integer"}, "t": {"type": "number"}, "action": {"type": "string"},
        "cut_off": {"type": "array", "items": {"type": "object", "required": ["follower", "seconds"], "properties": {"follower": {"type": "string"}, "seconds": {"type": "number"}}}},
        "restored": {"type": "array", "items": {"type": "string"}},
        "peak_error": {"type": "number", "nullable": true, "description": "m: the largest formation position error of a follower the leader reaches until the next action"},
        "recovery": {"type": "number", "nullable": true, "description": "s until every reached follower stayed within tolerance; null: not watched, or not by the end"},
        "recovered": {"type": "boolean", "nullable": true, "description": "null when the action brought no link back"}}},
      "Metrics": {
        "type": "object",
        "description": "the run's report so far, as metrics.json of shoal run (plus revision)",
        "required": ["mission", "status", "divergence", "t_end", "bounds", "settling", "settled", "steady", "warnings", "min_separation", "followers"],
        "additionalProperties": false,
        "properties": {
          "mission": {"type": "string"},
          "status": {"type": "string", "enum": ["running", "finished", "diverged"]},
          "divergence": {"type": "string", "nullable": true},
          "t_end": {"type": "number"},
          "bounds": {"$ref": "#/components/schemas/MetricBounds"},
          "settling": {"$ref": "#/components/schemas/Settling"},
          "settled": {"$ref": "#/components/schemas/Settled"},
          "steady": {"$ref": "#/components/schemas/Steady"},
          "warnings": {"type": "array", "items": {"type": "string"}},
          "min_separation": {"type": "object", "nullable": true, "required": ["distance", "pair", "vehicles", "time"], "properties": {
            "distance": {"type": "number"}, "pair": {"type": "array", "items": {"type": "string"}, "minItems": 2, "maxItems": 2},
            "vehicles": {"type": "array", "items": {"type": "integer"}, "minItems": 2, "maxItems": 2}, "time": {"type": "number"}}},
          "channel": {"nullable": true, "allOf": [{"$ref": "#/components/schemas/Channel"}], "description": "the acoustic modem's packets (null when channel.acoustic is off)"},
          "followers": {"type": "array", "items": {"$ref": "#/components/schemas/FollowerMetrics"}},
          "actions": {"type": "array", "items": {"$ref": "#/components/schemas/ActionReport"}, "description": "the timeline's actions as they took effect (docs/missions.md, Timeline)"},
          "revision": {"type": "integer"}
        }
      },
      "History": {"type": "object", "required": ["series", "columns", "vehicles", "shapes", "rows"], "additionalProperties": false, "properties": {
        "series": {"type": "array", "items": {"type": "string"}},
        "columns": {"type": "array", "items": {"type": "string"}, "description": "t, then each series' columns (AUV1_x, ...)"},
        "vehicles": {"type": "array", "items": {"type": "string"}, "description": "the selected followers' names, in the order of the columns"},
        "shapes": {"type": "object", "additionalProperties": {"type": "array", "items": {"type": "integer"}, "minItems": 1, "maxItems": 2},
                   "description": "each series' values in a row, in the order of series: [vehicles, width] for a per-follower series, [width] for the leader's"},
        "rows": {"type": "array", "items": {"type": "array", "items": {"type": "number", "nullable": true}}, "description": "[t, values...] laid out as columns"}}},
      "State": {
        "type": "object",
        "required": ["mission", "revision", "sequence", "t", "step", "samples", "status", "divergence", "paused", "rtf", "measured_rtf", "leader", "followers", "fleet", "vehicles"],
        "additionalProperties": false,
        "properties": {
          "mission": {"type": "string"},
          "revision": {"type": "integer"},
          "sequence": {"type": "integer"},
          "t": {"type": "number"},
          "step": {"type": "integer"},
          "samples": {"type": "integer"},
          "status": {"type": "string", "enum": ["running", "finished", "diverged"]},
          "divergence": {"type": "string", "nullable": true},
          "paused": {"type": "boolean"},
          "rtf": {"type": "number"},
          "measured_rtf": {"type": "number", "nullable": true},
          "leader": {"type": "object", "properties": {"p": {"$ref": "#/components/schemas/Vec5"}, "v": {"$ref": "#/components/schemas/Vec5"}}},
          "followers": {"type": "integer"},
          "fleet": {"$ref": "#/components/schemas/Fleet"},
          "vehicles": {"type": "array", "items": {"$ref": "#/components/schemas/Vehicle"}, "description": "the selected vehicles"}
        }
      }
    },
    "responses": {
      "Edit": {"description": "applied; the new revision", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Edit"}}}},
      "Error": {"description": "refused (400, 401, 404, 405, 409, 413, 415, 422, 503)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}}
    }
  },
  "paths": {
    "/": {
      "get": {"operationId": "get_page", "summary": "the web console's page: the console's frames, live, with mouse and keyboard input forwarded to it; links this document", "responses": {"200": {"description": "HTML", "content": {"text/html": {"schema": {"$ref": "#/components/schemas/Html"}}}}}}
    },
    "/console": {
      "get": {"operationId": "get_console_page", "summary": "the same page as /", "responses": {"200": {"description": "HTML", "content": {"text/html": {"schema": {"$ref": "#/components/schemas/Html"}}}}}}
    },
    "/api/v1/console": {
      "get": {"operationId": "get_console", 
        "summary": "the web console's status: available (or why not), viewers, frames drawn and sent, fps, last render time, size",
        "responses": {"200": {"description": "status", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ConsoleStatus"}}}}, "401": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/console/frame": {
      "get": {"operationId": "get_console_frame", 
        "summary": "long poll: the console's newest frame once it is newer than 'after', as JPEG; headers X-Frame-Seq, X-Input-Seq (the newest input event it reflects; every input is acknowledged), X-Frame-Time (the simulated time it shows), X-Frame-Width, X-Frame-Height. Only a current frame answers (drawn within 0.3 s); the console is drawn only while some viewer asks.",
        "parameters": [
          {"name": "after", "in": "query", "required": false, "schema": {"type": "integer", "minimum": 0, "default": 0}, "description": "the X-Frame-Seq the client has"},
          {"name": "wait_ms", "in": "query", "required": false, "schema": {"type": "integer", "minimum": 0, "maximum": 5000, "default": 1000}},
          {"name": "viewer", "in": "query", "required": false, "schema": {"type": "string", "maxLength": 64}, "description": "an id per page, to count viewers"}
        ],
        "responses": {
          "200": {"description": "a frame", "content": {"image/jpeg": {"schema": {"$ref": "#/components/schemas/Jpeg"}}}},
          "204": {"description": "no newer frame within wait_ms (the picture did not change)"},
          "400": {"$ref": "#/components/responses/Error"},
          "401": {"$ref": "#/components/responses/Error"},
          "503": {"$ref": "#/components/responses/Error"}
        }
      }
    },
    "/api/v1/console/input": {
      "post": {"operationId": "post_console_input", 
        "summary": "input for the console, applied in order between frames: mouse_move {x, y}, mouse_down/mouse_up {x, y, button 0 left 1 right 2 middle, ctrl, shift, alt, super}, wheel {dx, dy} in lines, key_down/key_up {key: DOM key name, modifiers; a key_down of ' ' types the space}, text {text}, resize {width, height}, leave. Coordinates are finite numbers, fractions and places off the canvas included; each event is applied within two frames of the one before it",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "required": ["events"], "properties": {"events": {"type": "array", "maxItems": 1000, "items": {"type": "object", "required": ["type"]}}}}}}},
        "responses": {"200": {"description": "queued; input_seq is the seq of the last event (compare X-Input-Seq)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/InputAccepted"}}}}, "default": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/console/widgets": {
      "get": {"operationId": "get_console_widgets", 
        "summary": "where the console's named widgets (mission.start, mission.pause, topology.a[i][j], offsets.o[i][k], tab.NAME, ...) were drawn in the newest frame, in frame pixels: {frame_seq, width, height, widgets: {name: {x, y, w, h}}}",
        "responses": {"200": {"description": "widget rectangles", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Widgets"}}}}, "401": {"$ref": "#/components/responses/Error"}, "503": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/openapi.json": {
      "get": {"operationId": "get_openapi", "summary": "this document", "responses": {"200": {"description": "OpenAPI 3.0", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/OpenApi"}}}}}}
    },
    "/api/v1/mission": {
      "get": {"operationId": "get_mission", 
        "summary": "the current mission; ETag and X-Revision carry its revision",
        "responses": {"200": {"description": "the mission", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Mission"}}}}}
      },
      "put": {"operationId": "put_mission", 
        "summary": "replace the mission and reset the world (paused)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Mission"}}}}
      },
      "patch": {"operationId": "patch_mission", 
        "summary": "live edit: an RFC 7396 merge patch of the mission, applied between two steps (the world is kept)",
        "requestBody": {"required": true, "content": {
          "application/merge-patch+json": {"schema": {"$ref": "#/components/schemas/MergePatch"}},
          "application/json": {"schema": {"$ref": "#/components/schemas/MergePatch"}}}}
      }
    },
    "/api/v1/mission/timeline": {
      "get": {"operationId": "get_timeline",
        "summary": "the scenario timeline: the planned actions and the live edits received, in the order they act, each with whether and when it took effect and the revision it made (docs/missions.md, Timeline)",
        "responses": {"200": {"description": "the timeline", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Timeline"}}}}}
      },
      "post": {"operationId": "post_timeline",
        "summary": "plan an action ({at, action, ...}, at no earlier than the run's time): a live edit of the mission's timeline, validated with the mission",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "required": ["at", "action"]}}}}
      }
    },
    "/api/v1/mission/timeline/{index}": {
      "parameters": [{"name": "index", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 0}}],
      "delete": {"operationId": "delete_timeline_action",
        "summary": "take back a planned action that has not taken effect (409 if it has)"
      }
    },
    "/api/v1/mission/session": {
      "get": {"operationId": "get_session",
        "summary": "the session so far as a mission: the mission it started from, with the planned actions and every live edit received in its timeline; running it reproduces the session bit for bit",
        "responses": {"200": {"description": "the session", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Mission"}}}}}
      }
    },
    "/api/v1/topology/links/{to}/{from}": {
      "parameters": [{"$ref": "#/components/parameters/To"}, {"$ref": "#/components/parameters/From"}],
      "put": {"operationId": "put_link", 
        "summary": "add a link (or set its weight): follower {to} hears {from}",
        "requestBody": {"required": false, "content": {"application/json": {"schema": {"type": "object", "properties": {"weight": {"type": "number", "default": 1}}}}}}
      },
      "delete": {"operationId": "delete_link", 
        "summary": "remove a link (and its channel override); refused if a follower would be left unreachable"
      }
    },
    "/api/v1/followers/{name}/offset": {
      "put": {"operationId": "put_offset", 
        "summary": "set a follower's formation offset",
        "parameters": [{"name": "name", "in": "path", "required": true, "schema": {"type": "string"}}],
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"oneOf": [
          {"$ref": "#/components/schemas/Vec5"},
          {"type": "object", "properties": {"offset": {"$ref": "#/components/schemas/Vec5"}}, "required": ["offset"]}]}}}}
      }
    },
    "/api/v1/channel/delay": {
      "put": {"operationId": "put_channel_delay", 
        "summary": "the delay model of every link without an override",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Delay"}}}}
      }
    },
    "/api/v1/channel/links/{to}/{from}": {
      "parameters": [{"$ref": "#/components/parameters/To"}, {"$ref": "#/components/parameters/From"}],
      "put": {"operationId": "put_channel_link", 
        "summary": "set one link's channel override (delay and/or loss probability)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "properties": {
          "delay": {"$ref": "#/components/schemas/Delay"}, "loss": {"type": "number", "minimum": 0, "maximum": 1}}}}}}
      },
      "delete": {"operationId": "delete_channel_link", 
        "summary": "remove one link's channel override"
      }
    },
    "/api/v1/disturbance": {
      "put": {"operationId": "put_disturbance", 
        "summary": "replace the disturbance (frame, per-DOF segments, noise)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object"}}}}
      }
    },
    "/api/v1/gains": {
      "patch": {"operationId": "patch_gains", 
        "summary": "merge patch restricted to fxtdo, fxtso, observers, controller, consensus, trigger",
        "requestBody": {"required": true, "content": {
          "application/merge-patch+json": {"schema": {"$ref": "#/components/schemas/MergePatch"}},
          "application/json": {"schema": {"$ref": "#/components/schemas/MergePatch"}}}}
      }
    },
    "/api/v1/state": {
      "get": {"operationId": "get_state", 
        "summary": "the latest snapshot: time, status, the fleet summary, and the selected vehicles' true and estimated states, inputs and events; with wait= or until=, a long poll that answers once the run has ended (or reached that time), or after timeout seconds",
        "parameters": [{"$ref": "#/components/parameters/Vehicles"}, {"$ref": "#/components/parameters/Fields"},
          {"name": "wait", "in": "query", "required": false, "schema": {"type": "string", "enum": ["finished", "diverged", "ended"]}, "description": "wait until the run has ended (any end answers; X-Wait says whether it is the one asked for)"},
          {"name": "until", "in": "query", "required": false, "schema": {"type": "number"}, "description": "wait until the simulated time reaches this many seconds (or the run ends)"},
          {"name": "timeout", "in": "query", "required": false, "schema": {"type": "number", "minimum": 0, "maximum": 60, "default": 30}, "description": "the longest wait, s"}],
        "responses": {
          "200": {"description": "the state; after a wait, X-Wait is met, ended (the run ended otherwise) or timeout", "headers": {"X-Wait": {"schema": {"type": "string", "enum": ["met", "ended", "timeout"]}}},
                  "content": {"application/json": {"schema": {"$ref": "#/components/schemas/State"}}}},
          "400": {"$ref": "#/components/responses/Error"},
          "503": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/metrics": {
      "get": {"operationId": "get_metrics", 
        "summary": "the run's report so far (as metrics.json of shoal run)",
        "responses": {"200": {"description": "the metrics", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Metrics"}}}}}
      }
    },
    "/api/v1/bounds": {
      "get": {"operationId": "get_bounds", 
        "summary": "Theorem 1-3 bounds T_d, T_e, T_s and the graph quantities of the current mission",
        "responses": {"200": {"description": "the bounds", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Bounds"}}}}}
      }
    },
    "/api/v1/history": {
      "get": {"operationId": "get_history", 
        "summary": "the recent samples of the plotted series",
        "parameters": [
          {"name": "series", "in": "query", "required": false, "schema": {"type": "string"}, "description": "written from sim/live/sample_series.hpp"},
          {"$ref": "#/components/parameters/Vehicles"},
          {"name": "since", "in": "query", "required": false, "schema": {"type": "number"}, "description": "only samples with t > since"}
        ],
        "responses": {
          "200": {"description": "{series, columns, rows}, or CSV with Accept: text/csv", "content": {
            "application/json": {"schema": {"$ref": "#/components/schemas/History"}},
            "text/csv": {"schema": {"$ref": "#/components/schemas/Csv"}}}},
          "400": {"$ref": "#/components/responses/Error"}
        }
      }
    },
    "/api/v1/channel/stats": {
      "get": {"operationId": "get_channel_stats",
        "summary": "the acoustic modem's packets per directed link so far (channel.acoustic; docs/modelling.md): sent, delivered, lost to range, to collision, at random",
        "responses": {"200": {"description": "the statistics", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ChannelStats"}}}}}
      }
    },
    "/api/v1/control": {
      "post": {"operationId": "post_control", 
        "summary": "start, pause, step (count steps or samples), reset, or set the speed (rtf 0 = as fast as possible, else 0.1..1000)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "required": ["action"], "properties": {
          "action": {"type": "string", "enum": ["start", "pause", "step", "reset", "speed"]},
          "count": {"type": "integer", "minimum": 1},
          "unit": {"type": "string", "enum": ["step", "sample"]},
          "rtf": {"type": "number"}}}}}},
        "responses": {"200": {"description": "taken", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Control"}}}}, "default": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/events": {
      "get": {"operationId": "get_events", 
        "summary": "Server-Sent Events: 'state' (the /state document) at the chosen rate, 'trigger' {seq, t, follower, name} for every trigger event",
        "parameters": [
          {"name": "rate", "in": "query", "required": false, "schema": {"type": "number", "minimum": 0.1, "maximum": 100, "default": 10}},
          {"name": "after", "in": "query", "required": false, "schema": {"type": "integer"}, "description": "send trigger events with seq > after (Last-Event-ID does the same)"},
          {"$ref": "#/components/parameters/Vehicles"}, {"$ref": "#/components/parameters/Fields"}
        ],
        "responses": {"200": {"description": "an event stream", "content": {"text/event-stream": {"schema": {"$ref": "#/components/schemas/EventStream"}}}}, "400": {"$ref": "#/components/responses/Error"}}
      }
    }
  }
}
)json";

// What the route table and the series table say, written into the document rather than beside it:
// each route's access, what every edit takes and answers, and the history's series.
nlohmann::json make_document() {
    nlohmann::json doc = nlohmann::json::parse(kDocument);
    doc["components"]["schemas"]["Mission"] = mission_schema();  // from the field declarations
    const nlohmann::json count = {{"type", "integer"}, {"minimum", 0}};
    doc["components"]["schemas"]["LinkStats"] = {
        {"type", "object"},
        {"required",
         {"sent", "delivered", "lost_range", "lost_collision", "lost_random", "delivery_ratio"}},
        {"properties",
         {{"sent", count},
          {"delivered", count},
          {"lost_range", count},
          {"lost_collision", count},
          {"lost_random", count},
          {"delivery_ratio",
           {{"type", "number"},
            {"minimum", 0},
            {"maximum", 1},
            {"nullable", true},
            {"description", "delivered / sent; null before anything was sent"}}}}}};
    // The modem's statistics as metrics.json's `channel` holds them; /channel/stats adds when.
    doc["components"]["schemas"]["Channel"] = nlohmann::json::parse(R"json({
      "type": "object", "required": ["acoustic", "total", "links"],
      "properties": {
        "acoustic": {"type": "boolean", "description": "whether the modem model is on (else the lists are empty and the totals 0)"},
        "total": {"$ref": "#/components/schemas/LinkStats"},
        "links": {"type": "array", "items": {"allOf": [{"$ref": "#/components/schemas/LinkStats"}, {"type": "object", "required": ["from", "to"], "properties": {
          "from": {"type": "string", "description": "the sending vehicle's name, or leader"},
          "to": {"type": "string", "description": "the receiving follower's name"}}}]}}}})json");
    doc["components"]["schemas"]["ChannelStats"] =
        nlohmann::json::parse(R"json({"type": "object", "allOf": [
      {"$ref": "#/components/schemas/Channel"},
      {"type": "object", "required": ["t", "revision"], "properties": {
        "t": {"type": "number", "description": "simulated time of the figures, s"},
        "revision": {"type": "integer"}}}]})json");
    // The metrics' per-quantity objects, keyed by sim/report/metrics.hpp's quantity names.
    nlohmann::json& schemas = doc["components"]["schemas"];
    const auto quantities = [&](const char* name, const nlohmann::json& value, const char* what) {
        nlohmann::json& q = schemas[name];
        q = {{"type", "object"}, {"description", what}, {"additionalProperties", false}};
        for (const char* k : kQuantityNames) {
            q["properties"][k] = value;
            q["required"].push_back(k);
        }
    };
    const nlohmann::json time = {{"type", "number"}, {"nullable", true}};
    quantities("Settling", time,
               "settling time of each quantity, s; null when it never settled within the window "
               "(settled false) or is undefined");
    quantities("Settled", {{"type", "boolean"}},
               "whether each quantity settled within the window (its settling time is a number)");
    quantities("Steady", time,
               "steady-state error of each quantity; null when the steady window was not reached");
    for (nlohmann::json& p : doc["paths"]["/api/v1/state"]["get"]["parameters"]) {
        if (p.value("name", "") == "timeout") {
            p["schema"]["maximum"] = limits::kMaxStateWait.count();
            p["schema"]["default"] = limits::kDefaultStateWait.count();
        }
    }
    for (const RouteInfo& r : Api::routes()) {
        std::string method = r.method;
        for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        // Looked up, never made: a route the document does not describe is an error here, and
        // ApiRoutes.EveryRouteIsInTheOpenApiDocument fails on it.
        const auto path = doc["paths"].find(r.pattern);
        if (path == doc["paths"].end() || !path->contains(method)) {
            throw std::logic_error("the OpenAPI document does not describe " + r.method + " " +
                                   r.pattern);
        }
        nlohmann::json& op = (*path)[method];
        if (r.access == Access::token) {
            op["security"] = nlohmann::json::array({{{"bearer", nlohmann::json::array()}}});
            op["responses"]["401"] = {{"$ref", "#/components/responses/Error"}};
        } else {
            op.erase("security");
        }
        op["responses"]["403"] = {{"$ref", "#/components/responses/Error"}};
        // An edit of the mission: If-Match, and the new revision or the refusal, for each.
        if (r.edits) {
            op["parameters"].push_back({{"$ref", "#/components/parameters/IfMatch"}});
            op["responses"]["200"] = {{"$ref", "#/components/responses/Edit"}};
            op["responses"]["default"] = {{"$ref", "#/components/responses/Error"}};
        }
    }
    std::string series;
    for (const SampleSeries& s : sample_series()) {
        if (!s.history) continue;
        series += series.empty() ? "" : ", ";
        series += s.name;
    }
    for (nlohmann::json& p : doc["paths"]["/api/v1/history"]["get"]["parameters"]) {
        if (p.value("name", "") == "series") {
            p["description"] = "comma-separated series names (all when absent): " + series;
        }
    }
    return doc;
}

}  // namespace

nlohmann::json openapi_document() {
    static const nlohmann::json document = make_document();
    return document;
}

}  // namespace shoal
