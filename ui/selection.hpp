// The followers the operator picked out of a fleet (at most kMaxSelected): the plots draw them
// beside the fleet band, the formation view rings them and draws their links and trails, the
// tables mark them. View state, not mission state: any panel may change it, and nothing of it
// reaches the runner.
#pragma once

#include <cstdint>
#include <vector>

namespace shoal {

inline constexpr int kMaxSelected = 8;
// Fleets up to this size are drawn whole: one line per follower in every plot, every label.
inline constexpr int kFewFollowers = 8;

class Selection {
  public:
    const std::vector<int>& followers() const { return followers_; }  // in the order picked
    bool contains(int follower) const;
    int place(int follower) const;  // its index in followers(), or -1
    bool empty() const { return followers_.empty(); }
    // Adds `follower` (the oldest pick drops out when kMaxSelected are picked), or removes it.
    void toggle(int follower);
    void only(int follower);               // the selection becomes this one follower
    void set(std::vector<int> followers);  // the first kMaxSelected distinct ones
    void clear();
    // Drops followers a smaller fleet no longer has.
    void fit(int followers);
    std::uint64_t serial() const { return serial_; }  // bumps at every change

  private:
    std::vector<int> followers_;
    std::uint64_t serial_ = 0;
};

}  // namespace shoal
