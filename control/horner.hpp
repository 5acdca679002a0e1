// A polynomial by Horner's rule, for any number type with T * double and T + double: one double,
// or a vector of them (the powers' packets in control/sig.cpp, the plant's lanes in
// sim/engine/vehicle.cpp), each lane getting the same operations in the same order as one double
// would.
#pragma once

#include <cstddef>

namespace shoal {

// c[0] x^(N-1) + c[1] x^(N-2) + ... + c[N-1]. The first step is x c[0] + c[1], which is
// c[0] x + c[1] to the bit (a product does not depend on its order).
template <class T, std::size_t N>
T horner(const T& x, const double (&c)[N]) {
    static_assert(N >= 2, "a constant needs no Horner's rule");
    T p = x * c[0] + c[1];
    for (std::size_t k = 2; k < N; ++k) p = p * x + c[k];
    return p;
}

}  // namespace shoal
