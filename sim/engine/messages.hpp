// Messages held once per sender (docs/scenario.md sections 2 and 6). A sender's messages of one
// kind sit in its ring of its outbox; each link keeps only which of them its receiver uses now and
// the step its next pending one is due. Memory is O(senders x messages in flight) plus O(links),
// never a copy per link; the arrival of a message on a link is computed from the send record of
// its sample (the delay classes' arrivals and every vehicle's position when it was sent).
//
// Fine print kept: every link's t = 0 message is usable at t = 0; a message arrives at the first
// step at or after t_send + delay(t_send, range), never in the step it was sent; the receiver
// keeps the newest-sent message that has arrived (messages may overtake each other); loss is
// drawn per link and per message, from a hash of (seed, kind, from, to, sequence number), so it
// does not depend on the order in which links are visited nor on the thread count.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "control/types.hpp"
#include "sim/engine/acoustic.hpp"

namespace shoal {

struct Model;
struct LinkSet;

inline constexpr long kNever = std::numeric_limits<long>::max();

template <int N>
struct Message {
    double t_send = -1.0;   // when it left; orders messages (newest-sent wins)
    double t_stamp = -1.0;  // the time its content refers to (differs under interval averaging)
    long sample = 0;        // the sample it was sent at (its send record)
    std::array<double, N> payload{};
    Vec5 part(int k) const { return Eigen::Map<const Vec5>(payload.data() + 5 * k); }
    void set_part(int k, const Vec5& v) { Eigen::Map<Vec5>(payload.data() + 5 * k) = v; }
};

// Every sender's messages of one kind: a ring of `capacity` slots per sender (a power of two,
// grown when more are still needed: the oldest any link still uses up to the newest). Slot-major:
// the senders' messages of one sequence number lie side by side, because receivers read their
// neighbours' messages of about the same age. Sender-major, a 10 000-follower fleet's reads
// jumped a sender's whole ring apart and missed the cache on almost every link (most of
// stage_receive's time there); slot-major, the layer in use is a few hundred kilobytes.
template <int N>
struct Outbox {
    long capacity = 0;
    std::vector<Message<N>> slots;  // slot-major: slot (seq mod capacity), then sender
    std::vector<long> next;         // per sender: the sequence number its next message gets
    std::size_t index(int sender, long seq) const {
        return std::size_t(seq & (capacity - 1)) * next.size() + std::size_t(sender);
    }
    Message<N>& at(int sender, long seq) { return slots[index(sender, seq)]; }
    const Message<N>& at(int sender, long seq) const { return slots[index(sender, seq)]; }
};

// What one link's receiver holds: the message in use (`usable` once one has arrived) and when
// the next pending one is due. `lost_until` is a memo, not hashed: the messages after `current`
// and before it are known lost (their coins, and their transmissions' fates once decided, never
// change), so that delivery does not walk them again: on a link that loses everything, the walk
// would otherwise reach back to t = 0 at every due step.
struct Reception {
    long current = -1;
    long due = kNever;
    bool usable = false;
    long lost_until = 0;
};

// Per sample that sent messages: when, each range-free delay class's arrival step, and every
// vehicle's position (followers 0..n-1, the leader last) for the acoustic delay.
struct SendRecords {
    long capacity = 0;  // samples kept, a power of two
    int classes = 0;
    std::vector<long> step;  // per slot
    std::vector<double> t;
    std::vector<long> arrival;   // slot-major, `classes` per slot
    Eigen::Matrix3Xd positions;  // 3 x (n + 1) per slot
    // The acoustic modem (sim/engine/acoustic.hpp): each pair's fate for the transmissions of
    // each period kept, slot-major (empty without it), and the last period decided.
    std::vector<std::uint8_t> fate;
    long latest = -1;
    long slot(long sample) const { return sample & (capacity - 1); }
};

template <int N>
struct Mailbox {
    Outbox<N> outbox;
    std::vector<Reception> links;  // one per link of the kind's LinkSet
};

struct Messages {
    Mailbox<10> leader;  // message 1: (p_0, v_0)
    Mailbox<10> state;   // message 2: (p^_j, v^_j)
    Mailbox<15> event;   // message 3: (delta_j, eps_j, g_j)
    SendRecords records;
    std::vector<LinkStats> link_stats;  // the acoustic modem's, per pair (empty without it)
};

// Empty outboxes and receptions for the model's links (`senders` followers).
Messages make_messages(const Model& m);

// The t = 0 messages: every sender's message 0, usable on every link at once (its payload is
// written by the step as the values are computed).
void post_initial_messages(Messages& box);

// Moves every link whose pending message is due by `step` to the newest-sent one that arrived.
// Links [begin, begin + count) of each kind; safe on disjoint ranges from several threads.
template <int N>
void deliver(const Model& m, const LinkSet& links, const SendRecords& r, int kind, Mailbox<N>& box,
             long step, std::size_t begin, std::size_t count);

// Before a sample's sends: grows the outboxes and the send records where the messages still
// in use would not fit, and writes this sample's record. Returns false, with the value in
// `bad_delay`, when a delay evaluated for it is not finite or outside kDelayRange.
bool prepare_sends(const Model& m, Messages& box, long sample, long step, double t,
                   const Mat5X& eta, const Vec5& leader_p, double& bad_delay);

// Sends `msg` from `sender` on every link of its kind (each link may lose it); sample is the
// current one (prepare_sends was called for it).
template <int N>
void send(const Model& m, const LinkSet& links, const SendRecords& r, int kind, Mailbox<N>& box,
          int sender, const Message<N>& msg);

// Whether a link loses message `seq` of its kind (1-3), and when a message arrives on a link.
bool lost_on(const Model& m, const LinkSet& links, int kind, std::size_t l, long seq);
template <int N>
long arrival_on(const Model& m, const LinkSet& links, const SendRecords& r, std::size_t l,
                const Message<N>& msg);

// After a topology or channel edit: keeps each surviving link's reception, gives new links
// nothing (they pull nowhere until their first message after the edit arrives), and re-times
// pending messages under the new delays.
void carry_over(const Model& old_model, const Model& new_model, Messages& box);

}  // namespace shoal
