#include "control/scratch.hpp"

#include <vector>

namespace shoal {

namespace {
std::vector<void (*)()>& warmers() {
    static std::vector<void (*)()> w;  // filled at static initialisation, read after
    return w;
}
}  // namespace

bool register_scratch_warmer(void (*warm)()) {
    warmers().push_back(warm);
    return true;
}

void warm_scratch() {
    for (void (*warm)() : warmers()) warm();
}

}  // namespace shoal
