#include "ui/console.hpp"

#include <imgui.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"
#include "sim/report/plot_table.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/theme.hpp"
#include "ui/timeline_bar.hpp"
#include "ui/unwind.hpp"

namespace shoal {

namespace {

constexpr std::size_t kMaxMessages = 20;

// Tiled, fixed windows; no background, the frame's clear colour is theirs (ui/theme.cpp).
constexpr ImGuiWindowFlags kWindowFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
    ImGuiWindowFlags_NoBackground;

}  // namespace

// ---- the sink panels write to -----------------------------------------------------------------

// Forwards to the console's sink and keeps the console's picture of the mission ahead of the
// runner: an edit shows at once (no flicker back to the old value while the runner applies
// it), and carries the revision it builds on, so an edit made elsewhere meanwhile is refused
// (409) rather than silently overwritten.
class Console::Sink final : public Commands {
  public:
    explicit Sink(Console& console) : c_(console) {}

    void submit(Command command) override {
        if (auto* edit = std::get_if<command::EditMission>(&command)) {
            if (!edit->if_revision) edit->if_revision = c_.expected_revision_;
            ++c_.expected_revision_;
            c_.adopt(edit->mission);
        } else if (auto* replace = std::get_if<command::ReplaceMission>(&command)) {
            ++c_.expected_revision_;
            c_.adopt(replace->mission);
            c_.history_reset_ = true;
        } else if (std::holds_alternative<command::Reset>(command)) {
            c_.history_reset_ = true;
        }
        c_.commands_.submit(std::move(command));
    }

    Mission load_mission(const std::string& file) override {
        return c_.commands_.load_mission(file);
    }

    void save_mission(const Mission& mission, const std::string& path) override {
        c_.commands_.save_mission(mission, path);
    }

    std::vector<Outcome> take_outcomes() override { return c_.commands_.take_outcomes(); }

    void refused(const std::string& what, const std::string& reason) override {
        c_.state_.messages.push_back({what + " refused: " + reason, false});
    }

    void compare_with(const std::string& run) override {
        CompareSlot* slot = c_.options_.compare;
        if (slot == nullptr) return refused("compare", "this console compares with no run");
        try {
            const auto o = slot->load(run, c_.runner_.snapshot()->names);
            c_.state_.messages.push_back(
                {"compare: " + o->name + ", " + std::to_string(o->t.size()) + " samples", true});
            for (const auto& note : o->notes) c_.state_.messages.push_back({"compare: " + note});
        } catch (const OverlayRefused& e) {
            refused("compare", e.what());
        }
        c_.state_.compare = slot->current();
    }

    void clear_compare() override {
        if (c_.options_.compare == nullptr) return;
        c_.options_.compare->clear();
        c_.state_.compare = nullptr;
        c_.state_.messages.push_back({"compare: none"});
    }

    void export_plot(const std::string& plot, const std::string& file) override {
        const PlotDefinition* p = find_plot(plot);
        if (p == nullptr) return refused("save " + file, "no plot '" + plot + "'");
        c_.commands_.save_table(file, plot_csv(c_.runner_, *p));
    }

    void save_table(const std::string& file, const std::string& text) override {
        c_.commands_.save_table(file, text);
    }

  private:
    Console& c_;
};

// ---- console ----------------------------------------------------------------------------------

Console::Console(RunSource& runner, Commands& commands, ConsoleOptions options)
    : runner_(runner),
      commands_(commands),
      options_(std::move(options)),
      sink_(std::make_unique<Sink>(*this)) {
    state_.mission_path = options_.mission_path;
    state_.replay = options_.timeline != nullptr;
    state_.revision = runner_.revision();
    expected_revision_ = state_.revision;
    adopt(runner_.mission());
    panels_[static_cast<int>(PanelId::mission)] = make_mission_panel();
    panels_[static_cast<int>(PanelId::formation)] = make_formation_panel();
    panels_[static_cast<int>(PanelId::topology)] = make_topology_panel();
    panels_[static_cast<int>(PanelId::offsets)] = make_offsets_panel();
    panels_[static_cast<int>(PanelId::delays)] = make_delays_panel();
    panels_[static_cast<int>(PanelId::disturbances)] = make_disturbances_panel();
    panels_[static_cast<int>(PanelId::gains)] = make_gains_panel();
    panels_[static_cast<int>(PanelId::plots)] = make_plots_panel();
    panels_[static_cast<int>(PanelId::metrics)] = make_metrics_panel();
    panels_[static_cast<int>(PanelId::view3d)] = make_view3d_panel();
}

Console::~Console() = default;

void Console::adopt(const Mission& mission) {
    state_.mission = mission;
    ++state_.mission_serial;
    state_.bounds_from_run =
        mission.vehicles.followers.size() > static_cast<std::size_t>(kConsoleBoundsFollowers);
    state_.bounds = state_.bounds_from_run ? Bounds{} : calc_mission_bounds(mission);
    state_.warnings = theorem_warnings(mission);
    state_.selection.fit(static_cast<int>(mission.vehicles.followers.size()));
}

void Console::refresh() {
    snapshot_ = runner_.snapshot();
    bool refused = false;
    for (Outcome& o : commands_.take_outcomes()) {
        refused = refused || !o.result.ok();
        std::string text = o.what + (o.result.ok() ? ": " : " refused: ");
        if (!o.result.path.empty()) text += o.result.path + ": ";
        text += o.result.message.empty() ? "done" : o.result.message;
        state_.messages.push_back({std::move(text), o.result.ok()});
    }
    if (state_.messages.size() > kMaxMessages) {
        state_.messages.erase(state_.messages.begin(),
                              state_.messages.end() - static_cast<std::ptrdiff_t>(kMaxMessages));
    }
    // The runner's mission is taken once it has caught up with every edit sent from here (or
    // moved past them: an edit from elsewhere), and at once when one of ours was refused.
    const std::uint64_t revision = runner_.revision();
    if (refused || (revision != state_.revision && revision >= expected_revision_)) {
        state_.revision = revision;
        expected_revision_ = revision;
        adopt(runner_.mission());
    }
    // Every action applied makes a revision, and a reset replays the timeline from its start
    // (the run's time goes back): the timeline is read again then, not every frame.
    if (revision != timeline_revision_ || snapshot_->t < timeline_t_) {
        state_.timeline = runner_.timeline();
        timeline_revision_ = revision;
    }
    timeline_t_ = snapshot_->t;
    if (state_.bounds_from_run && snapshot_->metrics) state_.bounds = snapshot_->metrics->bounds;
    state_.selection.fit(static_cast<int>(snapshot_->names.size()));
    state_.history.update(runner_, *snapshot_, history_reset_, state_.selection.followers());
    if (options_.compare != nullptr) state_.compare = options_.compare->current();
    if (history_reset_) state_.events.clear();
    history_reset_ = false;

    for (const TriggerEvent& e : runner_.events_since(last_event_seq_)) {
        state_.events.push_back(e);
        last_event_seq_ = e.seq;
    }
    const double oldest = snapshot_->t - kRecentEvents;
    state_.events.erase(
        std::remove_if(state_.events.begin(), state_.events.end(),
                       [&](const TriggerEvent& e) { return e.t < oldest || e.t > snapshot_->t; }),
        state_.events.end());
}

double Console::shown_time() const {
    return snapshot_ ? snapshot_->t : 0.0;
}

// Keys, by the character they type so that both platforms agree: space start/pause, n next
// sample, s one integration step, R reset, + and - double and halve the speed. Nothing while a
// text field has the keyboard, nor in a replay (its timeline has the time).
void Console::shortcuts() {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput || state_.replay) return;
    const Snapshot& s = *snapshot_;
    for (const ImWchar c : io.InputQueueCharacters) {
        switch (c) {
            case ' ':
                if (s.paused) {
                    sink_->submit(command::Start{});
                } else {
                    sink_->submit(command::Pause{});
                }
                break;
            case 'n':
                sink_->submit(command::Step{true, 1});
                break;
            case 's':
                sink_->submit(command::Step{false, 1});
                break;
            case 'R':
                sink_->submit(command::Reset{});
                break;
            case '+':
                if (s.rtf > 0.0)
                    sink_->submit(command::Speed{std::min(kMaxRealTimeFactor, s.rtf * 2.0)});
                break;
            case '-':
                sink_->submit(command::Speed{s.rtf > 0.0 ? std::max(kMinRealTimeFactor, s.rtf / 2.0)
                                                         : kMaxRealTimeFactor});
                break;
            default:
                break;
        }
    }
}

// A panel that throws is drawn no further this frame: ImGui's stacks are unwound to where the
// panel began (ui/unwind.hpp), the error shows in its place
// and in the mission bar, and every other panel draws as usual. (ImGui's own assertions abort
// and cannot be caught: the panels stay within ImGui's limits by construction, see
// tests/test_console_scale.cpp.)
void Console::draw_panel(PanelId id) {
    const DrawMark mark = mark_draw();
    try {
        panels_[static_cast<int>(id)]->draw(*snapshot_, state_, *sink_);
        return;
    } catch (const std::exception& e) {
        state_.panel_error = std::string(panel_info(id).title) + ": " + e.what();
    }
    ++state_.panel_errors;
    unwind_draw(mark);
    ImGui::PushStyleColor(ImGuiCol_Text, error_colour());
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(("this panel failed to draw: " + state_.panel_error).c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopStyleColor();
}

void Console::draw_window(const WindowInfo& window, const Rect& rect) {
    ImGui::SetNextWindowPos(rect.min);
    ImGui::SetNextWindowSize(ImVec2(rect.width(), rect.height()));
    std::string title = window.title;
    if (window.id == WindowId::mission) title += ": " + snapshot_->mission_name;
    title += std::string("###") + window.title;
    // Without a background ImGui draws no border either; the frame lines go underneath instead.
    ImGui::GetBackgroundDrawList()->AddRect(rect.min, rect.max,
                                            ImGui::GetColorU32(ImGuiCol_Border));
    ImGuiWindowFlags flags = kWindowFlags;
    if (window.id == WindowId::mission)
        flags |= ImGuiWindowFlags_NoScrollbar;  // a bar, sized to fit
    if (ImGui::Begin(title.c_str(), nullptr, flags)) {
        if (window.count == 1) {
            draw_panel(window.panels[0]);
        } else if (ImGui::BeginTabBar("##tabs")) {
            for (int k = 0; k < window.count; ++k) {
                const PanelId id = window.panels[k];
                const bool open = ImGui::BeginTabItem(panel_info(id).title);
                locate(std::string("tab.") + panel_info(id).name);
                if (open) {
                    ImGui::BeginChild(panel_info(id).name, ImVec2(0, 0),
                                      false);  // its own scroll position
                    draw_panel(id);
                    ImGui::EndChild();
                    ImGui::EndTabItem();
                }
            }
            ImGui::EndTabBar();
        }
    }
    ImGui::End();
}

void Console::frame() {
    const WidgetLocator::Frame naming(widgets_);
    try {
        refresh();
        shortcuts();
    } catch (const std::exception& e) {
        // Drawn from the last snapshot read, with the reason in the mission bar.
        state_.panel_error = std::string("reading the run: ") + e.what();
        ++state_.panel_errors;
        if (!snapshot_) throw;
    }
    ImVec2 display = ImGui::GetIO().DisplaySize;
    if (options_.timeline != nullptr) {
        display.y -= kTimelineHeight;
        draw_timeline_bar(*options_.timeline, *snapshot_, *sink_,
                          Rect{{0, display.y}, {display.x, display.y + kTimelineHeight}});
    }
    if (options_.only) {
        const PanelInfo& info = panel_info(*options_.only);
        const WindowInfo solo{window_of(info.id), info.title, {info.id}, 1};
        draw_window(solo, Rect{{0, 0}, display});
        return;
    }
    for (const WindowInfo& window : windows()) draw_window(window, window_rect(window.id, display));
}

}  // namespace shoal
