#include "sim/live/world_rebind.hpp"

#include <Eigen/Core>

#include "sim/engine/vehicle.hpp"

namespace shoal {

std::unique_ptr<Model> rebind_to_mission(const Model& old, const Mission& m, int threads,
                                         WorldState& world) {
    auto model = remake_model(old, m, threads);
    rebind_world(old, *model, world);
    // A switched or retuned linear observer continues from the current estimate.
    const Mission& before = old.mission;
    const int n = model->n;
    const Mat5X v = earth_velocities(world.eta, world.nu);
    const Eigen::Map<const Eigen::ArrayXd> v_flat(v.data(), 5 * n);
    if (m.observers.disturbance != before.observers.disturbance ||
        m.linear_do.bandwidth != before.linear_do.bandwidth) {
        world.linear_do.z = world.d_hat - m.linear_do.bandwidth * v_flat;
    }
    if (m.observers.disturbance != before.observers.disturbance) {
        world.eso.z1 = v_flat;
        world.eso.z2 = world.d_hat;
        Mat5X f = v - world.E;
        const Eigen::Map<const Eigen::ArrayXd> f_flat(f.data(), 5 * n);
        world.fxtdo.f_hat = f_flat;
        world.fxtdo.f_prev = f_flat;
        world.f_filtered = f_flat;
        world.fxtdo.d_hat = world.d_hat;
    }
    if (world.status == RunStatus::finished && world.step < model->total_steps)
        world.status = RunStatus::running;
    if (world.status == RunStatus::running && world.step >= model->total_steps)
        world.status = RunStatus::finished;
    return model;
}

}  // namespace shoal
