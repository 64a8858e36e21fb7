// tests/support/chromium.h: whether the tests that drive headless Chromium through
// backends/webgl (run.mjs, check_report.mjs; playwright-core) can run here (test-only, header-only).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace ohref::ref::testing {

inline const std::string kWebglDir = std::string(OHREF_SOURCE_DIR) + "/backends/webgl";

// Why the browser tests cannot run here, or "" when they can.
inline std::string chromiumMissing() {
    const char* env = std::getenv("OHREF_CHROMIUM");
    const std::string chromium = env ? env : "/usr/lib/chromium/chromium";
    if (!std::filesystem::exists(chromium)) return chromium + " is not installed (apt-get install chromium)";
    if (std::system("command -v node > /dev/null 2>&1") != 0) return "node is not installed";
    if (!std::filesystem::exists(kWebglDir + "/node_modules/playwright-core")) return "backends/webgl/node_modules is missing (npm ci there)";
    return "";
}

}  // namespace ohref::ref::testing
