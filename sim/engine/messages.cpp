#include "sim/engine/messages.hpp"

#include <algorithm>
#include <limits>
#include <map>

#include "sim/engine/model.hpp"
#include "sim/engine/splitmix.hpp"
#include "sim/mission/limits.hpp"

namespace shoal {

namespace {

constexpr long kInitialCapacity = 8;

long power_of_two_at_least(long x) {
    long c = 1;
    while (c < x) c *= 2;
    return c;
}

bool lost(const Model& m, const LinkSet& links, int kind, std::size_t l, long seq) {
    const double loss = links.loss[l];
    if (loss <= 0.0) return false;
    std::uint64_t x = splitmix64(m.sw.loss_seed ^ (std::uint64_t(kind) << 56));
    x = splitmix64(x ^ std::uint64_t(std::uint32_t(links.from[l] + 1)) ^
                   (std::uint64_t(std::uint32_t(links.to[l])) << 32));
    x = splitmix64(x ^ std::uint64_t(seq));
    return double(x >> 11) * 0x1.0p-53 < loss;
}

template <int N>
long arrival(const Model& m, const LinkSet& links, const SendRecords& r, std::size_t l,
             const Message<N>& msg) {
    const long slot = r.slot(msg.sample);
    const int c = links.delay[l];
    if (!m.delay_uses_range[c]) return r.arrival[std::size_t(slot * r.classes + c)];
    const long base = slot * (m.n + 1);
    const int a = links.from[l] < 0 ? m.n : links.from[l];
    const double range = (r.positions.col(base + a) - r.positions.col(base + links.to[l])).norm();
    double delay = m.delays[c](r.t[slot], range);
    // Under the modem model the packet leaves in the sender's slot and is usable once its last
    // bit has arrived.
    if (m.acoustic.enabled) delay += m.acoustic.send_offset(a, msg.sample) + m.acoustic.duration;
    return arrival_step(r.step[slot], r.t[slot], delay, m.h);
}

// Lost to the channel's coin (per message) or, under the modem model, with its transmission.
template <int N>
bool lost_message(const Model& m, const LinkSet& links, const SendRecords& r, int kind,
                  std::size_t l, long seq, const Message<N>& msg) {
    return lost(m, links, kind, l, seq) || acoustic_lost(m.acoustic, links, kind, r, l, msg.sample);
}

// The earliest arrival among the link's messages newer than the one in use.
template <int N>
long next_due(const Model& m, const LinkSet& links, const SendRecords& r, int kind,
              const Mailbox<N>& box, std::size_t l) {
    const Reception& rc = box.links[l];
    const int sender = links.sender[l];
    long due = kNever;
    for (long q = rc.current + 1; q < box.outbox.next[sender]; ++q) {
        const Message<N>& msg = box.outbox.at(sender, q);
        if (!lost_message(m, links, r, kind, l, q, msg))
            due = std::min(due, arrival(m, links, r, l, msg));
    }
    return due;
}

template <int N>
void resize_outbox(Outbox<N>& o, long capacity) {
    if (capacity <= o.capacity) return;
    Outbox<N> grown;
    grown.capacity = capacity;
    grown.next = o.next;
    grown.slots.resize(o.next.size() * std::size_t(capacity));
    for (std::size_t s = 0; s < o.next.size(); ++s) {
        for (long q = std::max(0L, o.next[s] - o.capacity); q < o.next[s]; ++q) {
            grown.at(int(s), q) = o.at(int(s), q);
        }
    }
    o = std::move(grown);
}

template <int N>
Mailbox<N> make_mailbox(const LinkSet& links) {
    Mailbox<N> box;
    box.outbox.next.assign(std::size_t(links.senders), 0);
    box.outbox.capacity = 0;
    resize_outbox(box.outbox, kInitialCapacity);
    box.links.assign(links.size(), Reception{});
    return box;
}

template <int N>
void post_initial(Mailbox<N>& box) {
    for (std::size_t s = 0; s < box.outbox.next.size(); ++s) {
        Message<N>& msg = box.outbox.at(int(s), 0);
        msg = Message<N>{};
        msg.t_send = msg.t_stamp = 0.0;
        box.outbox.next[s] = 1;
    }
    for (Reception& rc : box.links) rc = Reception{0, kNever, true};
}

// Slots the outbox needs so that every link's message in use and everything newer fit after
// one more message; and the oldest sample a pending message was sent at.
template <int N>
void needs(const LinkSet& links, const Mailbox<N>& box, long& capacity, long& oldest_pending) {
    for (std::size_t l = 0; l < links.size(); ++l) {
        const int sender = links.sender[l];
        const long next = box.outbox.next[sender];
        const long current = std::max(0L, box.links[l].current);
        capacity = std::max(capacity, next + 1 - current);
        if (current + 1 < next)
            oldest_pending = std::min(oldest_pending, box.outbox.at(sender, current + 1).sample);
    }
}

// A larger, empty ring; prepare_sends moves the records still needed into it.
void resize_records(SendRecords& r, long capacity, int n, std::size_t pairs) {
    r.capacity = capacity;
    r.step.assign(std::size_t(capacity), -1);
    r.t.assign(std::size_t(capacity), 0.0);
    r.arrival.assign(std::size_t(capacity * r.classes), 0);
    r.positions = Eigen::Matrix3Xd::Zero(3, capacity * (n + 1));
    r.fate.assign(std::size_t(capacity) * pairs, kDelivered);
}

template <int N>
void carry(const LinkSet& old_links, const LinkSet& new_links, Mailbox<N>& box) {
    std::map<std::pair<int, int>, std::size_t> index;
    for (std::size_t l = 0; l < old_links.size(); ++l)
        index[{old_links.from[l], old_links.to[l]}] = l;
    std::vector<Reception> links(new_links.size());
    for (std::size_t l = 0; l < new_links.size(); ++l) {
        const auto it = index.find({new_links.from[l], new_links.to[l]});
        if (it != index.end()) {
            links[l] = box.links[it->second];
            links[l].lost_until = 0;  // the edit may change losses and forgets fates
        } else {
            links[l] = Reception{box.outbox.next[new_links.sender[l]] - 1, kNever, false};
        }
    }
    box.links = std::move(links);
}

}  // namespace

Messages make_messages(const Model& m) {
    Messages box;
    box.leader = make_mailbox<10>(m.leader_links);
    box.state = make_mailbox<10>(m.state_links);
    box.event = make_mailbox<15>(m.event_links);
    box.records.classes = static_cast<int>(m.delays.size());
    resize_records(box.records, kInitialCapacity, m.n, m.acoustic.pairs());
    box.link_stats.assign(m.acoustic.pairs(), LinkStats{});
    return box;
}

void post_initial_messages(Messages& box) {
    post_initial(box.leader);
    post_initial(box.state);
    post_initial(box.event);
}

template <int N>
void deliver(const Model& m, const LinkSet& links, const SendRecords& r, int kind, Mailbox<N>& box,
             long step, std::size_t begin, std::size_t count) {
    const double t = double(step) * m.h;
    const bool ages = m.sw.max_age < std::numeric_limits<double>::infinity();
    for (std::size_t l = begin; l < begin + count; ++l) {
        Reception& rc = box.links[l];
        const int sender = links.sender[l];
        if (step >= rc.due) {
            // One walk, newest first: the newest-sent message that has arrived is the one in
            // use, and the earliest arrival among those newer than it (all walked before it) is
            // what next_due would find, without walking them again. The walk stops above the
            // messages known lost, and leaves the oldest it found not lost as the new bound.
            long due = kNever;
            const long next = box.outbox.next[sender];
            long live = next;
            for (long q = next - 1; q > rc.current && q >= rc.lost_until; --q) {
                const Message<N>& msg = box.outbox.at(sender, q);
                if (lost_message(m, links, r, kind, l, q, msg)) continue;
                const long at = arrival(m, links, r, l, msg);
                if (at <= step) {
                    rc.current = q;
                    rc.usable = true;
                    break;
                }
                due = std::min(due, at);
                live = q;
            }
            rc.due = due;
            rc.lost_until = live;
        }
        // channel.max_age: a link whose newest message has grown too old pulls nowhere, as
        // before its first arrival, rather than extrapolating that message ever further.
        if (ages && rc.usable && box.outbox.at(sender, rc.current).t_stamp < t - m.sw.max_age)
            rc.usable = false;
    }
}

bool prepare_sends(const Model& m, Messages& box, long sample, long step, double t,
                   const Mat5X& eta, const Vec5& leader_p, double& bad_delay) {
    long oldest = sample;
    long leader_cap = 0, state_cap = 0, event_cap = 0;
    needs(m.leader_links, box.leader, leader_cap, oldest);
    needs(m.state_links, box.state, state_cap, oldest);
    needs(m.event_links, box.event, event_cap, oldest);
    resize_outbox(box.leader.outbox, power_of_two_at_least(leader_cap));
    resize_outbox(box.state.outbox, power_of_two_at_least(state_cap));
    resize_outbox(box.event.outbox, power_of_two_at_least(event_cap));

    SendRecords& r = box.records;
    const long span = sample - oldest + 1;
    if (span > r.capacity) {
        // Re-place the records still needed (samples oldest .. sample - 1) in a larger ring.
        const SendRecords old = r;
        resize_records(r, power_of_two_at_least(span), m.n, m.acoustic.pairs());
        const std::size_t pairs = m.acoustic.pairs();
        for (long q = oldest; q < sample; ++q) {
            const long from = old.slot(q), to = r.slot(q);
            std::copy_n(old.fate.begin() + std::ptrdiff_t(std::size_t(from) * pairs), pairs,
                        r.fate.begin() + std::ptrdiff_t(std::size_t(to) * pairs));
            r.step[to] = old.step[from];
            r.t[to] = old.t[from];
            for (int c = 0; c < r.classes; ++c)
                r.arrival[to * r.classes + c] = old.arrival[from * old.classes + c];
            r.positions.middleCols(to * (m.n + 1), m.n + 1) =
                old.positions.middleCols(from * (m.n + 1), m.n + 1);
        }
    }
    const long slot = r.slot(sample);
    r.step[slot] = step;
    r.t[slot] = t;
    bool ok = true;
    for (int c = 0; c < r.classes; ++c) {
        if (m.delay_uses_range[c]) {
            r.arrival[slot * r.classes + c] = 0;
            continue;
        }
        const double delay = m.delays[c](t, 0.0);
        if (ok && !(std::isfinite(delay) && kDelayRange.contains(delay))) {
            ok = false;
            bad_delay = delay;
        }
        r.arrival[slot * r.classes + c] = arrival_step(step, t, delay, m.h);
    }
    auto P = r.positions.middleCols(slot * (m.n + 1), m.n + 1);
    P.leftCols(m.n) = eta.topRows<3>();
    P.col(m.n) = leader_p.head<3>();
    if (m.acoustic.enabled) decide_transmissions(m.acoustic, r, box.link_stats, sample);
    return ok;
}

template <int N>
void send(const Model& m, const LinkSet& links, const SendRecords& r, int kind, Mailbox<N>& box,
          int sender, const Message<N>& msg) {
    const long seq = box.outbox.next[sender]++;
    box.outbox.at(sender, seq) = msg;
    for (int k = links.out_first[sender]; k < links.out_first[sender + 1]; ++k) {
        const std::size_t l = std::size_t(links.out_links[k]);
        if (lost_message(m, links, r, kind, l, seq, msg)) continue;
        Reception& rc = box.links[l];
        rc.due = std::min(rc.due, arrival(m, links, r, l, msg));
    }
}

void carry_over(const Model& old_model, const Model& new_model, Messages& box) {
    carry(old_model.leader_links, new_model.leader_links, box.leader);
    carry(old_model.state_links, new_model.state_links, box.state);
    carry(old_model.event_links, new_model.event_links, box.event);
    // The modem's pairs may have changed: each surviving pair keeps its statistics; the fates of
    // transmissions still in flight are forgotten (they arrive).
    SendRecords& r = box.records;
    {
        const AcousticModel &was = old_model.acoustic, &now = new_model.acoustic;
        std::map<std::pair<int, int>, LinkStats> kept;
        for (std::size_t p = 0; p < was.pairs() && p < box.link_stats.size(); ++p)
            kept[{was.pair_from[p], was.pair_to[p]}] = box.link_stats[p];
        box.link_stats.assign(now.pairs(), LinkStats{});
        for (std::size_t p = 0; p < now.pairs(); ++p) {
            const auto it = kept.find({now.pair_from[p], now.pair_to[p]});
            if (it != kept.end()) box.link_stats[p] = it->second;
        }
        r.fate.assign(std::size_t(r.capacity) * now.pairs(), kDelivered);
    }
    // The delay classes may have changed: re-time every kept record under the new ones.
    r.classes = static_cast<int>(new_model.delays.size());
    r.arrival.assign(std::size_t(r.capacity * r.classes), 0);
    for (long slot = 0; slot < r.capacity; ++slot) {
        if (r.step[slot] < 0) continue;
        for (int c = 0; c < r.classes; ++c) {
            if (!new_model.delay_uses_range[c]) {
                r.arrival[slot * r.classes + c] = arrival_step(
                    r.step[slot], r.t[slot], new_model.delays[c](r.t[slot], 0.0), new_model.h);
            }
        }
    }
    for (std::size_t l = 0; l < box.leader.links.size(); ++l)
        box.leader.links[l].due = next_due(new_model, new_model.leader_links, r, 1, box.leader, l);
    for (std::size_t l = 0; l < box.state.links.size(); ++l)
        box.state.links[l].due = next_due(new_model, new_model.state_links, r, 2, box.state, l);
    for (std::size_t l = 0; l < box.event.links.size(); ++l)
        box.event.links[l].due = next_due(new_model, new_model.event_links, r, 3, box.event, l);
}

bool lost_on(const Model& m, const LinkSet& links, int kind, std::size_t l, long seq) {
    return lost(m, links, kind, l, seq);
}
template <int N>
long arrival_on(const Model& m, const LinkSet& links, const SendRecords& r, std::size_t l,
                const Message<N>& msg) {
    return arrival(m, links, r, l, msg);
}
template long arrival_on<10>(const Model&, const LinkSet&, const SendRecords&, std::size_t,
                             const Message<10>&);
template long arrival_on<15>(const Model&, const LinkSet&, const SendRecords&, std::size_t,
                             const Message<15>&);

template void deliver<10>(const Model&, const LinkSet&, const SendRecords&, int, Mailbox<10>&, long,
                          std::size_t, std::size_t);
template void deliver<15>(const Model&, const LinkSet&, const SendRecords&, int, Mailbox<15>&, long,
                          std::size_t, std::size_t);
template void send<10>(const Model&, const LinkSet&, const SendRecords&, int, Mailbox<10>&, int,
                       const Message<10>&);
template void send<15>(const Model&, const LinkSet&, const SendRecords&, int, Mailbox<15>&, int,
                       const Message<15>&);

}  // namespace shoal
