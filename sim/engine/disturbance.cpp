#include "sim/engine/disturbance.hpp"

namespace shoal {

DisturbanceProfile::DisturbanceProfile(const DisturbanceSpec& spec) {
    for (int k = 0; k < 5; ++k) {
        for (const auto& seg : spec.dofs[k])
            dofs_[k].push_back({seg.until, TimeExpression(seg.expression)});
    }
}

Vec5 DisturbanceProfile::operator()(double t) const {
    Vec5 d = Vec5::Zero();
    for (int k = 0; k < 5; ++k) {
        for (const auto& seg : dofs_[k]) {
            if (t <= seg.until) {  // segment covers (previous until, until]
                d(k) = seg.expression(t);
                break;
            }
        }
    }
    return d;
}

}  // namespace shoal
