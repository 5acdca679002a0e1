// The article's comparison observers (Section 4, Figs. 3-4), estimating the same lumped d_i of
// p'' = U + d as the FxTDO, from the measured velocity v = p' and the applied U. Both are
// linear and discretised with explicit Euler; docs/baselines.md gives their equations.
#pragma once

#include <Eigen/Dense>

namespace shoal {

// DO: d^ = z + l v,  z' = -l (d^ + U), so that d^' = l (d - d^): a first-order lag of bandwidth l.
struct LinearDoState {
    Eigen::ArrayXd z;
};
LinearDoState make_linear_do_state(double l,
                                   const Eigen::Ref<const Eigen::ArrayXd>& v0);  // d^_0 = 0
Eigen::ArrayXd linear_do_estimate(double l, const LinearDoState& s,
                                  const Eigen::Ref<const Eigen::ArrayXd>& v);
void linear_do_step(double l, double h, const Eigen::Ref<const Eigen::ArrayXd>& d_hat,
                    const Eigen::Ref<const Eigen::ArrayXd>& U, LinearDoState& s);

// ESO: z1 ~ v, z2 ~ d;  e = z1 - v,  z1' = z2 + U - 2 w e,  z2' = -w^2 e  (both poles at -w).
struct EsoState {
    Eigen::ArrayXd z1, z2;
};
EsoState make_eso_state(const Eigen::Ref<const Eigen::ArrayXd>& v0);  // z1 = v0, z2 = d^ = 0
void eso_step(double w, double h, const Eigen::Ref<const Eigen::ArrayXd>& v,
              const Eigen::Ref<const Eigen::ArrayXd>& U, EsoState& s);

}  // namespace shoal
