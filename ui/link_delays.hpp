// The delay of each live link as the channel evaluates it (sim/engine/channel.hpp): the global
// model, or a link's own override. The formation view and the 3-D view time the flash of an
// event message crossing a link with it.
#pragma once

#include <map>
#include <optional>
#include <utility>

#include "sim/engine/channel.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

class LinkDelays {
  public:
    void rebuild(const Mission& m) {
        global_.emplace(m.channel.delay);
        overrides_.clear();
        for (const LinkSpec& l : m.channel.links) {
            if (l.delay) overrides_.emplace(std::pair(l.to - 1, l.from - 1), DelayModel(*l.delay));
        }
    }
    // 0-based followers; from = -1: the leader.
    double operator()(int to, int from, double t_send, double range) const {
        const auto it = overrides_.find({to, from});
        return it != overrides_.end() ? it->second(t_send, range) : (*global_)(t_send, range);
    }

  private:
    std::optional<DelayModel> global_;
    std::map<std::pair<int, int>, DelayModel> overrides_;
};

}  // namespace shoal
