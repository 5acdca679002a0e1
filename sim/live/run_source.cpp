#include "sim/live/run_source.hpp"

#include <algorithm>
#include <stdexcept>

namespace shoal {

namespace {

// The width of a history series' block in a row of n followers.
Eigen::Index block_width(const SampleSeries& s, Eigen::Index n) {
    return s.scope == SeriesScope::follower ? s.width * n : s.width;
}

}  // namespace

const std::vector<std::string>& RunSource::series_names() {
    return history_series_names();
}

HistoryRow history_row(const SampleRecord& r, const Mat5X& offsets) {
    const Eigen::Index n = r.eta.cols();
    HistoryRow row;
    row.t = r.t;
    const SeriesFrame frame = sample_frame(r, &offsets);
    for (const SampleSeries& s : sample_series()) {
        if (!s.history) continue;
        const std::size_t at = row.values.size();
        row.values.resize(at + static_cast<std::size_t>(block_width(s, n)));
        if (s.scope == SeriesScope::leader) {
            s.read(frame, 0, row.values.data() + at);
            continue;
        }
        for (Eigen::Index i = 0; i < n; ++i)
            s.read(frame, i, row.values.data() + at + static_cast<std::size_t>(i * s.width));
    }
    return row;
}

std::vector<std::string> history_columns(const std::string& series,
                                         const std::vector<std::string>& names,
                                         const std::vector<int>* followers) {
    const SampleSeries* s = find_series(series);
    if (s == nullptr || !s->history) throw std::out_of_range("unknown series '" + series + "'");
    std::vector<std::string> cols;
    if (s->scope == SeriesScope::leader) {
        for (int k = 0; k < s->width; ++k)
            cols.push_back(std::string(s->name) + "_" + kAxisNames[k]);
        return cols;
    }
    const auto column_names = [&](const std::string& f) {
        if (s->width == 1) {
            cols.push_back(f);
            return;
        }
        for (int k = 0; k < s->width; ++k) cols.push_back(f + "_" + kAxisNames[k]);
    };
    if (followers == nullptr) {
        for (const auto& f : names) column_names(f);
    } else {
        for (const int i : *followers) {
            if (i >= 0 && static_cast<std::size_t>(i) < names.size())
                column_names(names[static_cast<std::size_t>(i)]);
        }
    }
    return cols;
}

HistorySelection::HistorySelection(const std::vector<std::string>& series, Eigen::Index n,
                                   const std::vector<int>* followers) {
    for (const auto& name : series.empty() ? RunSource::series_names() : series) {
        Eigen::Index offset = 0;
        const SampleSeries* found = nullptr;
        for (const SampleSeries& s : sample_series()) {
            if (!s.history) continue;
            if (name == s.name) {
                found = &s;
                break;
            }
            offset += block_width(s, n);
        }
        if (found == nullptr) throw std::out_of_range("unknown series '" + name + "'");
        if (found->scope == SeriesScope::leader || followers == nullptr) {
            ranges_.emplace_back(offset, block_width(*found, n));
            continue;
        }
        for (const int i : *followers) {
            if (i >= 0 && i < n) ranges_.emplace_back(offset + i * found->width, found->width);
        }
    }
}

HistoryRow HistorySelection::operator()(const HistoryRow& stored) const {
    HistoryRow out{stored.t, {}};
    for (const auto& [offset, width] : ranges_) {
        out.values.insert(out.values.end(), stored.values.begin() + offset,
                          stored.values.begin() + offset + width);
    }
    return out;
}

}  // namespace shoal
