// The OpenAPI 3.0 description of /api/v1, kept as data. tests/test_api.cpp checks that every
// route of Api::routes() appears here with its method, so the two cannot drift apart silently.
#include <cctype>
#include <stdexcept>

#include "sim/live/sample_series.hpp"
#include "sim/mission/mission_docs.hpp"
#include "web/api.hpp"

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
          "worst": {"type": "array", "items": {"type": "object", "properties": {"index": {"type": "integer"}, "name": {"type": "string"}, "formation_error": {"type": "number"}}}}
        }
      },
      "Vehicle": {
        "type": "object",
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
      "State": {
        "type": "object",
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
          "measured_rtf": {"type": "number"},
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
      "get": {"summary": "the web console's page: the console's frames, live, with mouse and keyboard input forwarded to it; links this document", "responses": {"200": {"description": "HTML", "content": {"text/html": {}}}}}
    },
    "/console": {
      "get": {"summary": "the same page as /", "responses": {"200": {"description": "HTML", "content": {"text/html": {}}}}}
    },
    "/api/v1/console": {
      "get": {
        "summary": "the web console's status: available (or why not), viewers, frames drawn and sent, fps, last render time, size",
        "responses": {"200": {"description": "status", "content": {"application/json": {}}}, "401": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/console/frame": {
      "get": {
        "summary": "long poll: the console's newest frame once it is newer than 'after', as JPEG; headers X-Frame-Seq, X-Input-Seq (the newest input event it reflects), X-Frame-Width, X-Frame-Height. The console is drawn only while some viewer asks.",
        "parameters": [
          {"name": "after", "in": "query", "required": false, "schema": {"type": "integer", "minimum": 0, "default": 0}, "description": "the X-Frame-Seq the client has"},
          {"name": "wait_ms", "in": "query", "required": false, "schema": {"type": "integer", "minimum": 0, "maximum": 5000, "default": 1000}},
          {"name": "viewer", "in": "query", "required": false, "schema": {"type": "string", "maxLength": 64}, "description": "an id per page, to count viewers"}
        ],
        "responses": {
          "200": {"description": "a frame", "content": {"image/jpeg": {}}},
          "204": {"description": "no newer frame within wait_ms (the picture did not change)"},
          "400": {"$ref": "#/components/responses/Error"},
          "401": {"$ref": "#/components/responses/Error"},
          "503": {"$ref": "#/components/responses/Error"}
        }
      }
    },
    "/api/v1/console/input": {
      "post": {
        "summary": "input for the console, applied in order between frames: mouse_move {x, y}, mouse_down/mouse_up {x, y, button 0 left 1 right 2 middle, ctrl, shift, alt, super}, wheel {dx, dy} in lines, key_down/key_up {key: DOM key name, modifiers}, text {text}, resize {width, height}, leave",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "required": ["events"], "properties": {"events": {"type": "array", "maxItems": 1000, "items": {"type": "object", "required": ["type"]}}}}}}},
        "responses": {"200": {"description": "queued; input_seq is the seq of the last event (compare X-Input-Seq)", "content": {"application/json": {}}}, "default": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/console/widgets": {
      "get": {
        "summary": "where the console's named widgets (mission.start, mission.pause, topology.a[i][j], offsets.o[i][k], tab.NAME, ...) were drawn in the newest frame, in frame pixels: {frame_seq, width, height, widgets: {name: {x, y, w, h}}}",
        "responses": {"200": {"description": "widget rectangles", "content": {"application/json": {}}}, "401": {"$ref": "#/components/responses/Error"}, "503": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/openapi.json": {
      "get": {"summary": "this document", "responses": {"200": {"description": "OpenAPI 3.0", "content": {"application/json": {}}}}}
    },
    "/api/v1/mission": {
      "get": {
        "summary": "the current mission; ETag and X-Revision carry its revision",
        "responses": {"200": {"description": "the mission", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Mission"}}}}}
      },
      "put": {
        "summary": "replace the mission and reset the world (paused)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Mission"}}}}
      },
      "patch": {
        "summary": "live edit: an RFC 7396 merge patch of the mission, applied between two steps (the world is kept)",
        "requestBody": {"required": true, "content": {
          "application/merge-patch+json": {"schema": {"$ref": "#/components/schemas/MergePatch"}},
          "application/json": {"schema": {"$ref": "#/components/schemas/MergePatch"}}}}
      }
    },
    "/api/v1/topology/links/{to}/{from}": {
      "parameters": [{"$ref": "#/components/parameters/To"}, {"$ref": "#/components/parameters/From"}],
      "put": {
        "summary": "add a link (or set its weight): follower {to} hears {from}",
        "requestBody": {"required": false, "content": {"application/json": {"schema": {"type": "object", "properties": {"weight": {"type": "number", "default": 1}}}}}}
      },
      "delete": {
        "summary": "remove a link (and its channel override); refused if a follower would be left unreachable"
      }
    },
    "/api/v1/followers/{name}/offset": {
      "put": {
        "summary": "set a follower's formation offset",
        "parameters": [{"name": "name", "in": "path", "required": true, "schema": {"type": "string"}}],
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"oneOf": [
          {"$ref": "#/components/schemas/Vec5"},
          {"type": "object", "properties": {"offset": {"$ref": "#/components/schemas/Vec5"}}, "required": ["offset"]}]}}}}
      }
    },
    "/api/v1/channel/delay": {
      "put": {
        "summary": "the delay model of every link without an override",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Delay"}}}}
      }
    },
    "/api/v1/channel/links/{to}/{from}": {
      "parameters": [{"$ref": "#/components/parameters/To"}, {"$ref": "#/components/parameters/From"}],
      "put": {
        "summary": "set one link's channel override (delay and/or loss probability)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "properties": {
          "delay": {"$ref": "#/components/schemas/Delay"}, "loss": {"type": "number", "minimum": 0, "maximum": 1}}}}}}
      },
      "delete": {
        "summary": "remove one link's channel override"
      }
    },
    "/api/v1/disturbance": {
      "put": {
        "summary": "replace the disturbance (frame, per-DOF segments, noise)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object"}}}}
      }
    },
    "/api/v1/gains": {
      "patch": {
        "summary": "merge patch restricted to fxtdo, fxtso, observers, controller, consensus, trigger",
        "requestBody": {"required": true, "content": {
          "application/merge-patch+json": {"schema": {"$ref": "#/components/schemas/MergePatch"}},
          "application/json": {"schema": {"$ref": "#/components/schemas/MergePatch"}}}}
      }
    },
    "/api/v1/state": {
      "get": {
        "summary": "the latest snapshot: time, status, the fleet summary, and the selected vehicles' true and estimated states, inputs and events",
        "parameters": [{"$ref": "#/components/parameters/Vehicles"}, {"$ref": "#/components/parameters/Fields"}],
        "responses": {"200": {"description": "the state", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/State"}}}}, "400": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/metrics": {
      "get": {
        "summary": "the run's report so far (as metrics.json of shoal run)",
        "responses": {"200": {"description": "the metrics", "content": {"application/json": {}}}}
      }
    },
    "/api/v1/bounds": {
      "get": {
        "summary": "Theorem 1-3 bounds T_d, T_e, T_s and the graph quantities of the current mission",
        "responses": {"200": {"description": "the bounds", "content": {"application/json": {}}}}
      }
    },
    "/api/v1/history": {
      "get": {
        "summary": "the recent samples of the plotted series",
        "parameters": [
          {"name": "series", "in": "query", "required": false, "schema": {"type": "string"}, "description": "written from sim/live/sample_series.hpp"},
          {"$ref": "#/components/parameters/Vehicles"},
          {"name": "since", "in": "query", "required": false, "schema": {"type": "number"}, "description": "only samples with t > since"}
        ],
        "responses": {
          "200": {"description": "{series, columns, rows}, or CSV with Accept: text/csv", "content": {
            "application/json": {"schema": {"type": "object", "properties": {
              "series": {"type": "array", "items": {"type": "string"}},
              "columns": {"type": "array", "items": {"type": "string"}},
              "rows": {"type": "array", "items": {"type": "array", "items": {"type": "number", "nullable": true}}}}}},
            "text/csv": {}}},
          "400": {"$ref": "#/components/responses/Error"}
        }
      }
    },
    "/api/v1/channel/stats": {
      "get": {
        "summary": "the acoustic modem's packets per directed link so far (channel.acoustic; docs/modelling.md): sent, delivered, lost to range, to collision, at random",
        "responses": {"200": {"description": "the statistics", "content": {"application/json": {"schema": {
          "type": "object", "required": ["acoustic", "total", "links", "t", "revision"],
          "properties": {
            "acoustic": {"type": "boolean", "description": "whether the modem model is on (else the lists are empty and the totals 0)"},
            "t": {"type": "number", "description": "simulated time of the figures, s"},
            "revision": {"type": "integer"},
            "total": {"$ref": "#/components/schemas/LinkStats"},
            "links": {"type": "array", "items": {"allOf": [{"$ref": "#/components/schemas/LinkStats"}, {"type": "object", "required": ["from", "to"], "properties": {
              "from": {"type": "string", "description": "the sending vehicle's name, or leader"},
              "to": {"type": "string", "description": "the receiving follower's name"}}}]}}}}}}}}
      }
    },
    "/api/v1/control": {
      "post": {
        "summary": "start, pause, step (count steps or samples), reset, or set the speed (rtf 0 = as fast as possible, else 0.1..1000)",
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "required": ["action"], "properties": {
          "action": {"type": "string", "enum": ["start", "pause", "step", "reset", "speed"]},
          "count": {"type": "integer", "minimum": 1},
          "unit": {"type": "string", "enum": ["step", "sample"]},
          "rtf": {"type": "number"}}}}}},
        "responses": {"200": {"description": "taken", "content": {"application/json": {}}}, "default": {"$ref": "#/components/responses/Error"}}
      }
    },
    "/api/v1/events": {
      "get": {
        "summary": "Server-Sent Events: 'state' (the /state document) at the chosen rate, 'trigger' {seq, t, follower, name} for every trigger event",
        "parameters": [
          {"name": "rate", "in": "query", "required": false, "schema": {"type": "number", "minimum": 0.1, "maximum": 100, "default": 10}},
          {"name": "after", "in": "query", "required": false, "schema": {"type": "integer"}, "description": "send trigger events with seq > after (Last-Event-ID does the same)"},
          {"$ref": "#/components/parameters/Vehicles"}, {"$ref": "#/components/parameters/Fields"}
        ],
        "responses": {"200": {"description": "an event stream", "content": {"text/event-stream": {}}}, "400": {"$ref": "#/components/responses/Error"}}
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
