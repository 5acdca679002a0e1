#include "sim/live/run.hpp"

#include <optional>

#include "sim/live/timeline_player.hpp"
#include "sim/live/world_rebind.hpp"

namespace shoal {

RunResult run_mission(const Mission& mission, const RunOptions& options) {
    Mission mi = mission;
    if (options.t_end) mi.time.end = *options.t_end;
    std::unique_ptr<Model> model = make_model(mi, options.threads);
    WorldState state = make_world(*model);
    MetricsAccumulator metrics(*model);
    TimelinePlayer timeline(mi.timeline);
    std::optional<TimeseriesCsv> csv;
    if (options.timeseries) {
        csv.emplace(*options.timeseries, CsvLayout::wide, default_selection(model->n));
        csv->begin(*model);
    }
    if (options.samples) options.samples->begin(*model);
    if (options.observer) options.observer->on_mission(MissionChange::start, mi, 1, state);
    const long report_every = std::max(1L, model->total_steps / 100);
    while (state.status == RunStatus::running) {
        // The live runner plays a timeline the same way (Runner::play_timeline): same bits.
        if (timeline.due(state.t)) {
            Mission running = model->mission;
            const std::size_t before = timeline.applied_count();
            if (timeline.advance(running, state.t)) {
                // The metrics compare the new model with the old one, which lives until then.
                std::unique_ptr<Model> next =
                    rebind_to_mission(*model, running, options.threads, state);
                metrics.rebind(*next);
                model = std::move(next);
                metrics.on_actions(timeline.applied(), before);
                if (csv) csv->rebind(*model);
                if (options.samples) options.samples->rebind(*model);
            }
            if (state.status != RunStatus::running) break;
        }
        step(*model, state);
        if (options.observer) options.observer->on_step(*model, state);
        if (state.sampled) {
            metrics.add(state.sample);
            if (csv) csv->add(state.sample);
            if (options.samples) options.samples->add(state.sample);
        }
        if (options.progress && state.step % report_every == 0) {
            options.progress(double(state.step) / double(model->total_steps));
        }
    }
    if (csv) csv->finish();
    if (options.samples) options.samples->finish();
    return RunResult{metrics.finish(state), state_hash(state), state.divergence};
}

}  // namespace shoal
