#include "control/linear_observers.hpp"

namespace shoal {

LinearDoState make_linear_do_state(double l, const Eigen::Ref<const Eigen::ArrayXd>& v0) {
    return {-l * v0};
}

Eigen::ArrayXd linear_do_estimate(double l, const LinearDoState& s,
                                  const Eigen::Ref<const Eigen::ArrayXd>& v) {
    return s.z + l * v;
}

void linear_do_step(double l, double h, const Eigen::Ref<const Eigen::ArrayXd>& d_hat,
                    const Eigen::Ref<const Eigen::ArrayXd>& U, LinearDoState& s) {
    s.z -= h * l * (d_hat + U);
}

EsoState make_eso_state(const Eigen::Ref<const Eigen::ArrayXd>& v0) {
    return {v0, Eigen::ArrayXd::Zero(v0.size())};
}

void eso_step(double w, double h, const Eigen::Ref<const Eigen::ArrayXd>& v,
              const Eigen::Ref<const Eigen::ArrayXd>& U, EsoState& s) {
    const Eigen::ArrayXd e = s.z1 - v;
    s.z1 += h * (s.z2 + U - 2.0 * w * e);
    s.z2 -= h * w * w * e;
}

}  // namespace shoal
