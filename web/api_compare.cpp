// The run the plots compare with and the plots' data (docs/api.md, "Compare runs and export
// plots"): GET/PUT/DELETE /compare over the server's CompareSlot (sim/live/compare_slot.hpp),
// and GET /plots/{name}, a plot's CSV (sim/report/plot_table.hpp). Their OpenAPI paths are
// written here, beside the handlers, and joined to the document by openapi_document().
#include <cmath>

#include "sim/report/plot_table.hpp"
#include "web/handlers.hpp"
#include "web/selection.hpp"

namespace shoal {

namespace {

using nlohmann::json;

CompareSlot& slot_of(const ApiContext& ctx) {
    if (ctx.compare == nullptr)
        throw ApiError(503, "compare_unavailable", "this server compares with no run");
    return *ctx.compare;
}

json finite_or_null(double x) {
    return std::isfinite(x) ? json(x) : json(nullptr);
}

json compare_json(const RunOverlay* o) {
    if (o == nullptr)
        return {{"loaded", false},       {"name", nullptr},
                {"source", nullptr},     {"vehicles", json::array()},
                {"samples", 0},          {"t_begin", nullptr},
                {"t_end", nullptr},      {"series", json::array()},
                {"notes", json::array()}};
    json series = json::array();
    for (const auto& [name, columns] : o->series) series.push_back(name);
    return {{"loaded", true},
            {"name", o->name},
            {"source", o->source},
            {"vehicles", o->vehicles},
            {"samples", o->t.size()},
            {"t_begin", finite_or_null(o->t.front())},
            {"t_end", finite_or_null(o->t.back())},
            {"series", std::move(series)},
            {"notes", o->notes}};
}

int status_of(std::string_view code) {
    if (code == "not_found") return 404;
    if (code == "forbidden_path") return 403;
    return 422;
}

constexpr const char* kPaths = R"json({
  "/api/v1/compare": {
    "get": {"operationId": "get_compare",
      "summary": "the run the console's plots compare with (docs/console.md, Compare runs), or loaded false",
      "responses": {"200": {"description": "the compared run", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Compare"}}}},
                    "503": {"$ref": "#/components/responses/Error"}}},
    "put": {"operationId": "put_compare",
      "summary": "compare with a run of the missions folder: NAME.mcap (a recording) or NAME (a shoal run --out folder); all or nothing, a refusal keeps the run compared with before",
      "requestBody": {"required": true, "content": {"application/json": {"schema": {"type": "object", "required": ["run"], "additionalProperties": false,
        "properties": {"run": {"type": "string", "description": "a name in the missions folder, no path"}}}}}},
      "responses": {"200": {"description": "now compared with", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Compare"}}}},
                    "404": {"$ref": "#/components/responses/Error"},
                    "422": {"$ref": "#/components/responses/Error"},
                    "503": {"$ref": "#/components/responses/Error"}}},
    "delete": {"operationId": "delete_compare",
      "summary": "compare with no run",
      "responses": {"200": {"description": "compared with nothing", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Compare"}}}},
                    "503": {"$ref": "#/components/responses/Error"}}}
  },
  "/api/v1/plots/{name}": {
    "get": {"operationId": "get_plot",
      "summary": "a console plot's data as CSV: t, then its series' columns (NAME_SERIES_AXIS, leader_AXIS), values as GET /history gives them",
      "parameters": [{"name": "name", "in": "path", "required": true, "schema": {"type": "string"}},
                     {"$ref": "#/components/parameters/Vehicles"}],
      "responses": {"200": {"description": "the plot's CSV", "content": {"text/csv": {"schema": {"$ref": "#/components/schemas/Csv"}}}},
                    "400": {"$ref": "#/components/responses/Error"},
                    "404": {"$ref": "#/components/responses/Error"}}}
  }
})json";

constexpr const char* kCompareSchema = R"json({
  "type": "object", "additionalProperties": false,
  "required": ["loaded", "name", "source", "vehicles", "samples", "t_begin", "t_end", "series", "notes"],
  "properties": {
    "loaded": {"type": "boolean"},
    "name": {"type": "string", "nullable": true, "description": "the legend's name: the file or folder without .mcap"},
    "source": {"type": "string", "nullable": true, "description": "as it was named"},
    "vehicles": {"type": "array", "items": {"type": "string"}, "description": "its followers, matched with the run's by name"},
    "samples": {"type": "integer"},
    "t_begin": {"type": "number", "nullable": true}, "t_end": {"type": "number", "nullable": true},
    "series": {"type": "array", "items": {"type": "string"}, "description": "the history series it holds"},
    "notes": {"type": "array", "items": {"type": "string"}, "description": "what it lacks and why"}}
})json";

}  // namespace

void add_compare_openapi(json& doc) {
    const json paths = json::parse(kPaths);
    for (const auto& item : paths.items()) doc["paths"][item.key()] = item.value();
    json& plots = doc["paths"]["/api/v1/plots/{name}"]["get"]["parameters"][0];
    plots["description"] = "one of " + plot_names();
    doc["components"]["schemas"]["Compare"] = json::parse(kCompareSchema);
}

ApiResponse get_compare(const ApiContext& ctx, const ApiRequest&, const Params&) {
    return json_response(compare_json(slot_of(ctx).current().get()));
}

ApiResponse put_compare(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    CompareSlot& slot = slot_of(ctx);
    const json body = parse_body(req);
    require_object(body, "", "an object {\"run\": NAME}");
    only_keys(body, {"run"});
    const auto run = body.find("run");
    if (run == body.end() || !run->is_string())
        throw ApiError(422, "invalid_body", "must be the name of a run in the missions folder",
                       "run");
    try {
        return json_response(
            compare_json(slot.load(run->get<std::string>(), ctx.runner.snapshot()->names).get()));
    } catch (const OverlayRefused& e) {
        throw ApiError(status_of(e.code), e.code, e.what(), "run");
    }
}

ApiResponse delete_compare(const ApiContext& ctx, const ApiRequest&, const Params&) {
    CompareSlot& slot = slot_of(ctx);
    slot.clear();
    return json_response(compare_json(nullptr));
}

ApiResponse get_plot(const ApiContext& ctx, const ApiRequest& req, const Params& params) {
    const std::string& name = params.at("name");
    const PlotDefinition* plot = find_plot(name);
    if (plot == nullptr)
        throw ApiError(404, "unknown_plot", "no plot '" + name + "'; the plots: " + plot_names(),
                       "name");
    const std::optional<std::vector<int>> vehicles =
        vehicles_query(req, ctx.runner.snapshot()->names);
    ApiResponse r;
    r.content_type = "text/csv";
    r.body = plot_csv(ctx.runner, *plot, vehicles ? &*vehicles : nullptr);
    return r;
}

}  // namespace shoal
