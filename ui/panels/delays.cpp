// Delays & channel: the delay model of every link (constant, expression of the send time t, or
// the acoustic range model range / c + processing) with a preview, loss, measurement noise and
// the compensation mode; and per-link overrides of delay and loss for the links of the live
// topology (clipped: a screenful of rows for any topology), with each link's delay now.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/engine/channel.hpp"
#include "ui/edit.hpp"
#include "ui/graph_edges.hpp"
#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr int kDelayPreviewPoints = 400;
constexpr double kPreviewRange = 25.0;  // m: the acoustic preview assumes neighbours this far apart

class DelaysPanel final : public Panel {
  public:
    DelaysPanel() { preview_window_.span = 120.0; }

    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        const Mission& m = state.mission;
        if (serial_ != state.mission_serial) {
            rebuild_preview(m);
            edges_ = graph_edges(m);
            serial_ = state.mission_serial;
        }
        ImGui::PushItemWidth(150.0f);
        ImGui::TextUnformatted("Every link");
        if (auto d = delay_editor("delays.global", m.channel.delay, false)) {
            Mission edited = m;
            edited.channel.delay = *d;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        preview_window_.track(s.t + preview_window_.span * 0.5);
        PlotLine line{"delay (s)", follower_colour(0), preview_t_, preview_delay_};
        PlotOptions options;
        options.title = m.channel.delay.model == DelaySpec::Model::acoustic
                            ? "delay vs send time (25 m apart)"
                            : "delay vs send time";
        options.cursor_t = s.t;
        plot("preview", ImVec2(0, 110), preview_window_, std::span(&line, 1), options);

        if (const auto v =
                drafts_.drag("loss probability", m.channel.loss, 0.005f, 0.0, 1.0, "%.3f")) {
            Mission edited = m;
            edited.channel.loss = *v;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        if (const auto v =
                drafts_.drag("measurement noise variance", m.channel.measurement_noise_variance,
                             0.0005f, 0.0, 100.0, "%.4f")) {
            Mission edited = m;
            edited.channel.measurement_noise_variance = *v;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        Compensation compensation = m.channel.compensation;
        if (enum_combo("compensation", compensation, kCompensations)) {
            Mission edited = m;
            edited.channel.compensation = compensation;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        bool events = m.channel.compensate_event_messages;
        if (ImGui::Checkbox("also predict event messages (delta + a eps)", &events)) {
            Mission edited = m;
            edited.channel.compensate_event_messages = events;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        ImGui::PopItemWidth();
        if (refusal_) error_text(refusal_->message);
        if (m.channel.acoustic.enabled) modem(s, m);
        ImGui::Separator();
        per_link(s, m, out);
    }

  private:
    // The acoustic modem (channel.acoustic): its settings, and what became of its packets so far
    // by cause (the report's per-link statistics): the whole channel as one bar, then the links
    // with the lowest delivery ratio.
    static void modem(const Snapshot& s, const Mission& m) {
        const AcousticSpec& a = m.channel.acoustic;
        ImGui::Separator();
        ImGui::Text("Acoustic modem: range %s, %d-bit packets at %.0f bit/s (%.3f s), %s%s",
                    a.max_range ? (std::to_string(static_cast<int>(*a.max_range)) + " m").c_str()
                                : "unlimited",
                    a.packet_bits, a.bit_rate, a.packet_bits / a.bit_rate,
                    a.tdma_slots > 0 ? "TDMA" : "no TDMA", a.half_duplex ? ", half duplex" : "");
        if (!s.metrics || !s.metrics->acoustic) return;
        const LinkStats& t = s.metrics->channel_total;
        const ImU32 colours[4] = {IM_COL32(90, 190, 110, 255), IM_COL32(120, 120, 130, 255),
                                  IM_COL32(230, 90, 70, 255), IM_COL32(230, 180, 60, 255)};
        const long parts[4] = {t.delivered, t.lost_range, t.lost_collision, t.lost_random};
        const char* names[4] = {"delivered", "lost: range", "lost: collision", "lost: random"};
        const ImVec2 at = ImGui::GetCursorScreenPos();
        const float width = std::max(ImGui::GetContentRegionAvail().x, 10.0f), height = 14.0f;
        ImDrawList* dl = ImGui::GetWindowDrawList();
        float x = at.x;
        for (int k = 0; k < 4; ++k) {
            const float w = t.sent > 0 ? width * float(parts[k]) / float(t.sent) : 0.0f;
            dl->AddRectFilled(ImVec2(x, at.y), ImVec2(x + w, at.y + height), colours[k]);
            x += w;
        }
        ImGui::Dummy(ImVec2(width, height));
        for (int k = 0; k < 4; ++k) {
            if (k > 0) ImGui::SameLine();
            ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colours[k]), "%s %ld", names[k],
                               parts[k]);
        }
        ImGui::Text("%ld packets sent on %zu links", t.sent, s.metrics->channel.size());
        std::vector<std::size_t> order(s.metrics->channel.size());
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        auto ratio = [&](std::size_t k) {
            const LinkStats& l = s.metrics->channel[k].stats;
            return l.sent > 0 ? double(l.delivered) / double(l.sent) : 1.0;
        };
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t p, std::size_t q) { return ratio(p) < ratio(q); });
        order.resize(std::min<std::size_t>(order.size(), 6));
        if (order.empty() || !ImGui::BeginTable("modem.links", 6, ImGuiTableFlags_SizingFixedFit))
            return;
        for (const char* h : {"link", "sent", "delivered", "range", "collision", "random"})
            ImGui::TableSetupColumn(h);
        ImGui::TableHeadersRow();
        for (const std::size_t k : order) {
            const auto& l = s.metrics->channel[k];
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::Text("%s -> %s", l.from.c_str(), l.to.c_str());
            for (long v : {l.stats.sent, l.stats.delivered, l.stats.lost_range,
                           l.stats.lost_collision, l.stats.lost_random}) {
                ImGui::TableNextColumn();
                ImGui::Text("%ld", v);
            }
        }
        ImGui::EndTable();
    }

    // The delay model's fields; the edited model when the user commits a change.
    std::optional<DelaySpec> delay_editor(const std::string& id, const DelaySpec& d, bool compact) {
        ImGui::PushID(id.c_str());
        std::optional<DelaySpec> edited;
        DelaySpec::Model model = d.model;
        if (compact) ImGui::SetNextItemWidth(110.0f);
        if (enum_combo(compact ? "##model" : "model", model, kDelayModels)) {
            edited = d;
            edited->model = model;
        }
        if (compact) ImGui::SameLine();
        if (compact) ImGui::SetNextItemWidth(-1.0f);
        switch (d.model) {
            case DelaySpec::Model::constant:
                if (const auto v = drafts_.drag(compact ? "##value" : "delay (s)", d.value, 0.01f,
                                                0.0, 1e4, "%.3f s")) {
                    edited = d;
                    edited->value = *v;
                }
                break;
            case DelaySpec::Model::expression:
                if (const auto text = drafts_.expression(compact ? "##expression" : "tau(t) (s)",
                                                         d.expression, id + ".expression")) {
                    edited = d;
                    edited->expression = *text;
                }
                break;
            case DelaySpec::Model::acoustic:
                if (compact) ImGui::SetNextItemWidth(70.0f);
                if (const auto v = drafts_.drag(compact ? "##c" : "sound speed (m/s)",
                                                d.sound_speed, 1.0f, 1.0, 1e5, "%.0f")) {
                    edited = d;
                    edited->sound_speed = *v;
                }
                if (compact) ImGui::SameLine(), ImGui::SetNextItemWidth(-1.0f);
                if (const auto v = drafts_.drag(compact ? "##p" : "processing (s)", d.processing,
                                                0.01f, 0.0, 1e4, "%.3f s")) {
                    edited = d;
                    edited->processing = *v;
                }
                break;
        }
        ImGui::PopID();
        return edited;
    }

    void rebuild_preview(const Mission& m) {
        preview_t_.clear();
        preview_delay_.clear();
        global_model_.reset();
        link_models_.clear();
        try {
            global_model_.emplace(m.channel.delay);
            for (const LinkSpec& l : m.channel.links) {
                if (l.delay) link_models_.emplace(std::pair(l.to, l.from), DelayModel(*l.delay));
            }
            const DelayModel model(m.channel.delay);
            const double end = m.time.end;
            for (int k = 0; k <= kDelayPreviewPoints; ++k) {
                const double t = end * k / kDelayPreviewPoints;
                preview_t_.push_back(t);
                preview_delay_.push_back(model(t, kPreviewRange));
            }
        } catch (const std::exception&) {
            // A model that cannot be evaluated has no preview; its field shows why.
            preview_t_.clear();
            preview_delay_.clear();
            global_model_.reset();
            link_models_.clear();
        }
    }

    void per_link(const Snapshot& s, const Mission& m, Commands& out) {
        const std::vector<GraphEdge>& links = edges_;
        ImGui::Text("Per link (%zu links of the live topology)", links.size());
        const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                      ImGuiTableFlags_SizingFixedFit |
                                      ImGuiTableFlags_BordersInnerV;
        if (!ImGui::BeginTable("##links", 5, flags,
                               ImVec2(0, std::max(80.0f, ImGui::GetContentRegionAvail().y))))
            return;
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("link");
        ImGui::TableSetupColumn("own delay");
        ImGui::TableSetupColumn("model", ImGuiTableColumnFlags_WidthStretch);
        ImGui::TableSetupColumn("own loss", ImGuiTableColumnFlags_WidthFixed, 90.0f);
        ImGui::TableSetupColumn("now");
        ImGui::TableHeadersRow();
        // Only the visible rows are drawn: a topology of any size costs a screenful of rows.
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(links.size()));
        while (clipper.Step()) {
            for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
                link_row(s, m,
                         Link{links[static_cast<std::size_t>(row)].to + 1,
                              links[static_cast<std::size_t>(row)].from + 1},
                         out);
            }
        }
        ImGui::EndTable();
        if (link_refusal_) error_text(link_refusal_->message);
    }

    struct Link {
        int to, from;  // 1-based; from 0 = the leader
    };

    void link_row(const Snapshot& s, const Mission& m, Link l, Commands& out) {
        {
            const auto it =
                std::find_if(m.channel.links.begin(), m.channel.links.end(),
                             [&](const LinkSpec& x) { return x.to == l.to && x.from == l.from; });
            const LinkSpec* spec = it != m.channel.links.end() ? &*it : nullptr;
            const std::string id = std::to_string(l.to) + "<" + std::to_string(l.from);
            ImGui::PushID(id.c_str());
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextColored(as_vec4(follower_colour(l.to - 1)), "%s",
                               m.vehicles.followers[l.to - 1].name.c_str());
            ImGui::SameLine(0, 2);
            ImGui::TextUnformatted("\u2190");
            ImGui::SameLine(0, 2);
            if (l.from == 0) {
                ImGui::TextColored(as_vec4(leader_colour()), "leader");
            } else {
                ImGui::TextColored(as_vec4(follower_colour(l.from - 1)), "%s",
                                   m.vehicles.followers[l.from - 1].name.c_str());
            }

            // Edits build the link's override from what it has now, then drop it if it overrides
            // nothing.
            auto edit_link = [&](auto change) {
                Mission edited = m;
                auto& list = edited.channel.links;
                auto found = std::find_if(list.begin(), list.end(), [&](const LinkSpec& x) {
                    return x.to == l.to && x.from == l.from;
                });
                if (found == list.end())
                    found =
                        list.insert(list.end(), LinkSpec{l.to, l.from, std::nullopt, std::nullopt});
                change(*found);
                if (!found->delay && !found->loss) list.erase(found);
                link_refusal_ = drafts_.sent(send_edit(out, edited));
            };
            ImGui::TableNextColumn();
            bool own_delay = spec && spec->delay;
            if (ImGui::Checkbox("##own_delay", &own_delay)) {
                edit_link([&](LinkSpec& x) {
                    x.delay = own_delay ? std::optional<DelaySpec>(m.channel.delay) : std::nullopt;
                });
            }
            ImGui::TableNextColumn();
            if (own_delay && spec && spec->delay) {
                if (auto d = delay_editor("delay", *spec->delay, true))
                    edit_link([&](LinkSpec& x) { x.delay = *d; });
            } else {
                ImGui::TextColored(as_vec4(muted_colour()), "as every link");
            }
            ImGui::TableNextColumn();
            bool own_loss = spec && spec->loss;
            if (ImGui::Checkbox("##own_loss", &own_loss)) {
                edit_link([&](LinkSpec& x) {
                    x.loss = own_loss ? std::optional<double>(m.channel.loss) : std::nullopt;
                });
            }
            if (spec && spec->loss) {
                ImGui::SameLine();
                ImGui::SetNextItemWidth(-1.0f);
                if (const auto v = drafts_.drag("##loss", *spec->loss, 0.005f, 0.0, 1.0, "%.3f")) {
                    edit_link([&](LinkSpec& x) { x.loss = *v; });
                }
            }
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(now(s, l.to, l.from).c_str());
            ImGui::PopID();
        }
    }

    // The link's delay for a message sent now, at the vehicles' current range.
    std::string now(const Snapshot& s, int to, int from) const {
        const auto it = link_models_.find({to, from});
        const DelayModel* model = it != link_models_.end() ? &it->second
                                  : global_model_          ? &*global_model_
                                                           : nullptr;
        if (!model || to > s.eta.cols() || from > s.eta.cols()) return "-";
        const Eigen::Vector3d a = from == 0 ? Eigen::Vector3d(s.leader.p.head<3>())
                                            : Eigen::Vector3d(s.eta.col(from - 1).head<3>());
        const Eigen::Vector3d b = s.eta.col(to - 1).head<3>();
        char text[32];
        std::snprintf(text, sizeof text, "%.2f s", (*model)(s.t, (a - b).norm()));
        return text;
    }

    FieldDrafts drafts_;
    std::vector<GraphEdge> edges_;
    std::optional<Refusal> refusal_, link_refusal_;
    std::uint64_t serial_ = 0;
    TimeWindow preview_window_;
    std::vector<double> preview_t_, preview_delay_;
    std::optional<DelayModel> global_model_;
    std::map<std::pair<int, int>, DelayModel> link_models_;  // (to, from) with their own delay
};

}  // namespace

std::unique_ptr<Panel> make_delays_panel() {
    return std::make_unique<DelaysPanel>();
}

}  // namespace shoal
