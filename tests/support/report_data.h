// tests/support/report_data.h: the data of a web page report (ref/verify/html_report.h), read
// back for a test's checks: report-data.js is "window.ohrefReport = {...};" (test-only, header-only).
#pragma once

#include "ref/io/atomic_file.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace ohref::ref::testing {

inline nlohmann::json reportData(const std::filesystem::path& dir) {
    const std::string text = readFile((dir / "report-data.js").string());
    const std::size_t open = text.find('{'), close = text.rfind('}');
    return nlohmann::json::parse(text.substr(open, close - open + 1));
}

}  // namespace ohref::ref::testing
