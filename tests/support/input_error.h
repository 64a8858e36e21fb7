// tests/support/input_error.h: the message of the InputError a call throws, for tests of messages.
#pragma once

#include "ref/io/error.h"

#include <gtest/gtest.h>

#include <string>

namespace ohref::ref::testutil {

// The message of the InputError `f` throws, or "" (and a test failure) when it throws none.
template <class F>
std::string inputErrorOf(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return "";
}

// The message of the InputError `f` throws, or "" when it throws none (for tests where no error
// is also an answer).
template <class F>
std::string inputErrorOrEmpty(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace ohref::ref::testutil
