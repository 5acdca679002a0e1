// What a recorder sees of a run: the missions the world runs under and its samples, called from
// the thread that steps the world (the Runner's, or run_mission's caller). An observer copies
// what it needs and returns: the world changes as soon as it does. Used by record/ (MCAP).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

enum class MissionChange {
    start,    // the first mission, world made from it
    edit,     // an accepted live edit: the world is kept, the model rebuilt
    replace,  // a new mission: the world starts over
    reset,    // the same mission, the world starts over
};

class RunObserver {
  public:
    virtual ~RunObserver() = default;
    // After the change took effect: `world` is the state the next step starts from (step and t
    // say where the edit went in), `revision` the mission revision from now on.
    virtual void on_mission(MissionChange change, const Mission& mission, std::uint64_t revision,
                            const WorldState& world) = 0;
    // After every integration step (world.sampled says whether it took a sample; world.status
    // whether it ended the run). Cheap to ignore: most steps take no sample.
    virtual void on_step(const Model& model, const WorldState& world) = 0;
};

// Several observers as one, called in the order added (a recorder and a Foxglove bridge).
class RunObservers final : public RunObserver {
  public:
    void add(RunObserver* o) { list_.push_back(o); }
    bool empty() const { return list_.empty(); }
    void on_mission(MissionChange change, const Mission& mission, std::uint64_t revision,
                    const WorldState& world) override {
        for (RunObserver* o : list_) o->on_mission(change, mission, revision, world);
    }
    void on_step(const Model& model, const WorldState& world) override {
        for (RunObserver* o : list_) o->on_step(model, world);
    }

  private:
    std::vector<RunObserver*> list_;
};

}  // namespace shoal
