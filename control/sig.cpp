#include "control/sig.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "control/horner.hpp"

namespace shoal {

namespace {

namespace ei = Eigen::internal;
// The widest packet of doubles the build enables (2 lanes with SSE2, 8 with AVX-512). GCC
// warns, wherever the packet is a template argument (its traits, std::array), that the vector
// type's alignment attribute is dropped there; std::array aligns its elements by their type.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
using Packet = ei::packet_traits<double>::type;
constexpr Eigen::Index kLanes = ei::unpacket_traits<Packet>::size;

double sign_of(double x) {
    return (x > 0.0) - (x < 0.0);
}

// How |x|^a and |x|^b are made from |x|, decided once per call.
struct PowerPlan {
    double a = 0.0, b = 0.0;
    bool root = false;      // a = 1/2: |x|^a is a square root, cheaper than exp and log
    int k = 0;              // b / a when it is a whole number from 2 to 8, else 0
    bool need_log = false;  // log|x| is needed by one of the two powers
};

// b / a whole (the defaults: 1.2 / 0.6 = 2, (7/3) / (1/3) = 7): then |x|^b = (|x|^a)^k by
// multiplication, one exp instead of two.
PowerPlan plan_powers(double a, double b) {
    PowerPlan p{a, b};
    p.root = a == 0.5;
    const double ratio = b / a, r = std::round(ratio);
    p.k = (r >= 2.0 && r <= 8.0 && std::abs(ratio - r) < 1e-12) ? static_cast<int>(r) : 0;
    p.need_log = !p.root || p.k == 0;
    return p;
}

// The section 9 shaping of one power, its constants computed once per call: beyond the cap
// X a power a > 1 continues along its tangent; inside the linear zone eps a power a < 1 is
// the chord eps^(a-1) |x|.
struct ShapePlan {
    enum Kind { kNone, kCap, kZone } kind = kNone;
    double edge = 0.0, value = 0.0, slope = 0.0;
};

ShapePlan make_shape_plan(double a, const PowerShape& shape) {
    if (a > 1.0 && std::isfinite(shape.cap))
        return {ShapePlan::kCap, shape.cap, std::pow(shape.cap, a),
                a * std::pow(shape.cap, a - 1.0)};
    if (a < 1.0 && shape.linear_zone > 0.0)
        return {ShapePlan::kZone, shape.linear_zone, 0.0, std::pow(shape.linear_zone, a - 1.0)};
    return {};
}

// The plans of the last few (a, shape) asked for on this thread: a run asks for the same ones
// every step, and two std::pow per shaped power per call were several per cent of the paper
// mission's step. Only a cache: the plan is the same whether it is made or found.
ShapePlan plan_shape(double a, const PowerShape& shape) {
    struct Entry {
        double a, cap, zone;
        ShapePlan plan;
    };
    thread_local std::array<Entry, 8> entries{};
    thread_local std::size_t used = 0, next = 0;
    for (std::size_t k = 0; k < used; ++k) {
        const Entry& e = entries[k];
        if (e.a == a && e.cap == shape.cap && e.zone == shape.linear_zone) return e.plan;
    }
    const Entry e{a, shape.cap, shape.linear_zone, make_shape_plan(a, shape)};
    entries[next] = e;
    next = (next + 1) % entries.size();
    used = std::min(used + 1, entries.size());
    return e.plan;
}

Packet shaped(const ShapePlan& s, const Packet& abs_x, const Packet& power) {
    switch (s.kind) {
        case ShapePlan::kCap: {
            const Packet edge = ei::pset1<Packet>(s.edge);
            const Packet line =
                ei::padd(ei::pset1<Packet>(s.value),
                         ei::pmul(ei::pset1<Packet>(s.slope), ei::psub(abs_x, edge)));
            return ei::pselect(ei::pcmp_lt(edge, abs_x), line, power);
        }
        case ShapePlan::kZone:
            return ei::pselect(ei::pcmp_lt(abs_x, ei::pset1<Packet>(s.edge)),
                               ei::pmul(ei::pset1<Packet>(s.slope), abs_x), power);
        case ShapePlan::kNone:
            break;
    }
    return power;
}

// log and exp of the powers, written for the packet as a GCC/Clang vector: the same code for
// every width (two lanes in the portable SSE2 build, eight with AVX-512). Eigen's plog and pexp
// were most of a power's time: a division each, a frexp and an ldexp that handle subnormals,
// and their special-value selects; here the arguments are known to be positive and finite (zero,
// infinity and NaN are set aside by abs_powers), so the exponent is read and written in the bits
// directly and exp needs no division.
typedef std::int64_t Bits __attribute__((vector_size(sizeof(Packet))));

Packet from_bits(const Bits& b) {
    return std::bit_cast<Packet>(b);
}
Bits to_bits(const Packet& x) {
    return std::bit_cast<Bits>(x);
}
Packet splat(double v) {
    return ei::pset1<Packet>(v);
}
Packet select(const Bits& mask, const Packet& yes, const Packet& no) {
    return from_bits((to_bits(yes) & mask) | (to_bits(no) & ~mask));
}

// The number whose bits are 2^52 + k, for 0 <= k < 2^52: adding it rounds to a whole number
// (to nearest, even on a tie) and leaves that number in the low bits.
constexpr double kShifter = 0x1.8p52;

// ln x for positive finite x: x = m 2^e with m in [sqrt(1/2), sqrt(2)), ln m = ln(1 + f) by
// Cephes' rational approximation f - f^2/2 + f^3 P(f)/Q(f) (the one Eigen's plog uses).
// Subnormal x is taken as the smallest normal, as plog does.
Packet log_of(Packet x) {
    const Bits normal = x >= std::numeric_limits<double>::min();
    x = select(normal, x, splat(std::numeric_limits<double>::min()));
    const Bits b = to_bits(x);
    // m in [1, 2): the mantissa under the exponent of 1; then halved, and e raised, above sqrt 2.
    Packet m = from_bits((b & 0x000FFFFFFFFFFFFF) | 0x3FF0000000000000);
    Packet e = from_bits((b >> 52) | 0x4330000000000000) - (0x1p52 + 1023.0);
    const Bits high = m > 1.41421356237309504880;
    m = select(high, m * 0.5, m);
    e = select(high, e + 1.0, e);
    const Packet f = m - 1.0, f2 = f * f, f3 = f2 * f;
    const Packet p =
        horner(f, {1.01875663804580931796e-4, 4.97494994976747001425e-1, 4.70579119878881725854e0,
                   1.44989225341610930846e1, 1.79368678507819816313e1, 7.70838733755885391666e0});
    const Packet q =
        horner(f, {1.0, 1.12873587189167450590e1, 4.52279145837532221105e1,
                   8.29875266912776603211e1, 7.11544750618563894466e1, 2.31251620126765340583e1});
    const Packet y = f - 0.5 * f2 + f3 * p / q;
    // e ln 2 in two parts, as in exp_of: the first times any e is exact.
    return e * 0.693145751953125 + (y + e * 1.42860682030941723212e-6);
}

// e^y: y = n ln 2 + r with n whole and |r| <= ln(2)/2 (ln 2 in Cody and Waite's two parts, the
// first exact for n up to 2^10), e^r by its Taylor polynomial to r^13 (the next term is below
// 5e-18 of it), and 2^n put into the exponent bits; at the two ends of the range (n = 1024,
// n = -1021 or -1022) one factor 2 of it is a multiplication, so that the bits never leave the
// exponent field. Below 2^-1022 it gives 0, from 2^1024 infinity.
Packet exp_of(const Packet& y) {
    Packet t = y * 1.44269504088896340736;
    const Bits under = t < -1022.0, over = t >= 1024.0;
    t = select(under | over, splat(0.0), t);
    const Packet shifted = t + kShifter;
    const Packet n = shifted - kShifter;
    const Packet r = (y - n * 0.693145751953125) - n * 1.42860682030941723212e-6;
    const Packet p = horner(r, {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0,
                                1.0 / 3628800.0, 1.0 / 362880.0, 1.0 / 40320.0, 1.0 / 5040.0,
                                1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0});
    const Bits k = to_bits(shifted) - to_bits(splat(kShifter));
    const Bits high = k > 1023, low = k < -1020;  // -1 (all bits) where true
    const Packet factor = select(high, splat(2.0), select(low, splat(0.5), splat(1.0)));
    const Packet power = from_bits(to_bits(p) + ((k + high - low) << 52)) * factor;
    return select(under, splat(0.0),
                  select(over, splat(std::numeric_limits<double>::infinity()), power));
}

// Packets taken together: the powers of one packet are a long chain (log, then exp, then the
// products), so kUnroll independent chains side by side keep the pipelines full. What is left
// of a batch is one padded group (the paper mission's 25 controller errors: one group of 32).
constexpr std::size_t kUnroll = 4;
template <std::size_t U>
using Group = std::array<Packet, U>;

// |x|^a and |x|^b of a group. x = 0 goes through the powers as 1 and is set to exactly 0 by its
// mask afterwards (through log 0 = -inf, exp would end on subnormals, and subnormal arithmetic
// made a batch with a fifth of its entries 0, the FxTSO's pitch differences, 1.8 times slower).
// Infinity and NaN go through as 1 too and come out as themselves: |inf|^a = inf, and a NaN
// stays NaN, to be caught downstream.
template <std::size_t U>
EIGEN_ALWAYS_INLINE void abs_powers(const PowerPlan& p, const Group<U>& abs_x, Group<U>& pa,
                                    Group<U>& pb) {
    Group<U> zero, special, safe_x, log_x;
    const Packet one = ei::pset1<Packet>(1.0);
    for (std::size_t u = 0; u < U; ++u) {
        zero[u] = ei::pcmp_eq(abs_x[u], ei::pzero(abs_x[u]));
        // Not (0 < |x| <= max): zero, infinity or NaN.
        special[u] =
            from_bits(~((abs_x[u] <= std::numeric_limits<double>::max()) & (abs_x[u] > 0.0)));
        safe_x[u] = ei::pselect(special[u], one, abs_x[u]);
    }
    for (std::size_t u = 0; u < U; ++u) log_x[u] = p.need_log ? log_of(safe_x[u]) : safe_x[u];
    for (std::size_t u = 0; u < U; ++u)
        pa[u] = p.root ? ei::psqrt(safe_x[u]) : exp_of(p.a * log_x[u]);
    for (std::size_t u = 0; u < U; ++u) {
        if (p.k == 0) {
            pb[u] = exp_of(p.b * log_x[u]);
        } else {
            pb[u] = pa[u];
            for (int m = 1; m < p.k; ++m) pb[u] = ei::pmul(pb[u], pa[u]);
        }
    }
    for (std::size_t u = 0; u < U; ++u) {
        // 0 where x = 0, |x| where it is infinite or NaN.
        const Packet keep = ei::pandnot(special[u], zero[u]);
        pa[u] = ei::pselect(special[u], ei::pand(abs_x[u], keep), pa[u]);
        pb[u] = ei::pselect(special[u], ei::pand(abs_x[u], keep), pb[u]);
    }
}

// Calls kernel(x, out_a, out_b) on groups of packets over the n entries; the last partial
// group goes through the same kernel from a padded copy. So every entry, wherever it sits in
// the batch, is made by the same packet code: a value's power does not depend on the batch it
// is in or its position (no scalar peel or tail with libm's exp and log), which keeps the bits
// of a parallel partition, and of one CPU against another in the portable build, the same.
// The whole power is one pass in registers: |x|, its sign bit, the powers, the shaping and
// the sign put back with an OR (the powers are never negative).
template <std::size_t U, class Kernel>
Eigen::Index run_groups(const double* x, Eigen::Index i, Eigen::Index n, double* out_a,
                        double* out_b, const Kernel& kernel) {
    constexpr Eigen::Index kSpan = kLanes * U;
    Group<U> in, ra, rb;
    for (; i + kSpan <= n; i += kSpan) {
        for (std::size_t u = 0; u < U; ++u) in[u] = ei::ploadu<Packet>(x + i + u * kLanes);
        kernel(in, ra, rb);
        for (std::size_t u = 0; u < U; ++u) {
            ei::pstoreu(out_a + i + u * kLanes, ra[u]);
            if (out_b) ei::pstoreu(out_b + i + u * kLanes, rb[u]);
        }
    }
    return i;
}

template <class Kernel>
void for_each_group(const double* x, Eigen::Index n, double* out_a, double* out_b,
                    const Kernel& kernel) {
    constexpr Eigen::Index kSpan = kLanes * kUnroll;
    const Eigen::Index i = run_groups<kUnroll>(x, 0, n, out_a, out_b, kernel);
    if (i == n) return;
    alignas(64) double pad[kSpan], res_a[kSpan], res_b[kSpan];
    for (Eigen::Index j = 0; j < kSpan; ++j) pad[j] = i + j < n ? x[i + j] : 1.0;
    run_groups<kUnroll>(pad, 0, kSpan, res_a, res_b, kernel);
    for (Eigen::Index j = 0; i + j < n; ++j) {
        out_a[i + j] = res_a[j];
        if (out_b) out_b[i + j] = res_b[j];
    }
}

#pragma GCC diagnostic pop

}  // namespace

double sig(double x, double a, const PowerShape& shape) {
    const double abs_x = std::abs(x);
    if (a > 1.0 && abs_x > shape.cap) {
        return sign_of(x) *
               (std::pow(shape.cap, a) + a * std::pow(shape.cap, a - 1.0) * (abs_x - shape.cap));
    }
    if (a < 1.0 && abs_x < shape.linear_zone) return std::pow(shape.linear_zone, a - 1.0) * x;
    return sign_of(x) * std::pow(abs_x, a);
}

void sig_pair(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b,
              Eigen::Ref<Eigen::ArrayXd> out_a, Eigen::Ref<Eigen::ArrayXd> out_b,
              const PowerShape& shape) {
    const PowerPlan plan = plan_powers(a, b);
    const ShapePlan shape_a = plan_shape(a, shape), shape_b = plan_shape(b, shape);
    const Packet sign = ei::pset1<Packet>(-0.0);  // the sign bit alone
    for_each_group(x.data(), x.size(), out_a.data(), out_b.data(),
                   [&](const auto& v, auto& ra, auto& rb) {
                       auto abs_x = v;
                       for (Packet& p : abs_x) p = ei::pabs(p);
                       abs_powers(plan, abs_x, ra, rb);
                       for (std::size_t u = 0; u < v.size(); ++u) {
                           const Packet s = ei::pand(v[u], sign);
                           ra[u] = ei::por(shaped(shape_a, abs_x[u], ra[u]), s);
                           rb[u] = ei::por(shaped(shape_b, abs_x[u], rb[u]), s);
                       }
                   });
}

void sig_sum(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b,
             Eigen::Ref<Eigen::ArrayXd> out) {
    const PowerPlan plan = plan_powers(a, b);
    const Packet sign = ei::pset1<Packet>(-0.0);  // the sign bit alone
    for_each_group(x.data(), x.size(), out.data(), nullptr,
                   [&](const auto& v, auto& sum, auto& pb) {
                       auto abs_x = v;
                       for (Packet& p : abs_x) p = ei::pabs(p);
                       abs_powers(plan, abs_x, sum, pb);
                       for (std::size_t u = 0; u < v.size(); ++u)
                           sum[u] = ei::por(ei::padd(sum[u], pb[u]), ei::pand(v[u], sign));
                   });
}

}  // namespace shoal
