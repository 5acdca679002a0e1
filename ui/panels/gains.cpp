// Gains: every parameter of the article's Table 1 and kappa4, kappa5, chi, with the switches of
// docs/scenario.md section 9, each theorem condition shown held or broken
// (broken_theorem_conditions), and the bounds T_d, T_e, T_s of the mission as it stands.
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/mission/field_lookup.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_names.hpp"
#include "sim/mission/mission_theorems.hpp"
#include "ui/edit.hpp"
#include "ui/panels.hpp"
#include "ui/panels/bound_text.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

// What a drag may reach: the declared range, an open end a hair inside it, an unbounded end at
// a value no gain needs.
std::pair<double, double> drag_limits(const Range& r) {
    constexpr double kUnbounded = 1e9;
    const double lo = std::isfinite(r.min) ? r.min : -kUnbounded;
    const double hi = std::isfinite(r.max) ? r.max : kUnbounded;
    const double inside = 1e-9 * std::max(1.0, std::max(std::abs(lo), std::abs(hi)));
    return {r.min_open ? lo + inside : lo, r.max_open ? hi - inside : hi};
}

// A condition the article's theorems need (sim/mission/mission_json.hpp), as the panel names it.
struct Condition {
    const char* text;
    TheoremCondition id;
};

const std::vector<Condition>& conditions() {
    using C = TheoremCondition;
    static const std::vector<Condition> list = {
        {"Thm 4: \u03C1\u2081..\u03C1\u2084, \u03B2\u2081..\u03B2\u2084 positive odd integers",
         C::odd_powers},
        {"Thm 4: \u03C1\u2082 < \u03C1\u2081", C::rho2_below_rho1},
        {"Thm 4: \u03C1\u2084 < \u03C1\u2083", C::rho4_below_rho3},
        {"Thm 4: \u03B2\u2082 > \u03B2\u2081", C::beta2_above_beta1},
        {"Thm 4: \u03B2\u2084 > \u03B2\u2083", C::beta4_above_beta3},
        {"Thm 4: \u03C1\u2084/\u03C1\u2083 = \u03C1\u2082/(2\u03C1\u2081 - \u03C1\u2082)",
         C::rho_ratio},
        {"Thm 4: \u03B2\u2084/\u03B2\u2083 = \u03B2\u2082/(2\u03B2\u2081 - \u03B2\u2082)",
         C::beta_ratio},
        {"Thm 3: \u03BA\u2083 > \u03BA\u2084 + \u03BA\u2085 (trigger below the robust gain)",
         C::trigger_below_robust_gain},
    };
    return list;
}

class GainsPanel final : public Panel {
  public:
    void draw(const Snapshot&, const ConsoleState& state, Commands& out) override {
        m_ = &state.mission;
        out_ = &out;
        theorems(state);
        if (refusal_) error_text(refusal_->message);

        if (section("FxTDO, Theorem 1 (eq. 16)")) {
            number("k\u2081", "fxtdo.k1", 0.01f);
            number("k\u2082", "fxtdo.k2", 0.01f);
            number("k\u2083", "fxtdo.k3", 0.1f);
            number("\u03B1", "observers.alpha", 0.01f);
            number("\u03B2", "observers.beta", 0.01f);
            number("input filter \u03C4 (s)", "fxtdo.input_filter_tau", 0.005f);
            choice(
                "observer", [](auto& m) -> auto& { return m.observers.disturbance; },
                kDisturbanceObservers);
            number("DO bandwidth", "do.bandwidth", 0.1f);
            number("ESO bandwidth", "eso.bandwidth", 0.1f);
            end_section();
        }
        if (section("FxTSO, Theorem 2 (eqs. 19-20)")) {
            number("k\u2084", "fxtso.k4", 0.01f);
            number("k\u2085", "fxtso.k5", 0.01f);
            number("k\u2086", "fxtso.k6", 0.01f);
            number("k\u2087", "fxtso.k7", 0.01f);
            choice(
                "initial estimate", [](auto& m) -> auto& { return m.observers.initial_estimate; },
                kInitialEstimates);
            end_section();
        }
        if (section("Sliding surface and law, Theorems 3-4 (eqs. 27-30)")) {
            number("\u03C1\u2081", "controller.rho1", 1.0f);
            number("\u03C1\u2082", "controller.rho2", 1.0f);
            number("\u03C1\u2083", "controller.rho3", 1.0f);
            number("\u03C1\u2084", "controller.rho4", 1.0f);
            number("\u03B2\u2081", "controller.beta1", 1.0f);
            number("\u03B2\u2082", "controller.beta2", 1.0f);
            number("\u03B2\u2083", "controller.beta3", 1.0f);
            number("\u03B2\u2084", "controller.beta4", 1.0f);
            number("b\u2081", "controller.b1", 0.01f);
            number("b\u2082", "controller.b2", 0.01f);
            number("b\u2083", "controller.b3", 0.01f);
            number("b\u2084", "controller.b4", 0.01f);
            number("\u03BA\u2081", "controller.kappa1", 0.01f);
            number("\u03BA\u2082", "controller.kappa2", 0.01f);
            number("\u03BA\u2083", "controller.kappa3", 0.01f);
            number("\u03C7", "controller.chi", 0.01f);
            choice(
                "law", [](auto& m) -> auto& { return m.controller.law; }, kControlLaws);
            choice(
                "coupling", [](auto& m) -> auto& { return m.controller.coupling; }, kCouplings);
            optional("power cap X", "controller.power_cap", 0.01f, 0.1);
            optional("U limit (m/s\u00B2)", "controller.accel_limit", 0.1f, 10.0);
            number("linear zone \u03B5", "controller.linear_zone", 0.001f);
            number("neighbour weight \u03B3", "consensus.neighbour_weight", 0.01f);
            end_section();
        }
        if (section("Event trigger (eqs. 31-34)")) {
            number("\u03BA\u2084", "trigger.kappa4", 0.01f);
            number("\u03BA\u2085", "trigger.kappa5", 0.01f);
            choice(
                "mode", [](auto& m) -> auto& { return m.trigger.mode; }, kTriggerModes);
            choice(
                "holds", [](auto& m) -> auto& { return m.trigger.holds; }, kHolds);
            number("FxETC threshold", "trigger.static_threshold", 0.01f);
            flag(
                "interval averaging", [](auto& m) -> auto& { return m.sampling.average; });
            end_section();
        }
        if (section("Leader, bounds and run", false)) {
            number("R (m)", "leader.radius", 0.5f);
            number("\u03C9 (rad/s)", "leader.omega", 0.0001f);
            number("c (m/s)", "leader.climb", 0.001f);
            number("\u03A9 (Thm 3)", "bounds.omega", 0.01f);
            number("run end (s)", "time.end", 1.0f);
            number("settling window (s)", "metrics.window_end", 1.0f);
            end_section();
        }
    }

  private:
    void theorems(const ConsoleState& state) {
        const std::vector<TheoremWarning> broken = broken_theorem_conditions(state.mission);
        ImGui::TextUnformatted("Theorem conditions");
        for (const Condition& c : conditions()) {
            const auto breach =
                std::find_if(broken.begin(), broken.end(),
                             [&](const TheoremWarning& w) { return w.condition == c.id; });
            if (breach != broken.end()) {
                ImGui::TextColored(as_vec4(error_colour()), "\u2717 broken  %s", c.text);
                if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", breach->text.c_str());
            } else {
                ImGui::TextColored(as_vec4(ok_colour()), "\u2713 held    %s", c.text);
            }
        }
        const Bounds& b = state.bounds;
        ImGui::Text("T_d = %s   T_e = %s   T_s = %s", bound_seconds(b.T_d).c_str(),
                    bound_seconds(b.T_e).c_str(), bound_seconds(b.T_s).c_str());
    }

    bool section(const char* title, bool open = true) {
        if (!ImGui::CollapsingHeader(title, open ? ImGuiTreeNodeFlags_DefaultOpen : 0))
            return false;
        if (!ImGui::BeginTable(title, 4, ImGuiTableFlags_SizingStretchProp)) return false;
        ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("name2", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("value2", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        return true;
    }
    static void end_section() { ImGui::EndTable(); }

    void label(const char* text) {
        ImGui::TableNextColumn();
        ImGui::AlignTextToFramePadding();
        ImGui::TextUnformatted(text);
        ImGui::TableNextColumn();
        ImGui::SetNextItemWidth(-1.0f);
    }

    // A number field by its JSON path: its value, and the range its declaration gives
    // (sim/mission/mission_fields.hpp), which the drag is clamped to.
    void number(const char* name, std::string_view path, float speed) {
        label(name);
        const std::optional<ConstFieldRef> field = find_field(*m_, path);
        if (!field || field->number == nullptr) {
            error_text("no number field " + std::string(path));
            return;
        }
        const auto [lo, hi] = drag_limits(field->info.range);
        const std::string id = std::string("##") + name;
        if (const auto v = drafts_.drag(id.c_str(), *field->number, speed, lo, hi, "%.4g")) {
            Mission edited = *m_;
            *find_field(edited, path)->number = *v;
            refusal_ = drafts_.sent(send_edit(*out_, edited));
        }
    }

    // A number-or-null field by its JSON path: a tick box for null, the number and the declared
    // range as number() has them.
    void optional(const char* name, std::string_view path, float speed, double fallback) {
        label(name);
        const std::optional<ConstFieldRef> field = find_field(*m_, path);
        if (!field || field->optional == nullptr) {
            error_text("no optional number field " + std::string(path));
            return;
        }
        const std::optional<double>& value = *field->optional;
        bool on = value.has_value();
        const std::string id = std::string("##on") + name;
        if (ImGui::Checkbox(id.c_str(), &on)) {
            Mission edited = *m_;
            *find_field(edited, path)->optional =
                on ? std::optional<double>(fallback) : std::nullopt;
            refusal_ = drafts_.sent(send_edit(*out_, edited));
        }
        if (!value) return;
        ImGui::SameLine();
        ImGui::SetNextItemWidth(-1.0f);
        const auto [lo, hi] = drag_limits(field->info.range);
        const std::string field_id = std::string("##") + name;
        if (const auto v = drafts_.drag(field_id.c_str(), *value, speed, lo, hi, "%.4g")) {
            Mission edited = *m_;
            *find_field(edited, path)->optional = *v;
            refusal_ = drafts_.sent(send_edit(*out_, edited));
        }
    }

    // The enumeration `get` names, as a combo (enum_combo).
    template <class Get, class E, std::size_t N>
    void choice(const char* name, Get get, const std::array<Named<E>, N>& table) {
        label(name);
        auto value = get(*m_);
        const std::string id = std::string("##") + name;
        if (enum_combo(id.c_str(), value, table)) {
            Mission edited = *m_;
            get(edited) = value;
            refusal_ = drafts_.sent(send_edit(*out_, edited));
        }
    }

    template <class Get>
    void flag(const char* name, Get get) {
        label(name);
        bool on = get(*m_);
        const std::string id = std::string("##") + name;
        if (ImGui::Checkbox(id.c_str(), &on)) {
            Mission edited = *m_;
            get(edited) = on;
            refusal_ = drafts_.sent(send_edit(*out_, edited));
        }
    }

    const Mission* m_ = nullptr;  // this frame's mission and sink, for the field helpers
    Commands* out_ = nullptr;
    FieldDrafts drafts_;
    std::optional<Refusal> refusal_;
};

}  // namespace

std::unique_ptr<Panel> make_gains_panel() {
    return std::make_unique<GainsPanel>();
}

}  // namespace shoal
