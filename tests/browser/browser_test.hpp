// The base of every browser test. CI installs Chromium (scripts/deps.sh), so a missing browser
// is a failure that says so, not a silent skip; SHOAL_SKIP_BROWSER_TESTS=1 turns it into a skip
// on machines that cannot have one.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "tests/browser/chromium.hpp"

namespace shoal::browser {

class BrowserTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const std::string path = chromium_path();
        if (::access(path.c_str(), X_OK) == 0) return;
        const char* skip = std::getenv("SHOAL_SKIP_BROWSER_TESTS");
        if (skip && std::string(skip) == "1")
            GTEST_SKIP() << "no Chromium at " << path << " (SHOAL_SKIP_BROWSER_TESTS=1)";
        FAIL() << "no Chromium at " << path
               << ": install Debian's chromium (scripts/deps.sh), point SHOAL_CHROMIUM at "
               << "one, or set SHOAL_SKIP_BROWSER_TESTS=1 to skip the browser tests";
    }
};

}  // namespace shoal::browser
