#include "ui/plot.hpp"

#include <imgui_internal.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr float kAxisWidth = 48.0f;  // y tick labels
constexpr double kZoomStep = 1.25;   // per wheel notch
constexpr double kMinSpan = 0.5, kMaxSpan = 1e6;
// A compared run's lines: longer dashes than an estimate's (6 on, 4 off), a little thicker.
constexpr float kOverlayDash = 9.0f, kOverlayPeriod = 14.0f, kOverlayThickness = 1.5f;

ImU32 grid_colour() {
    return IM_COL32(255, 255, 255, 22);
}
ImU32 frame_colour() {
    return IM_COL32(255, 255, 255, 60);
}
ImU32 text_colour() {
    return ImGui::GetColorU32(ImGuiCol_Text);
}
ImU32 band_fill(ImU32 c) {
    return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(60) << IM_COL32_A_SHIFT);
}

// Decimals enough to tell neighbouring ticks apart.
int tick_decimals(double step) {
    if (step >= 1.0) return 0;
    return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
}

std::string format_tick(double v, int decimals) {
    if (std::abs(v) < 1e-12) v = 0.0;  // no "-0"
    char text[32];
    if (std::abs(v) >= 1e5 || (v != 0.0 && std::abs(v) < 1e-4)) {
        std::snprintf(text, sizeof text, "%.2g", v);
    } else {
        std::snprintf(text, sizeof text, "%.*f", decimals, v);
    }
    return text;
}

// Header row: title on the left, then the legend (one entry per distinct label), then a note.
void dashed_polyline(ImDrawList* dl, const std::vector<ImVec2>& p, ImU32 colour, float on = 6.0f,
                     float period = 10.0f, float thickness = 1.0f);

float draw_header(ImDrawList* dl, ImVec2 at, float width, std::string_view title,
                  std::span<const PlotLine> lines, std::span<const PlotBand> bands,
                  std::string_view note, std::string_view overlay_label) {
    const float h = ImGui::GetTextLineHeight();
    const float right = at.x + width;
    float x = at.x;
    dl->AddText(at, text_colour(), title.data(), title.data() + title.size());
    x += ImGui::CalcTextSize(title.data(), title.data() + title.size()).x + 12.0f;
    // The compared run first: a legend full of followers must not crowd it out.
    if (!overlay_label.empty()) {
        const float w =
            ImGui::CalcTextSize(overlay_label.data(), overlay_label.data() + overlay_label.size())
                .x;
        if (x + 30.0f + w <= right) {
            dashed_polyline(dl, {ImVec2(x, at.y + h * 0.55f), ImVec2(x + 26.0f, at.y + h * 0.55f)},
                            text_colour(), kOverlayDash, kOverlayPeriod, kOverlayThickness);
            dl->AddText(ImVec2(x + 29.0f, at.y), text_colour(), overlay_label.data(),
                        overlay_label.data() + overlay_label.size());
            x += 29.0f + w + 8.0f;
        }
    }
    for (const PlotBand& band : bands) {
        const float w =
            ImGui::CalcTextSize(band.label.data(), band.label.data() + band.label.size()).x;
        if (x + 16.0f + w > right) break;
        dl->AddRectFilled(ImVec2(x, at.y + h * 0.2f), ImVec2(x + 12.0f, at.y + h * 0.9f),
                          band_fill(band.colour));
        dl->AddLine(ImVec2(x, at.y + h * 0.55f), ImVec2(x + 12.0f, at.y + h * 0.55f), band.colour,
                    1.5f);
        dl->AddText(ImVec2(x + 15.0f, at.y), band.colour, band.label.data(),
                    band.label.data() + band.label.size());
        x += 15.0f + w + 8.0f;
    }
    for (std::size_t k = 0; k < lines.size(); ++k) {
        const PlotLine& line = lines[k];
        if (line.label.empty()) continue;
        bool seen = false;
        for (std::size_t j = 0; j < k && !seen; ++j) seen = lines[j].label == line.label;
        if (seen) continue;
        const float w =
            ImGui::CalcTextSize(line.label.data(), line.label.data() + line.label.size()).x;
        if (x + 16.0f + w > right) break;
        dl->AddLine(ImVec2(x, at.y + h * 0.55f), ImVec2(x + 12.0f, at.y + h * 0.55f), line.colour,
                    2.0f);
        dl->AddText(ImVec2(x + 15.0f, at.y), line.colour, line.label.data(),
                    line.label.data() + line.label.size());
        x += 15.0f + w + 8.0f;
    }
    if (!note.empty() &&
        x + ImGui::CalcTextSize(note.data(), note.data() + note.size()).x <= right) {
        dl->AddText(ImVec2(x, at.y), muted_colour(), note.data(), note.data() + note.size());
    }
    return h + 2.0f;
}

// Time ticks under a body; returns nothing, draws grid lines and labels.
void draw_time_axis(ImDrawList* dl, const ImRect& body, double t0, double t1) {
    const double step = nice_step(t1 - t0, std::max(2, static_cast<int>(body.GetWidth() / 70.0f)));
    const int decimals = tick_decimals(step);
    for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9 * step; t += step) {
        const float x = body.Min.x + static_cast<float>((t - t0) / (t1 - t0)) * body.GetWidth();
        dl->AddLine(ImVec2(x, body.Min.y), ImVec2(x, body.Max.y), grid_colour());
        const std::string label = format_tick(t, decimals);
        const float w = ImGui::CalcTextSize(label.c_str()).x;
        const float lx = std::clamp(x - w * 0.5f, body.Min.x, body.Max.x - w);
        dl->AddText(ImVec2(lx, body.Max.y + 1.0f), muted_colour(), label.c_str());
    }
}

// The widget's rectangles and how the mouse stands with its body.
struct Area {
    ImRect outer, body;
    bool hovered = false, active = false;
};

// Reserves the widget; its body is an invisible button, so it owns hover, drag and the wheel.
Area reserve(const char* id, ImVec2 size, float header_height) {
    if (size.x <= 0.0f) size.x = ImGui::GetContentRegionAvail().x;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    Area a;
    a.outer = ImRect(at, ImVec2(at.x + size.x, at.y + size.y));
    const float axis_h = ImGui::GetTextLineHeight() + 1.0f;
    a.body = ImRect(ImVec2(at.x + kAxisWidth, at.y + header_height),
                    ImVec2(at.x + size.x - 4.0f, at.y + size.y - axis_h));
    ImGui::SetCursorScreenPos(a.body.Min);
    ImGui::InvisibleButton(
        id, ImVec2(std::max(a.body.GetWidth(), 1.0f), std::max(a.body.GetHeight(), 1.0f)));
    ImGui::SetItemUsingMouseWheel();  // the wheel zooms the plot instead of scrolling the panel
    a.hovered = ImGui::IsItemHovered();
    a.active = ImGui::IsItemActive();
    ImGui::SetCursorScreenPos(at);
    ImGui::Dummy(size);
    return a;
}

// Pan (drag), zoom (wheel, about the mouse) and resume following (double-click) of a window.
void handle_time_input(TimeWindow& window, const Area& a) {
    const ImGuiIO& io = ImGui::GetIO();
    const double t0 = window.begin(), span = window.visible_span();
    if (a.hovered && io.MouseWheel != 0.0f) {
        const double mouse_t = t0 + (io.MousePos.x - a.body.Min.x) / a.body.GetWidth() * span;
        const double factor = std::pow(kZoomStep, -io.MouseWheel);
        const double new_span = std::clamp(span * factor, kMinSpan, kMaxSpan);
        window.end = mouse_t + (window.end - mouse_t) * (new_span / span);
        window.span = new_span;
        window.follow = false;
    }
    if (a.active && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f) &&
        io.MouseDelta.x != 0.0f) {
        window.end -= io.MouseDelta.x / a.body.GetWidth() * span;
        window.span = span;
        window.follow = false;
    }
    if (a.hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) window.follow = true;
}

std::size_t lower_index(std::span<const double> t, double v) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), v) - t.begin());
}

// Points of one line inside [t0, t1] (one beyond each side for continuity), at most two per
// pixel column (the column's first extreme, then its other), in screen space.
void decimate(const PlotLine& line, double t0, double t1, const ImRect& body, double y0, double y1,
              bool invert, std::vector<ImVec2>& out) {
    out.clear();
    const std::size_t n = std::min(line.t.size(), line.y.size());
    if (n == 0) return;
    std::size_t i0 = lower_index(line.t.first(n), t0);
    std::size_t i1 = lower_index(line.t.first(n), t1);
    if (i0 > 0) --i0;
    if (i1 < n) ++i1;
    const double sx = body.GetWidth() / (t1 - t0), sy = body.GetHeight() / (y1 - y0);
    auto screen = [&](std::size_t i) {
        const float x = body.Min.x + static_cast<float>((line.t[i] - t0) * sx);
        const double u = (line.y[i] - y0) * sy;
        const float y =
            invert ? body.Min.y + static_cast<float>(u) : body.Max.y - static_cast<float>(u);
        return ImVec2(x, y);
    };
    const std::size_t columns = static_cast<std::size_t>(std::max(1.0f, body.GetWidth()));
    if (i1 - i0 <= 2 * columns) {
        for (std::size_t i = i0; i < i1; ++i) {
            if (std::isfinite(line.y[i])) out.push_back(screen(i));
        }
        return;
    }
    std::size_t i = i0;
    while (i < i1) {
        const int column = static_cast<int>((line.t[i] - t0) * sx);
        std::size_t lo = i, hi = i, j = i;
        for (; j < i1 && static_cast<int>((line.t[j] - t0) * sx) == column; ++j) {
            if (!std::isfinite(line.y[j])) continue;
            if (!std::isfinite(line.y[lo]) || line.y[j] < line.y[lo]) lo = j;
            if (!std::isfinite(line.y[hi]) || line.y[j] > line.y[hi]) hi = j;
        }
        if (std::isfinite(line.y[lo])) {
            out.push_back(screen(std::min(lo, hi)));
            if (lo != hi) out.push_back(screen(std::max(lo, hi)));
        }
        i = j;
    }
}

void dashed_polyline(ImDrawList* dl, const std::vector<ImVec2>& p, ImU32 colour, float kOn,
                     float kPeriod, float thickness) {
    float phase = 0.0f;
    for (std::size_t k = 1; k < p.size(); ++k) {
        const ImVec2 a = p[k - 1], b = p[k];
        const float len = std::hypot(b.x - a.x, b.y - a.y);
        float s = 0.0f;
        while (s < len) {
            const float in_period = std::fmod(phase + s, kPeriod);
            const float run = in_period < kOn ? kOn - in_period : kPeriod - in_period;
            const float e = std::min(len, s + run);
            if (in_period < kOn) {
                const float u0 = s / len, u1 = e / len;
                dl->AddLine(ImVec2(a.x + (b.x - a.x) * u0, a.y + (b.y - a.y) * u0),
                            ImVec2(a.x + (b.x - a.x) * u1, a.y + (b.y - a.y) * u1), colour,
                            thickness);
            }
            s = e;
        }
        phase = std::fmod(phase + len, kPeriod);
    }
}

// The band's range shaded as trapezoids between neighbouring samples, or between neighbouring
// pixel columns (each column's lowest low and highest high) when there are more samples than
// columns: a band of any length costs at most two triangles per column.
void draw_band(ImDrawList* dl, const PlotBand& band, double t0, double t1, const ImRect& body,
               double y0, double y1, bool invert) {
    const std::size_t n = std::min({band.t.size(), band.lo.size(), band.hi.size()});
    if (n == 0) return;
    std::size_t i0 = lower_index(band.t.first(n), t0), i1 = lower_index(band.t.first(n), t1);
    if (i0 > 0) --i0;
    if (i1 < n) ++i1;
    const double sx = body.GetWidth() / (t1 - t0), sy = body.GetHeight() / (y1 - y0);
    auto y_of = [&](double v) {
        const float u = static_cast<float>((v - y0) * sy);
        return invert ? body.Min.y + u : body.Max.y - u;
    };
    struct Column {
        float x, lo, hi;
    };
    static thread_local std::vector<Column> columns;
    columns.clear();
    const bool aggregate = i1 - i0 > 2 * static_cast<std::size_t>(std::max(1.0f, body.GetWidth()));
    for (std::size_t i = i0; i < i1;) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        const double column = std::floor((band.t[i] - t0) * sx);
        std::size_t j = i;
        do {
            if (std::isfinite(band.lo[j])) lo = std::min(lo, band.lo[j]);
            if (std::isfinite(band.hi[j])) hi = std::max(hi, band.hi[j]);
            ++j;
        } while (aggregate && j < i1 && std::floor((band.t[j] - t0) * sx) == column);
        if (lo <= hi)
            columns.push_back(
                {body.Min.x + static_cast<float>((band.t[i] - t0) * sx), y_of(lo), y_of(hi)});
        i = j;
    }
    const ImU32 fill = band_fill(band.colour);
    const ImDrawListFlags flags = dl->Flags;
    dl->Flags &=
        ~ImDrawListFlags_AntiAliasedFill;  // neighbouring trapezoids share an edge: no seams
    for (std::size_t k = 1; k < columns.size(); ++k) {
        const Column& a = columns[k - 1];
        const Column& b = columns[k];
        dl->AddQuadFilled(ImVec2(a.x, a.lo), ImVec2(b.x, b.lo), ImVec2(b.x, b.hi),
                          ImVec2(a.x, a.hi), fill);
    }
    dl->Flags = flags;
}

}  // namespace

void TimeWindow::track(double latest) {
    latest_ = latest;
    if (follow) end = std::max(latest, kMinSpan);
}

double TimeWindow::visible_span() const {
    // Following from t = 0, the window grows with the run until it reaches `span`.
    return follow ? std::clamp(latest_, kMinSpan, span) : span;
}

double TimeWindow::begin() const {
    return end - visible_span();
}

double nice_step(double range, int count) {
    if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
    const double raw = range / std::max(1, count);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double r = raw / magnitude;
    return magnitude * (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0);
}

void plot(const char* id, ImVec2 size, TimeWindow& window, std::span<const PlotLine> lines,
          const PlotOptions& options) {
    ImGui::PushID(id);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const Area area = reserve("##plot", size, ImGui::GetTextLineHeight() + 2.0f);
    handle_time_input(window, area);
    const ImRect& outer = area.outer;
    const ImRect& body = area.body;
    const bool hovered = area.hovered;

    draw_header(dl, ImVec2(outer.Min.x + 2.0f, outer.Min.y), outer.GetWidth() - 4.0f, options.title,
                lines, options.bands, options.note, options.overlay_label);
    const double t0 = window.begin(), t1 = window.end;

    // y range over what is visible
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const auto fit = [&](const PlotLine& line) {
        const std::size_t n = std::min(line.t.size(), line.y.size());
        for (std::size_t i = lower_index(line.t.first(n), t0); i < n && line.t[i] <= t1; ++i) {
            if (!std::isfinite(line.y[i])) continue;
            lo = std::min(lo, line.y[i]);
            hi = std::max(hi, line.y[i]);
        }
    };
    for (const PlotLine& line : lines) fit(line);
    for (const PlotLine& line : options.overlay) fit(line);
    for (const PlotBand& band : options.bands) {
        const std::size_t n = std::min({band.t.size(), band.lo.size(), band.hi.size()});
        for (std::size_t i = lower_index(band.t.first(n), t0); i < n && band.t[i] <= t1; ++i) {
            if (std::isfinite(band.lo[i])) lo = std::min(lo, band.lo[i]);
            if (std::isfinite(band.hi[i])) hi = std::max(hi, band.hi[i]);
        }
    }
    if (!(lo <= hi)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-9 * std::max(1.0, std::abs(hi))) {
        const double pad = std::max(std::abs(hi) * 0.1, 1e-3);
        lo -= pad, hi += pad;
    }
    const double pad = (hi - lo) * 0.06;
    const double y0 = lo - pad, y1 = hi + pad;

    dl->AddRectFilled(body.Min, body.Max, IM_COL32(0, 0, 0, 60));
    draw_time_axis(dl, body, t0, t1);
    const double ystep =
        nice_step(y1 - y0, std::max(2, static_cast<int>(body.GetHeight() / 28.0f)));
    const int ydec = tick_decimals(ystep);
    for (double v = std::ceil(y0 / ystep) * ystep; v <= y1; v += ystep) {
        const float u = static_cast<float>((v - y0) / (y1 - y0)) * body.GetHeight();
        const float y = options.invert_y ? body.Min.y + u : body.Max.y - u;
        dl->AddLine(ImVec2(body.Min.x, y), ImVec2(body.Max.x, y), grid_colour());
        const std::string label = format_tick(v, ydec);
        const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
        dl->AddText(ImVec2(body.Min.x - ts.x - 4.0f, y - ts.y * 0.5f), muted_colour(),
                    label.c_str());
    }
    dl->AddRect(body.Min, body.Max, frame_colour());

    dl->PushClipRect(body.Min, body.Max, true);
    static thread_local std::vector<ImVec2> points;
    for (const PlotBand& band : options.bands) {
        draw_band(dl, band, t0, t1, body, y0, y1, options.invert_y);
        decimate(PlotLine{band.label, band.colour, band.t, band.mid}, t0, t1, body, y0, y1,
                 options.invert_y, points);
        if (points.size() >= 2)
            dl->AddPolyline(points.data(), static_cast<int>(points.size()), band.colour,
                            ImDrawFlags_None, 1.5f);
    }
    for (const PlotLine& line : options.overlay) {
        decimate(line, t0, t1, body, y0, y1, options.invert_y, points);
        dashed_polyline(dl, points, line.colour, kOverlayDash, kOverlayPeriod, kOverlayThickness);
    }
    for (const PlotLine& line : lines) {
        decimate(line, t0, t1, body, y0, y1, options.invert_y, points);
        if (options.markers) {
            for (const ImVec2& p : points)
                dl->AddRectFilled(ImVec2(p.x - 1.5f, p.y - 1.5f), ImVec2(p.x + 1.5f, p.y + 1.5f),
                                  line.colour);
        } else if (line.dashed) {
            dashed_polyline(dl, points, line.colour);
        } else if (points.size() >= 2) {
            dl->AddPolyline(points.data(), static_cast<int>(points.size()), line.colour,
                            ImDrawFlags_None, 1.0f);
        } else if (points.size() == 1) {  // a first sample: a dot, until there is a line to draw
            dl->AddCircleFilled(points[0], 2.0f, line.colour, 8);
        }
    }
    if (std::isfinite(options.cursor_t) && options.cursor_t >= t0 && options.cursor_t <= t1) {
        const float x =
            body.Min.x + static_cast<float>((options.cursor_t - t0) / (t1 - t0)) * body.GetWidth();
        dl->AddLine(ImVec2(x, body.Min.y), ImVec2(x, body.Max.y), IM_COL32(255, 255, 255, 120));
    }
    dl->PopClipRect();

    // Hover read-out: the value of every line at the sample nearest the mouse.
    if (hovered && (!lines.empty() || !options.bands.empty() || !options.overlay.empty())) {
        const double mouse_t =
            t0 + (ImGui::GetIO().MousePos.x - body.Min.x) / body.GetWidth() * (t1 - t0);
        dl->AddLine(ImVec2(ImGui::GetIO().MousePos.x, body.Min.y),
                    ImVec2(ImGui::GetIO().MousePos.x, body.Max.y), IM_COL32(255, 255, 255, 90));
        ImGui::BeginTooltip();
        ImGui::Text("t = %.2f s", mouse_t);
        for (const PlotBand& band : options.bands) {
            const std::size_t n =
                std::min({band.t.size(), band.lo.size(), band.mid.size(), band.hi.size()});
            if (n == 0) continue;
            std::size_t i = std::min(lower_index(band.t.first(n), mouse_t), n - 1);
            if (i > 0 && std::abs(band.t[i - 1] - mouse_t) < std::abs(band.t[i] - mouse_t)) --i;
            ImGui::TextColored(as_vec4(band.colour), "%.*s min %.4g  median %.4g  max %.4g",
                               static_cast<int>(band.label.size()), band.label.data(), band.lo[i],
                               band.mid[i], band.hi[i]);
        }
        for (const PlotLine& line : lines) {
            const std::size_t n = std::min(line.t.size(), line.y.size());
            if (n == 0) continue;
            std::size_t i = std::min(lower_index(line.t.first(n), mouse_t), n - 1);
            if (i > 0 && std::abs(line.t[i - 1] - mouse_t) < std::abs(line.t[i] - mouse_t)) --i;
            ImGui::TextColored(as_vec4(line.colour), "%.*s%s %.4g",
                               static_cast<int>(line.label.size()), line.label.data(),
                               line.dashed ? " (est.)" : "", line.y[i]);
        }
        for (const PlotLine& line : options.overlay) {
            const std::size_t n = std::min(line.t.size(), line.y.size());
            if (n == 0) continue;
            std::size_t i = std::min(lower_index(line.t.first(n), mouse_t), n - 1);
            if (i > 0 && std::abs(line.t[i - 1] - mouse_t) < std::abs(line.t[i] - mouse_t)) --i;
            ImGui::TextColored(as_vec4(line.colour), "%.*s %.*s %.4g",
                               static_cast<int>(options.overlay_label.size()),
                               options.overlay_label.data(), static_cast<int>(line.label.size()),
                               line.label.data(), line.y[i]);
        }
        ImGui::EndTooltip();
    }
    ImGui::PopID();
}

void event_raster(const char* id, ImVec2 size, TimeWindow& window, std::span<const RasterRow> rows,
                  std::string_view title) {
    ImGui::PushID(id);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const Area area =
        reserve("##raster", size, title.empty() ? 0.0f : ImGui::GetTextLineHeight() + 2.0f);
    handle_time_input(window, area);
    const ImRect& outer = area.outer;
    const ImRect& body = area.body;
    const bool hovered = area.hovered;
    if (!title.empty())
        dl->AddText(ImVec2(outer.Min.x + 2.0f, outer.Min.y), text_colour(), title.data(),
                    title.data() + title.size());

    const double t0 = window.begin(), t1 = window.end;
    dl->AddRectFilled(body.Min, body.Max, IM_COL32(0, 0, 0, 60));
    draw_time_axis(dl, body, t0, t1);
    dl->AddRect(body.Min, body.Max, frame_colour());
    const float row_h =
        rows.empty() ? body.GetHeight() : body.GetHeight() / static_cast<float>(rows.size());
    const double sx = body.GetWidth() / (t1 - t0);
    dl->PushClipRect(ImVec2(outer.Min.x, body.Min.y), body.Max, true);
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const RasterRow& row = rows[r];
        const float top = body.Min.y + row_h * static_cast<float>(r);
        const ImVec2 ts =
            ImGui::CalcTextSize(row.label.data(), row.label.data() + row.label.size());
        dl->AddText(ImVec2(body.Min.x - ts.x - 4.0f, top + (row_h - ts.y) * 0.5f), row.colour,
                    row.label.data(), row.label.data() + row.label.size());
        const float a = top + row_h * 0.15f, b = top + row_h * 0.85f;
        float last_x = -1.0f;
        for (std::size_t i = lower_index(row.times, t0); i < row.times.size() && row.times[i] <= t1;
             ++i) {
            const float x = body.Min.x + static_cast<float>((row.times[i] - t0) * sx);
            if (x - last_x < 1.0f) continue;  // one tick per pixel is all a screen can show
            ImU32 colour = row.colour;
            if (i < row.weights.size()) {
                const double w = std::clamp(row.weights[i], 0.0, 1.0);
                colour = (colour & ~IM_COL32_A_MASK) |
                         (static_cast<ImU32>(40 + 215 * w) << IM_COL32_A_SHIFT);
            }
            dl->AddLine(ImVec2(x, a), ImVec2(x, b), colour, 1.0f);
            last_x = x;
        }
    }
    dl->PopClipRect();

    if (hovered && !rows.empty()) {
        const ImVec2 mouse = ImGui::GetIO().MousePos;
        const std::size_t r =
            std::min(rows.size() - 1,
                     static_cast<std::size_t>(std::max(0.0f, (mouse.y - body.Min.y) / row_h)));
        const double mouse_t = t0 + (mouse.x - body.Min.x) / sx;
        const auto& times = rows[r].times;
        ImGui::BeginTooltip();
        ImGui::TextColored(as_vec4(rows[r].colour), "%.*s", static_cast<int>(rows[r].label.size()),
                           rows[r].label.data());
        if (times.empty()) {
            ImGui::TextUnformatted("no events");
        } else {
            std::size_t i = std::min(lower_index(times, mouse_t), times.size() - 1);
            if (i > 0 && std::abs(times[i - 1] - mouse_t) < std::abs(times[i] - mouse_t)) --i;
            ImGui::Text("event at %.2f s", times[i]);
            if (i > 0) ImGui::Text("%.2f s after the previous", times[i] - times[i - 1]);
        }
        ImGui::EndTooltip();
    }
    ImGui::PopID();
}

}  // namespace shoal
