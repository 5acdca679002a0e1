#include "sim/report/timeseries.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "sim/engine/model.hpp"

namespace shoal {

namespace {

// printf's %.<precision>g (std::to_chars is specified as printf in the C locale), without the
// stream's per-value cost: at 1000 followers a row is 56 000 values.
void append(std::string& out, double x, int precision) {
    if (std::isnan(x)) {
        out += "nan";
        return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, precision);
    out.append(buf, r.ptr);
}

bool leader(const SampleSeries& s) {
    return s.scope == SeriesScope::leader;
}

}  // namespace

SeriesSelection default_selection(int followers) {
    SeriesSelection s;
    for (const SampleSeries& series : sample_series()) {
        if (series.csv != nullptr) s.series.push_back(&series);
    }
    for (int i = 0; i < followers; ++i) s.followers.push_back(i);
    return s;
}

std::vector<const SampleSeries*> parse_series(std::string_view list) {
    std::vector<char> chosen(sample_series().size(), 0);
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string_view name = list.substr(start, comma - start);
        start = comma + 1;
        if (name.empty()) continue;
        const SampleSeries* s = find_series(name);
        if (s == nullptr) {
            std::string known;
            for (const SampleSeries& k : sample_series())
                known += (known.empty() ? "" : ", ") + std::string(k.name);
            throw std::invalid_argument("unknown series '" + std::string(name) +
                                        "'; known: " + known);
        }
        chosen[static_cast<std::size_t>(s - sample_series().data())] = 1;
    }
    std::vector<const SampleSeries*> out;
    for (std::size_t k = 0; k < chosen.size(); ++k) {
        if (chosen[k]) out.push_back(&sample_series()[k]);
    }
    if (out.empty()) throw std::invalid_argument("no series named; known: see docs/api.md");
    return out;
}

const char* file_name(const SampleSeries& s) {
    return s.csv != nullptr ? s.csv : s.name;
}

TimeseriesCsv::TimeseriesCsv(std::ostream& out, CsvLayout layout, SeriesSelection selection)
    : out_(out), layout_(layout), selection_(std::move(selection)) {}

void TimeseriesCsv::begin(const Model& m) {
    model_ = &m;
    names_.clear();
    for (const int i : selection_.followers) {
        names_.push_back(m.mission.vehicles.followers[static_cast<std::size_t>(i)].name);
    }
    if (layout_ == CsvLayout::tidy) {
        out_ << "t,vehicle,quantity,component,value\n";
        return;
    }
    // The leader's series first, then one block of every follower series per follower.
    std::string h = "t";
    for (const SampleSeries* s : selection_.series) {
        if (!leader(*s)) continue;
        for (int k = 0; k < s->width; ++k)
            h += std::string(",") + file_name(*s) + "_" + kAxisNames[k];
    }
    for (const std::string& name : names_) {
        for (const SampleSeries* s : selection_.series) {
            if (leader(*s)) continue;
            if (s->width == 1) {
                h += "," + name + "_" + file_name(*s);
                continue;
            }
            for (int k = 0; k < s->width; ++k)
                h += "," + name + "_" + file_name(*s) + "_" + kAxisNames[k];
        }
    }
    out_ << h << '\n';
}

void TimeseriesCsv::add(const SampleRecord& r) {
    const SeriesFrame frame = sample_frame(r, &model_->offsets);
    double values[5];
    row_.clear();
    if (layout_ == CsvLayout::wide) {
        append(row_, r.t, 6);
        for (const SampleSeries* s : selection_.series) {
            if (!leader(*s)) continue;
            s->read(frame, 0, values);
            for (int k = 0; k < s->width; ++k) row_ += ',', append(row_, values[k], 9);
        }
        for (const int i : selection_.followers) {
            for (const SampleSeries* s : selection_.series) {
                if (leader(*s)) continue;
                s->read(frame, i, values);
                for (int k = 0; k < s->width; ++k) row_ += ',', append(row_, values[k], 9);
            }
        }
        row_ += '\n';
    } else {
        std::string t;
        append(t, r.t, 6);
        const auto put = [&](const std::string& vehicle, const SampleSeries& s) {
            for (int k = 0; k < s.width; ++k) {
                row_ += t;
                row_ += ',';
                row_ += vehicle;
                row_ += ',';
                row_ += s.name;
                row_ += ',';
                if (s.width > 1) row_ += kAxisNames[k];
                row_ += ',';
                append(row_, values[k], 9);
                row_ += '\n';
            }
        };
        for (const SampleSeries* s : selection_.series) {
            if (!leader(*s)) continue;
            s->read(frame, 0, values);
            put("leader", *s);
        }
        for (std::size_t j = 0; j < selection_.followers.size(); ++j) {
            for (const SampleSeries* s : selection_.series) {
                if (leader(*s)) continue;
                s->read(frame, selection_.followers[j], values);
                put(names_[j], *s);
            }
        }
    }
    out_.write(row_.data(), static_cast<std::streamsize>(row_.size()));
}

void TimeseriesCsv::finish() {
    out_.flush();
}

}  // namespace shoal
