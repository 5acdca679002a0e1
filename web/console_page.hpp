// The web console's page, assets/console/index.html, compiled into the binary at build time
// (CMakeLists.txt writes console_page.cpp from it), so `shoal serve` needs no files beside it.
#pragma once

#include <string_view>

namespace shoal {

std::string_view console_page();

}  // namespace shoal
