// fuzz/fuzz_util.h: what the libFuzzer targets of fuzz/ share (docs/robustness.md).
//
// Each target writes its input to a file in a temporary folder of its own process (the loaders
// under test read files), and treats an InputError as the expected rejection of bad input: the
// entry point returns normally then. Anything else that escapes (another exception, a crash, a
// sanitizer report, a leak, a hang caught by -timeout) is a finding, left to libFuzzer to report.
#pragma once

#include "ref/io/error.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace ohref::fuzz {

// The process's own temporary folder, created on first use and removed when the process ends
// normally (a crashing run leaves it behind in $TMPDIR: ohref-fuzz-<pid>).
inline const std::filesystem::path& tempDir() {
    struct Dir {
        std::filesystem::path path;
        Dir() : path(std::filesystem::temp_directory_path() / ("ohref-fuzz-" + std::to_string(::getpid()))) {
            std::filesystem::create_directories(path);
        }
        ~Dir() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Dir dir;
    return dir.path;
}

// Writes the input bytes to `name` inside tempDir() and returns the file's path.
inline std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::string path = (tempDir() / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

inline bool startsWith(const std::uint8_t* data, std::size_t size, std::string_view magic) {
    return size >= magic.size() && std::string_view(reinterpret_cast<const char*>(data), magic.size()) == magic;
}

// Runs `body`; an InputError is a clean rejection, everything else propagates to libFuzzer
// (an uncaught exception aborts: a finding).
template <class F>
void expectCleanOrInputError(F&& body) {
    try {
        body();
    } catch (const InputError&) {
    }
}

// A finding that is not a crash by itself (a round trip that changed): abort with a message.
[[noreturn]] inline void fail(const std::string& what) {
    std::fprintf(stderr, "ohref fuzz: %s\n", what.c_str());
    std::abort();
}

}  // namespace ohref::fuzz
