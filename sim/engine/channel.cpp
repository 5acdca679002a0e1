#include "sim/engine/channel.hpp"

namespace shoal {

DelayModel::DelayModel(const DelaySpec& spec) : spec_(spec) {
    if (spec.model == DelaySpec::Model::expression) expression_.emplace(spec.expression);
}

double DelayModel::operator()(double t_send, double range) const {
    switch (spec_.model) {
        case DelaySpec::Model::constant:
            return spec_.value;
        case DelaySpec::Model::expression:
            return (*expression_)(t_send);
        case DelaySpec::Model::acoustic:
            return range / spec_.sound_speed + spec_.processing;
    }
    return spec_.value;
}

}  // namespace shoal
