// The acoustic modem (docs/modelling.md, "Acoustic channel"): on top of the acoustic delay
// range / c + processing, a maximum range, a range-dependent packet error (a logistic curve, or
// the passive sonar equation with Thorp's absorption), packets that last packet_bits / bit_rate,
// collisions of overlapping arrivals, half duplex, and optional TDMA. Each sender's messages of
// one sampling period go out as one packet (in its TDMA slot, if any); each directed pair of
// vehicles that carries a link has a fate per transmission, decided when the transmission goes out
// (serially, once per sample, from the positions of that sample), and per-pair statistics.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

struct LinkSet;
struct SendRecords;

// What happened to one transmission on one pair. 0 is "delivered", so that a pair with no record
// (after a live edit) loses nothing it would not have lost before.
enum AcousticFate : std::uint8_t {
    kDelivered = 0,
    kLostRange = 1,
    kLostCollision = 2,
    kLostRandom = 3,
};

// Per directed pair, over the run: packets sent on it and what became of them.
struct LinkStats {
    long sent = 0, delivered = 0, lost_range = 0, lost_collision = 0, lost_random = 0;
    friend bool operator==(const LinkStats&, const LinkStats&) = default;
};

struct AcousticModel {
    bool enabled = false;
    AcousticSpec spec;
    double duration = 0.0;  // packet_bits / bit_rate, s
    double max_range = std::numeric_limits<double>::infinity();
    double sound_speed = 1500.0;
    double T = 0.5;
    double noise_db = 0.0;    // NL(f) + 10 log10(B), dB re 1 uPa
    double absorption = 0.0;  // Thorp's alpha(f), dB/m
    std::uint64_t seed = 0;   // the pairs' random streams
    int n = 0;                // followers; vehicle n is the leader
    // Directed vehicle pairs carrying any link, sorted by (to, from): followers 0..n-1, the
    // leader n. Pairs [first[i], first[i + 1]) are the ones follower i receives on.
    std::vector<int> pair_from, pair_to, first;
    std::vector<int> pair_of[3];  // per message kind 1-3, per link of its LinkSet: its pair
    std::vector<char> transmits;  // per vehicle: has a pair to send on

    std::size_t pairs() const { return pair_from.size(); }
    // The probability that a packet is lost at random over `range` m (packet_error).
    double packet_error(double range) const;
    // When sender `vehicle`'s messages of sample `sample` go out, after the sample (its TDMA
    // slot, or 0), and the sample whose period that falls in (its transmission's window).
    double send_offset(int vehicle, long sample) const;
    long window_of(int vehicle, long sample) const;
};

// The pairs and the compiled parameters; disabled unless channel.acoustic.enabled.
AcousticModel make_acoustic(const Mission& mission, int n, double T, const LinkSet& leader_links,
                            const LinkSet& state_links, const LinkSet& event_links);

// The sender of link l of a LinkSet as a vehicle: a follower, or n for the leader.
int link_vehicle(const LinkSet& links, std::size_t l, int n);

// Decides every pair's fate for the transmissions that go out in the period of `sample` (its send
// record already holds the positions), and counts them in `stats`.
void decide_transmissions(const AcousticModel& a, SendRecords& r, std::vector<LinkStats>& stats,
                          long sample);

// Whether link l of message kind `kind` lost the message of sample `sample` (false while its
// transmission has not gone out yet: its fate is decided then).
bool acoustic_lost(const AcousticModel& a, const LinkSet& links, int kind, const SendRecords& r,
                   std::size_t l, long sample);

}  // namespace shoal
