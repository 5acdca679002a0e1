#include "sim/engine/acoustic.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "sim/engine/messages.hpp"
#include "sim/engine/model.hpp"
#include "sim/engine/splitmix.hpp"

namespace shoal {

namespace {

// Thorp's absorption (Stojanovic 2007, after Berkhovskikh and Lysanov), f in kHz, dB/km.
double thorp_db_per_km(double f) {
    const double f2 = f * f;
    return 0.11 * f2 / (1 + f2) + 44 * f2 / (4100 + f2) + 2.75e-4 * f2 + 0.003;
}

// Ambient noise power spectral density, dB re 1 uPa^2/Hz: turbulence, shipping (activity s),
// wind-driven waves (w m/s) and thermal noise (Coates 1990, as Stojanovic 2007 gives it).
double ambient_noise_db(double f, double s, double w) {
    const double lf = std::log10(f);
    const double turbulence = 17 - 30 * lf;
    const double shipping = 40 + 20 * (s - 0.5) + 26 * lf - 60 * std::log10(f + 0.03);
    const double waves = 50 + 7.5 * std::sqrt(w) + 20 * lf - 40 * std::log10(f + 0.4);
    const double thermal = -15 + 20 * lf;
    double sum = 0;
    for (double db : {turbulence, shipping, waves, thermal}) sum += std::pow(10.0, db / 10);
    return 10 * std::log10(sum);
}

double uniform_draw(const AcousticModel& a, int pair, long window) {
    std::uint64_t x =
        splitmix64(a.seed ^ (std::uint64_t(std::uint32_t(a.pair_from[std::size_t(pair)])) << 32) ^
                   std::uint64_t(std::uint32_t(a.pair_to[std::size_t(pair)])));
    x = splitmix64(x ^ std::uint64_t(window));
    return double(x >> 11) * 0x1.0p-53;
}

const std::vector<int>& pairs_of_kind(const AcousticModel& a, int kind) {
    return a.pair_of[kind - 1];
}

}  // namespace

int link_vehicle(const LinkSet& links, std::size_t l, int n) {
    return links.from[l] < 0 ? n : links.from[l];
}

double AcousticModel::packet_error(double range) const {
    switch (spec.packet_error) {
        case PacketErrorModel::none:
            return 0.0;
        case PacketErrorModel::logistic:
            return 1.0 / (1.0 + std::exp(-(range - spec.range_50) / spec.width));
        case PacketErrorModel::sonar: {
            // SNR = SL - TL - (NL + 10 log10 B); Eb/N0 = SNR B / R; coherent BPSK.
            const double r = std::max(range, 1.0);
            const double tl = 10 * spec.spreading * std::log10(r) + absorption * r;
            const double snr = std::pow(10.0, (spec.source_level - tl - noise_db) / 10);
            const double ebn0 = snr * spec.bandwidth / spec.bit_rate;
            const double ber = 0.5 * std::erfc(std::sqrt(ebn0));
            return -std::expm1(spec.packet_bits * std::log1p(-ber));
        }
    }
    return 0.0;
}

double AcousticModel::send_offset(int vehicle, long sample) const {
    if (spec.tdma_slots == 0) return 0.0;
    // Vehicle v's slot in the frame: the leader first, then the followers in order, round.
    const int slot = (vehicle == n ? 0 : vehicle + 1) % spec.tdma_slots;
    const double frame = spec.tdma_slots * spec.tdma_slot, start = slot * spec.tdma_slot;
    const double t = sample * T;
    const double next = start + frame * std::ceil((t - start) / frame - 1e-9);
    return std::max(0.0, next - t);
}

long AcousticModel::window_of(int vehicle, long sample) const {
    return sample + long(std::floor(send_offset(vehicle, sample) / T + 1e-9));
}

AcousticModel make_acoustic(const Mission& mission, int n, double T, const LinkSet& leader_links,
                            const LinkSet& state_links, const LinkSet& event_links) {
    AcousticModel a;
    const AcousticSpec& spec = mission.channel.acoustic;
    if (!spec.enabled) return a;
    a.enabled = true;
    a.spec = spec;
    a.n = n;
    a.T = T;
    a.duration = spec.packet_bits / spec.bit_rate;
    if (spec.max_range) a.max_range = *spec.max_range;
    a.sound_speed = mission.channel.delay.sound_speed;
    a.absorption = thorp_db_per_km(spec.frequency) / 1000.0;
    a.noise_db = ambient_noise_db(spec.frequency, spec.shipping, spec.wind) +
                 10 * std::log10(spec.bandwidth);
    a.seed = splitmix64(mission.seed ^ 0xAC0057ACull);
    const LinkSet* sets[3] = {&leader_links, &state_links, &event_links};
    std::map<std::pair<int, int>, int> index;  // (to, from) -> pair
    for (const LinkSet* s : sets) {
        for (std::size_t l = 0; l < s->size(); ++l) {
            index.emplace(std::pair(s->to[l], link_vehicle(*s, l, n)), 0);
        }
    }
    a.first.assign(std::size_t(n + 1), 0);
    a.transmits.assign(std::size_t(n + 1), 0);
    for (auto& [key, pair] : index) {
        pair = int(a.pair_from.size());
        a.pair_to.push_back(key.first);
        a.pair_from.push_back(key.second);
        a.transmits[std::size_t(key.second)] = 1;
        ++a.first[std::size_t(key.first + 1)];
    }
    for (int i = 0; i < n; ++i) a.first[std::size_t(i + 1)] += a.first[std::size_t(i)];
    for (int k = 0; k < 3; ++k) {
        const LinkSet& s = *sets[k];
        a.pair_of[k].resize(s.size());
        for (std::size_t l = 0; l < s.size(); ++l)
            a.pair_of[k][l] = index.at({s.to[l], link_vehicle(s, l, n)});
    }
    return a;
}

void decide_transmissions(const AcousticModel& a, SendRecords& r, std::vector<LinkStats>& stats,
                          long sample) {
    const int n = a.n;
    const long slot = r.slot(sample);
    const auto P = r.positions.middleCols(slot * (n + 1), n + 1);
    // Who transmits in this period, and when after its start.
    std::vector<int> senders;
    std::vector<double> offset(std::size_t(n + 1), -1.0);
    for (int v = 0; v <= n; ++v) {
        if (!a.transmits[std::size_t(v)]) continue;
        // The first sample whose messages this period carries is the one the slot follows.
        const double o = a.send_offset(v, sample);
        if (!(o < a.T - 1e-9)) continue;  // its slot falls in a later period
        offset[std::size_t(v)] = o;
        senders.push_back(v);
    }
    const bool listens = a.spec.collisions != CollisionRule::none || a.spec.half_duplex;
    // The senders by a grid of max_range cells in x and y, so that each receiver looks at the
    // nine cells around it (collisions and half duplex need a finite max_range).
    std::vector<std::pair<std::int64_t, int>> cells;
    auto cell_key = [&](std::int64_t cx, std::int64_t cy) { return cx * 4194304 + cy; };
    auto cell_of = [&](int v, std::int64_t& cx, std::int64_t& cy) {
        cx = std::int64_t(std::floor(P(0, v) / a.max_range));
        cy = std::int64_t(std::floor(P(1, v) / a.max_range));
    };
    if (listens) {
        for (int v : senders) {
            std::int64_t cx, cy;
            cell_of(v, cx, cy);
            cells.emplace_back(cell_key(cx, cy), v);
        }
        std::sort(cells.begin(), cells.end());
    }
    std::vector<std::pair<double, double>> heard;  // arrival start, range, at one receiver
    std::vector<int> heard_from;
    const double c = a.sound_speed, dur = a.duration;
    // A squared distance above this is beyond max_range by far more than round-off (1e-9
    // relative against sqrt's half ulp): most of the nine cells' senders, dropped without a sqrt.
    const double far = a.max_range * a.max_range * (1.0 + 1e-9);
    for (int i = 0; i < n; ++i) {
        const int begin = a.first[std::size_t(i)], end = a.first[std::size_t(i + 1)];
        if (begin == end) continue;
        heard.clear();
        heard_from.clear();
        if (listens) {
            std::int64_t cx, cy;
            cell_of(i, cx, cy);
            for (std::int64_t dx = -1; dx <= 1; ++dx) {
                for (std::int64_t dy = -1; dy <= 1; ++dy) {
                    const std::int64_t key = cell_key(cx + dx, cy + dy);
                    auto it = std::lower_bound(cells.begin(), cells.end(), std::pair(key, -1));
                    for (; it != cells.end() && it->first == key; ++it) {
                        const int u = it->second;
                        if (u == i) continue;
                        const double squared = (P.col(u) - P.col(i)).squaredNorm();
                        if (squared > far) continue;
                        const double range = std::sqrt(squared);  // the bits of norm()
                        if (range > a.max_range) continue;
                        heard.emplace_back(offset[std::size_t(u)] + range / c, range);
                        heard_from.push_back(u);
                    }
                }
            }
        }
        const double own = a.spec.half_duplex ? offset[std::size_t(i)] : -1.0;
        for (int p = begin; p < end; ++p) {
            const int v = a.pair_from[std::size_t(p)];
            if (offset[std::size_t(v)] < 0) continue;  // not transmitting in this period
            const double range = (P.col(v) - P.col(i)).norm();
            std::uint8_t fate = kDelivered;
            const double start = offset[std::size_t(v)] + range / c;
            if (range > a.max_range) {
                fate = kLostRange;
            } else if (own >= 0 && start < own + dur && own < start + dur) {
                fate = kLostCollision;  // the receiver was transmitting
            } else if (a.spec.collisions != CollisionRule::none) {
                for (std::size_t h = 0; h < heard.size(); ++h) {
                    if (heard_from[h] == v) continue;
                    const double s = heard[h].first;
                    if (!(s < start + dur && start < s + dur)) continue;
                    // Only the weaker is lost under "weaker": the nearer is the louder.
                    if (a.spec.collisions == CollisionRule::both || heard[h].second <= range) {
                        fate = kLostCollision;
                        break;
                    }
                }
            }
            if (fate == kDelivered && uniform_draw(a, p, sample) < a.packet_error(range))
                fate = kLostRandom;
            r.fate[std::size_t(slot) * a.pairs() + std::size_t(p)] = fate;
            LinkStats& st = stats[std::size_t(p)];
            ++st.sent;
            switch (fate) {
                case kDelivered:
                    ++st.delivered;
                    break;
                case kLostRange:
                    ++st.lost_range;
                    break;
                case kLostCollision:
                    ++st.lost_collision;
                    break;
                default:
                    ++st.lost_random;
            }
        }
    }
    r.latest = sample;
}

bool acoustic_lost(const AcousticModel& a, const LinkSet& links, int kind, const SendRecords& r,
                   std::size_t l, long sample) {
    if (!a.enabled) return false;
    const long window = a.window_of(link_vehicle(links, l, a.n), sample);
    if (window > r.latest) return false;  // not sent yet
    const int pair = pairs_of_kind(a, kind)[l];
    return r.fate[std::size_t(r.slot(window)) * a.pairs() + std::size_t(pair)] != kDelivered;
}

}  // namespace shoal
