#include "ui/selection.hpp"

#include <algorithm>

namespace shoal {

bool Selection::contains(int follower) const {
    return std::find(followers_.begin(), followers_.end(), follower) != followers_.end();
}

int Selection::place(int follower) const {
    const auto it = std::find(followers_.begin(), followers_.end(), follower);
    return it == followers_.end() ? -1 : static_cast<int>(it - followers_.begin());
}

void Selection::toggle(int follower) {
    const auto it = std::find(followers_.begin(), followers_.end(), follower);
    if (it != followers_.end()) {
        followers_.erase(it);
    } else {
        if (static_cast<int>(followers_.size()) >= kMaxSelected)
            followers_.erase(followers_.begin());
        followers_.push_back(follower);
    }
    ++serial_;
}

void Selection::only(int follower) {
    set({follower});
}

void Selection::set(std::vector<int> followers) {
    std::vector<int> picked;
    for (const int f : followers) {
        if (f < 0 || std::find(picked.begin(), picked.end(), f) != picked.end()) continue;
        picked.push_back(f);
        if (static_cast<int>(picked.size()) == kMaxSelected) break;
    }
    if (picked == followers_) return;
    followers_ = std::move(picked);
    ++serial_;
}

void Selection::clear() {
    set({});
}

void Selection::fit(int followers) {
    const auto size = followers_.size();
    std::erase_if(followers_, [&](int f) { return f >= followers; });
    if (followers_.size() != size) ++serial_;
}

}  // namespace shoal
