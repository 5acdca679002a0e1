// The world's state is declared once (visit_state, sim/engine/world.hpp): what is declared is
// hashed (so every recorded sample's state hash, which replay --verify compares, covers it), and
// what make_world does not set starts at its shape's zero. A member left out of the declaration
// would be neither.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {
namespace {

// Changes the target-th declared member and nothing else; lists every name it passes.
struct Perturb {
    int target = -1;
    int index = 0;
    std::vector<std::string> names;

    template <class T>
    void field(const char* name, T& x) {
        names.emplace_back(name);
        if (index++ == target) bump(x);
    }
    template <class T>
    requires std::is_arithmetic_v<T>
    void bump(T& x) { x += 1; }
    void bump(RunStatus& x) {
        x = x == RunStatus::running ? RunStatus::finished : RunStatus::running;
    }
    template <class T>
    void bump(std::vector<T>& x) {
        if (x.empty())
            x.push_back(T{1});
        else
            x[0] += 1;
    }
    void bump(Mat5X& x) { x(0, 0) += 1; }
    void bump(Vec5& x) { x(0) += 1; }
    void bump(Eigen::ArrayXd& x) { x(0) += 1; }
    void bump(Messages& m) { m.records.capacity += 1; }
    void bump(std::mt19937_64& x) { x.discard(1); }
};

// Every declared member's zero shape, for the members make_world does not start otherwise.
struct Shapes {
    int n;
    bool ok = true;
    std::string wrong;
    template <class T>
    void field(const char* name, const T& x) {
        if constexpr (std::is_same_v<T, Mat5X>) check(name, x.rows() == 5 && x.cols() == n);
        if constexpr (std::is_same_v<T, Eigen::ArrayXd>) check(name, x.size() == 5 * n);
        if constexpr (std::is_same_v<T, std::vector<double>> ||
                      std::is_same_v<T, std::vector<long>>)
            check(name, x.size() == std::size_t(n));
    }
    void check(const char* name, bool fine) {
        if (!fine && ok) ok = false, wrong = name;
    }
};

WorldState paper_world_after(double seconds, const Model& m) {
    WorldState s = make_world(m);
    while (s.t < seconds && s.status == RunStatus::running) step(m, s);
    return s;
}

TEST(WorldState, EveryDeclaredMemberIsHashedAndNothingElse) {
    Mission mi = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    const auto model = make_model(mi);
    WorldState s = paper_world_after(3.0, *model);  // events, messages and sums under way
    const std::uint64_t original = state_hash(s);
    Perturb list;
    visit_state(s, list);
    ASSERT_GE(list.names.size(), 30u);
    EXPECT_EQ(std::set<std::string>(list.names.begin(), list.names.end()).size(), list.names.size())
        << "every member is declared once";
    for (int k = 0; k < int(list.names.size()); ++k) {
        WorldState changed = s;
        Perturb p{.target = k};
        visit_state(changed, p);
        EXPECT_NE(state_hash(changed), original) << list.names[k] << " is declared but not hashed";
    }
    // Not state: the time (the step times h), the sample record, the step's work.
    WorldState derived = s;
    derived.t += 1.0;
    derived.sample.eta(0, 0) += 1.0;
    derived.work.tau(0, 0) += 1.0;
    EXPECT_EQ(state_hash(derived), original);
}

TEST(WorldState, MakeWorldShapesEveryDeclaredMember) {
    Mission mi = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    const auto model = make_model(mi);
    const WorldState s = make_world(*model);
    Shapes shapes{.n = model->n};
    visit_state(s, shapes);
    EXPECT_TRUE(shapes.ok) << shapes.wrong << " does not have its shape after make_world";
}

}  // namespace
}  // namespace shoal
