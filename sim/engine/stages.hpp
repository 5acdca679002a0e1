// The stages of one world step (docs/scenario.md sections 2-6 and 9), in the order `step` runs
// them. Each works over all followers (or all links) of the struct-of-arrays state; the heavy
// ones run over the fixed blocks of sim/engine/parallel.hpp on the model's threads. Stages that
// draw from the state's RNG (measurement and disturbance noise) draw serially, in follower order.
#pragma once

#include "sim/engine/world.hpp"

namespace shoal {

// What every stage of one step shares.
struct StepContext {
    const Model& m;
    WorldState& s;
    long k;    // step index
    double t;  // its time
    bool is_sample;
    LeaderState leader;  // p_0, v_0, U_0 at t
};

// Messages due by this step move to their receivers (newest-sent wins).
void stage_deliver(StepContext& c);
// True eta and eta' with the measurement noise; the leader's (noisy) state; d = p'' - U.
void stage_measure(StepContext& c);
// d^ from the active disturbance observer (FxTDO, eq. 16, with its input filter; DO; ESO).
void stage_disturbance_observer(StepContext& c);
// What each receiver holds of messages 1 and 2, propagated under `predict`.
void stage_receive(StepContext& c);
// delta, eps, consensus errors (eq. 27), surface terms (eq. 28), the candidate U (eq. 30).
void stage_consensus_control(StepContext& c);
// Interval sums; on a sample: the record, the trigger (eqs. 31-34) and the sends.
void stage_sample_trigger_send(StepContext& c);
// FxTSO (eqs. 19-20), the F and E integrators, the linear baselines.
void stage_leader_observer(StepContext& c);
// Per follower in one pass: tau = M^ J^-1 (U - J' nu) + C^ nu + D^ nu + g^ on board, then RK4
// over h with tau and the disturbance held per stage. The same pass keeps this step's v and U
// for the next step's d, and checks each block's divergence bounds once its motion is done.
void stage_plant(StepContext& c);
// Leaves status diverged, with the first offending follower and quantity. It reads the block
// checks of stage_plant, so it runs after it, before anything else changes the state.
bool stage_check_divergence(const Model& m, WorldState& s);

}  // namespace shoal
