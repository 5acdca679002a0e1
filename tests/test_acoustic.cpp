// The acoustic modem (docs/modelling.md, "Acoustic channel"): packet error against range (the
// sonar equation and the logistic curve), the maximum range, collisions of overlapping arrivals
// (both lost, or only the weaker), half duplex, TDMA slots, the per-link statistics, and the
// same results for any thread count. Geometry is set by hand, so each expected fate follows
// from the arrival intervals [offset + r / c, offset + r / c + bits / rate].
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "bench/fleet.hpp"
#include "sim/engine/acoustic.hpp"
#include "sim/engine/messages.hpp"
#include "sim/engine/model.hpp"
#include "sim/engine/world.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {
namespace {

// Three followers that all hear each other, and the leader heard by the first.
Mission three_followers() {
    Mission m = make_ring_fleet(3, 10, 8.0);
    m.topology = TopologySpec{};
    set_link_weight(m.topology, 0, kLeaderSender, 1.0);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (i != j) set_link_weight(m.topology, i, j, 1.0);
    m.channel.delay.model = DelaySpec::Model::acoustic;
    AcousticSpec& a = m.channel.acoustic;
    a.enabled = true;
    a.max_range = 150.0;
    a.packet_error = PacketErrorModel::none;
    a.bit_rate = 1000.0;
    a.packet_bits = 100;  // 0.1 s
    a.half_duplex = false;
    return m;
}

// The fates of one period's transmissions with the vehicles at `x` (followers, then the leader),
// on the line y = z = 0.
struct Window {
    std::unique_ptr<Model> model;
    SendRecords r;
    std::vector<LinkStats> stats;
    std::uint8_t fate(int from, int to) const {
        const AcousticModel& a = model->acoustic;
        for (std::size_t p = 0; p < a.pairs(); ++p)
            if (a.pair_from[p] == from && a.pair_to[p] == to) return r.fate[p];
        ADD_FAILURE() << "no pair " << from << " -> " << to;
        return 255;
    }
};

Window decide(const Mission& m, const std::vector<double>& x) {
    Window w;
    w.model = make_model(m);
    const AcousticModel& a = w.model->acoustic;
    w.r.capacity = 8;
    w.r.positions = Eigen::Matrix3Xd::Zero(3, 8 * (a.n + 1));
    for (int v = 0; v <= a.n; ++v) w.r.positions(0, v) = x[std::size_t(v)];
    w.r.fate.assign(8 * a.pairs(), kDelivered);
    w.stats.assign(a.pairs(), LinkStats{});
    decide_transmissions(a, w.r, w.stats, 0);
    return w;
}

TEST(AcousticModem, PacketErrorGrowsWithRange) {
    Mission m = three_followers();
    m.channel.acoustic.packet_error = PacketErrorModel::sonar;
    m.channel.acoustic.bit_rate = 5000;
    m.channel.acoustic.packet_bits = 256;
    const auto model = make_model(m);
    const AcousticModel& a = model->acoustic;
    // WHOI Micro-Modem figures: SL 185 dB, 25 kHz (Thorp: 6.1 dB/km), 5 kHz band, noise of
    // shipping 0.5 and wind 5 m/s (38.6 dB re 1 uPa^2/Hz): SNR about 58 dB at 1 km.
    EXPECT_NEAR(a.absorption * 1000, 6.1, 0.05);
    std::printf("sonar PER:");
    double previous = 0;
    for (double r : {100.0, 1000.0, 4000.0, 6000.0, 7000.0, 8000.0, 10000.0}) {
        const double per = a.packet_error(r);
        std::printf(" %.0f m %.3g", r, per);
        EXPECT_GE(per, previous) << r;
        previous = per;
    }
    std::printf("\n");
    EXPECT_LT(a.packet_error(1000), 1e-9);
    EXPECT_GT(a.packet_error(10000), 0.99);
    m.channel.acoustic.packet_error = PacketErrorModel::logistic;
    m.channel.acoustic.range_50 = 120;
    m.channel.acoustic.width = 10;
    const auto logistic = make_model(m);
    EXPECT_DOUBLE_EQ(logistic->acoustic.packet_error(120), 0.5);
    EXPECT_NEAR(logistic->acoustic.packet_error(150), 1 / (1 + std::exp(-3.0)), 1e-15);
}

TEST(AcousticModem, BeyondTheRangeNothingArrives) {
    // Followers at 0, 100 and 300 m; the leader at 10 m; no collisions, to see the range alone.
    Mission m = three_followers();
    m.channel.acoustic.collisions = CollisionRule::none;
    const Window w = decide(m, {0, 100, 300, 10});
    EXPECT_EQ(w.fate(3, 0), kDelivered) << "the leader, 10 m off";
    EXPECT_EQ(w.fate(1, 0), kDelivered) << "100 m";
    EXPECT_EQ(w.fate(2, 0), kLostRange) << "300 m > 150 m";
    EXPECT_EQ(w.fate(0, 2), kLostRange);
    EXPECT_EQ(w.fate(2, 1), kLostRange) << "200 m";
    EXPECT_EQ(w.stats[0].sent, 1);
}

TEST(AcousticModem, OverlappingArrivalsCollideOrOnlyTheWeakerIsLost) {
    // No TDMA: every packet leaves at the sample. At AUV2 (x = 100) the packets of AUV1 (100 m,
    // arriving over [0.0667, 0.1667] s) and AUV3 (20 m, [0.0133, 0.1133] s) overlap.
    Mission m = three_followers();
    const std::vector<double> x = {0, 100, 120, -1000};  // the leader out of everyone's range
    const Window both = decide(m, x);
    EXPECT_EQ(both.fate(0, 1), kLostCollision);
    EXPECT_EQ(both.fate(2, 1), kLostCollision);
    m.channel.acoustic.collisions = CollisionRule::weaker;
    const Window weaker = decide(m, x);
    EXPECT_EQ(weaker.fate(0, 1), kLostCollision) << "the farther (weaker) one";
    EXPECT_EQ(weaker.fate(2, 1), kDelivered) << "the nearer one is captured";
    m.channel.acoustic.collisions = CollisionRule::none;
    EXPECT_EQ(decide(m, x).fate(0, 1), kDelivered);
    // Sent at one instant, two packets of 0.1 s overlap wherever both are heard: arrival times
    // within 150 m differ by at most 0.1 s. Out of AUV2's hearing, AUV3 does not interfere.
    EXPECT_EQ(decide(three_followers(), {0, 100, 260, -1000}).fate(0, 1), kDelivered);
}

TEST(AcousticModem, NoReceptionWhileTransmitting) {
    Mission m = three_followers();
    m.channel.acoustic.collisions = CollisionRule::none;
    m.channel.acoustic.half_duplex = true;
    // AUV1's packet reaches AUV2 (40 m) at 0.027 s, while AUV2 sends its own over [0, 0.1].
    const Window w = decide(m, {0, 40, 1000, -1000});
    EXPECT_EQ(w.fate(0, 1), kLostCollision);
    EXPECT_EQ(w.fate(1, 0), kLostCollision);
    // In TDMA slots of 0.2 s they take turns and both arrive.
    m.channel.acoustic.tdma_slots = 4;
    m.channel.acoustic.tdma_slot = 0.2;
    m.sampling.period = 1.0;
    const auto model = make_model(m);
    EXPECT_DOUBLE_EQ(model->acoustic.send_offset(3, 0), 0.0) << "the leader's slot is the first";
    EXPECT_DOUBLE_EQ(model->acoustic.send_offset(0, 0), 0.2);
    EXPECT_DOUBLE_EQ(model->acoustic.send_offset(2, 0), 0.6);
    const Window slotted = decide(m, {0, 40, 1000, -1000});
    EXPECT_EQ(slotted.fate(0, 1), kDelivered);
    EXPECT_EQ(slotted.fate(1, 0), kDelivered);
    EXPECT_EQ(slotted.stats[0].sent, 1);
}

TEST(AcousticModem, TdmaMessagesWaitForTheirSlotAndArriveAfterTheirLastBit) {
    // Slots of 0.3 s in a frame of 4 (1.2 s) against T = 0.5 s: AUV2's slot starts at 0.6 s.
    Mission m = three_followers();
    m.channel.acoustic.tdma_slots = 4;
    m.channel.acoustic.tdma_slot = 0.3;
    const auto model = make_model(m);
    const AcousticModel& a = model->acoustic;
    EXPECT_NEAR(a.send_offset(1, 0), 0.6, 1e-12);
    EXPECT_EQ(a.window_of(1, 0), 1) << "the period of sample 1 carries it";
    EXPECT_NEAR(a.send_offset(1, 1), 0.1, 1e-12);
    EXPECT_NEAR(a.send_offset(1, 2), 0.8, 1e-12) << "t = 1.0 s: the next slot is at 1.8 s";
    EXPECT_EQ(a.window_of(1, 2), 3);
}

Mission modem_fleet(int n) {
    // Slots 8 m apart: ring neighbours in a row are well within range_50 (25 m); the ring's step
    // from a row's end to the next row's start is past max_range (30 m).
    Mission m = make_ring_fleet(n, 10, 8.0);
    m.time.end = 6.0;
    m.channel.delay.model = DelaySpec::Model::acoustic;
    m.channel.delay.processing = 0.05;
    AcousticSpec& a = m.channel.acoustic;
    a.enabled = true;
    a.max_range = 30.0;
    a.packet_error = PacketErrorModel::logistic;
    a.range_50 = 25;
    a.width = 3;
    a.bit_rate = 2000;
    a.packet_bits = 200;
    a.collisions = CollisionRule::weaker;
    a.tdma_slots = 3;
    a.tdma_slot = 0.13;
    validate_mission(m);
    return m;
}

TEST(AcousticWorld, StatisticsAddUpAndDoNotDependOnTheThreads) {
    const Mission m = modem_fleet(150);
    std::uint64_t hashes[3];
    LinkStats totals[3];
    for (int threads : {1, 2, 3}) {
        const auto model = make_model(m, threads);
        WorldState s = make_world(*model);
        MetricsAccumulator acc(*model);
        while (s.status == RunStatus::running) {
            step(*model, s);
            if (s.sampled) acc.add(s.sample);
        }
        ASSERT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
        hashes[threads - 1] = state_hash(s);
        const RunMetrics r = acc.finish(s);
        totals[threads - 1] = r.channel_total;
        const LinkStats& t = r.channel_total;
        EXPECT_EQ(t.sent, t.delivered + t.lost_range + t.lost_collision + t.lost_random);
        if (threads == 1) {
            std::printf(
                "fleet-150 modem, 6 s: sent %ld delivered %ld range %ld collision %ld "
                "random %ld\n",
                t.sent, t.delivered, t.lost_range, t.lost_collision, t.lost_random);
            EXPECT_GT(t.lost_range, 0);
            EXPECT_GT(t.lost_collision, 0)
                << "three slots reused: j - 1 and j + 2 share one, and j + 13 is as near";
            EXPECT_GT(t.lost_random, 0);
            EXPECT_GT(t.delivered, 0);
        }
    }
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_EQ(hashes[0], hashes[2]);
    EXPECT_EQ(totals[0], totals[1]);
    EXPECT_EQ(totals[0], totals[2]);
}

// A TDMA frame longer than the sampling period: some transmissions go out in the next period,
// so a message's fate is not known when it is sent and its link expects it. Delivery remembers
// where each link's known-lost messages end: the world steps exactly as when every due step walks
// back to the message in use, and a link that hears nothing walks only its last few messages,
// however long it has heard nothing (else back to t = 0, at each due step).
TEST(AcousticWorld, DeliveryDoesNotWalkKnownLostMessagesAgain) {
    Mission m = modem_fleet(40);
    m.time.end = 40.0;
    m.channel.acoustic.tdma_slots = 5;  // a 0.65 s frame, past T = 0.5 s
    validate_mission(m);
    const auto model = make_model(m);
    WorldState memo = make_world(*model), walk = memo;
    auto links_of = [](WorldState& s) {
        return std::array{&s.messages.leader.links, &s.messages.state.links,
                          &s.messages.event.links};
    };
    while (memo.status == RunStatus::running) {
        for (auto* links : links_of(walk))
            for (Reception& rc : *links) rc.lost_until = 0;
        step(*model, memo);
        step(*model, walk);
        ASSERT_EQ(state_hash(memo), state_hash(walk)) << "t = " << memo.t;
    }
    ASSERT_EQ(memo.status, RunStatus::finished) << memo.divergence.describe(*model);
    const Messages& box = memo.messages;
    long deaf = 0, most_unknown = 0;
    auto check = [&](const LinkSet& links, int kind, const auto& mailbox) {
        for (std::size_t l = 0; l < links.size(); ++l) {
            const Reception& rc = mailbox.links[l];
            const int sender = links.sender[l];
            for (long q = rc.current + 1; q < rc.lost_until; ++q) {
                const long sample = mailbox.outbox.at(sender, q).sample;
                ASSERT_TRUE(acoustic_lost(model->acoustic, links, kind, box.records, l, sample))
                    << "kind " << kind << " link " << l << " message " << q;
            }
            if (rc.current == 0) ++deaf;
            const long sent = mailbox.outbox.next[std::size_t(sender)];
            most_unknown = std::max(most_unknown, sent - std::max(rc.current + 1, rc.lost_until));
        }
    };
    check(model->leader_links, 1, box.leader);
    check(model->state_links, 2, box.state);
    check(model->event_links, 3, box.event);
    std::printf("links that heard nothing since t = 0: %ld; most messages walked: %ld\n", deaf,
                most_unknown);
    EXPECT_GT(deaf, 0) << "the rows' ends are out of range";
    // Those sent since the link's last due step, a few periods' worth; not the 80 since t = 0.
    EXPECT_LE(most_unknown, 8);
}

TEST(AcousticMission, DefaultIsTodaysChannelAndBadSettingsAreRefused) {
    const Mission paper = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    EXPECT_FALSE(paper.channel.acoustic.enabled);
    const auto model = make_model(paper);
    EXPECT_FALSE(model->acoustic.enabled);
    EXPECT_TRUE(make_world(*model).messages.link_stats.empty());

    Mission m = modem_fleet(10);
    EXPECT_EQ(mission_from_json(mission_to_json(m)), m) << "round trip";
    auto refused_at = [](const Mission& bad) {
        try {
            validate_mission(bad);
        } catch (const MissionError& e) {
            return e.path();
        }
        return std::string("accepted");
    };
    Mission expr = m;
    expr.channel.delay.model = DelaySpec::Model::expression;
    EXPECT_EQ(refused_at(expr), "channel.delay.model");
    Mission open = m;
    open.channel.acoustic.max_range.reset();
    EXPECT_EQ(refused_at(open), "channel.acoustic.max_range");
    Mission short_slot = m;
    short_slot.channel.acoustic.tdma_slot = 0.1;  // 0.1 s packet + 0.02 s travel
    EXPECT_EQ(refused_at(short_slot), "channel.acoustic.tdma_slot");
    Mission long_packet = m;
    long_packet.channel.acoustic.tdma_slots = 0;
    long_packet.channel.acoustic.packet_bits = 1000;  // 0.5 s
    EXPECT_EQ(refused_at(long_packet), "channel.acoustic.packet_bits");
}

// channel.max_age: a link's newest message, once older than max_age, is no longer used (the link
// pulls nowhere, as before its first arrival) until a fresher one arrives.
TEST(MessageAge, AMessageOlderThanTheMaximumAgeIsNoLongerUsed) {
    Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    m.channel.delay.model = DelaySpec::Model::constant;
    m.channel.delay.value = 100.0;  // nothing sent after t = 0 arrives within the test
    m.channel.links.clear();
    auto usable_at = [&](std::optional<double> max_age, double t) {
        Mission mi = m;
        mi.channel.max_age = max_age;
        validate_mission(mi);
        const auto model = make_model(mi);
        WorldState s = make_world(*model);
        while (s.t < t - 1e-9) step(*model, s);
        long usable = 0, links = 0;
        for (const auto* box : {&s.messages.leader.links, &s.messages.state.links}) {
            for (const Reception& rc : *box) usable += rc.usable, ++links;
        }
        EXPECT_GT(links, 0);
        return std::pair{usable, links};
    };
    const auto [kept, links] = usable_at(std::nullopt, 5.0);
    EXPECT_EQ(kept, links) << "without max_age the t = 0 messages stay in use";
    EXPECT_EQ(usable_at(2.0, 1.0).first, links) << "younger than max_age: still used";
    EXPECT_EQ(usable_at(2.0, 5.0).first, 0) << "older than max_age: dropped";
}

// A fleet whose far followers are out of the modem's range: without max_age their t = 0 leader
// messages are extrapolated over an ever longer age (a^2 / 2 U_0) and the formation drifts off;
// with it they follow the leader through their neighbours.
TEST(MessageAgeMission, OutOfRangeFollowersStayInFormationOnlyWithAMaximumAge) {
    Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/ocean/modem-range.json");
    ASSERT_TRUE(m.channel.max_age);
    RunOptions o;
    o.t_end = 300.0;
    const RunResult with_age = run_mission(m, o);
    m.channel.max_age.reset();
    const RunResult without = run_mission(m, o);
    const double aged = with_age.metrics.steady[kFormationPosition];
    const double unaged = without.metrics.steady[kFormationPosition];
    std::printf(
        "worst steady formation error over [200, 300] s: %.3f m with max_age, %.3f m "
        "without\n",
        aged, unaged);
    EXPECT_LT(aged, 5.0);
    EXPECT_GT(unaged, 10.0 * aged);
}

}  // namespace
}  // namespace shoal
