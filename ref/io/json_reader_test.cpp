#include "ref/io/json_reader.h"

#include "ref/io/error.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace ohref::ref {
namespace {

// The message of the InputError that `f` throws ("" and a failure when it throws none).
std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return {};
}

// Each read of the file's root value `text` with the reader.
std::string readError(const std::string& text, const std::function<void(const JsonReader&, const JsonReader::Json&)>& read) {
    return errorOf([&] {
        const JsonReader r("f.json", text);
        read(r, r.root());
    });
}

// Malformed text names the file, the line, the column and the byte; a key given twice, its pointer.
TEST(JsonReader, ParseErrorsNameTheFileAndPlace) {
    EXPECT_EQ(errorOf([] { JsonReader("f.json", "{\n  \"a\": 1,\n  }\n"); }).rfind("f.json: malformed JSON at line 3, column 3 (byte 15): syntax error", 0), 0u)
        << errorOf([] { JsonReader("f.json", "{\n  \"a\": 1,\n  }\n"); });
    EXPECT_EQ(errorOf([] { JsonReader("f.json", R"({"a": 1e400})"); }), "f.json: malformed JSON: number overflow parsing '1e400'");
    EXPECT_EQ(errorOf([] { JsonReader("f.json", R"({"a": [{"b": 1, "b": 2}]})"); }), "f.json: /a/0/b: duplicate key");
    EXPECT_EQ(errorOf([] { JsonReader("f.json", R"({"x/y": {"~": 1, "~": 2}})"); }), "f.json: /x~1y/~0: duplicate key");
    EXPECT_EQ(JsonReader("f.json", R"({"b": 1, "a": 2})").root().begin().key(), "b") << "file order is kept";
}

// object() rejects keys it was not told about, with the pointer of the key and the keys expected.
TEST(JsonReader, UnknownKeysAndTypesNameThePointer) {
    const auto keys = [](const JsonReader& r, const JsonReader::Json& v) { r.topObject({"alpha", "beta"}); (void)v; };
    EXPECT_EQ(readError(R"({"alpha": 1, "gamma": 2})", keys), "f.json: /gamma: unknown key (expected one of: alpha, beta)");
    EXPECT_EQ(readError("[1, 2]", keys), "f.json: expected a JSON object at the top level, got [1,2]");
    EXPECT_EQ(readError(R"({"a": "x"})", [](const JsonReader& r, const JsonReader::Json& v) { r.number(v["a"], "/a"); }),
              "f.json: /a: expected a number, got \"x\"");
    EXPECT_EQ(readError(R"({"a": 1})", [](const JsonReader& r, const JsonReader::Json& v) { r.boolean(v["a"], "/a"); }),
              "f.json: /a: expected true or false, got 1");
    EXPECT_EQ(readError(R"({"a": {}})", [](const JsonReader& r, const JsonReader::Json& v) { r.required(v["a"], "/a", "name"); }),
              "f.json: /a: missing required key \"name\"");
    EXPECT_EQ(readError(R"({"a": 5})", [](const JsonReader& r, const JsonReader::Json& v) { r.array(v["a"], "/a", "an array of clips"); }),
              "f.json: /a: expected an array of clips, got 5");
    const std::string longString = "\"" + std::string(80, 'x') + "\"";
    EXPECT_EQ(readError("{\"a\": " + longString + "}", [](const JsonReader& r, const JsonReader::Json& v) { r.number(v["a"], "/a"); }),
              "f.json: /a: expected a number, got \"" + std::string(56, 'x') + "...");
}

// Ranges: brackets in the message, float bounds compared as floats, integers exact.
TEST(JsonReader, RangesAndIntegers) {
    const JsonReader r("f.json", R"({"half": 0.5, "big": 1e300, "neg": -1, "whole": 1920.0, "frac": 1920.5, "huge": 18446744073709551615})");
    const JsonReader::Json& v = r.root();
    EXPECT_EQ(r.floatIn(v["half"], "/half", 0.0f, 1.0f), 0.5f);
    EXPECT_EQ(errorOf([&] { r.floatIn(v["half"], "/half", 0.5f, 1.0f, true); }), "f.json: /half: 0.5 is out of range (0.5, 1]");
    EXPECT_EQ(errorOf([&] { r.floatNumber(v["big"], "/big"); }), "f.json: /big: 1e+300 is not a finite float");
    EXPECT_EQ(r.number(v["big"], "/big"), 1e300);
    EXPECT_EQ(errorOf([&] { r.floatAtLeast(v["neg"], "/neg", 0.0f, true); }), "f.json: /neg: -1 is out of range: expected > 0");
    EXPECT_EQ(errorOf([&] { r.numberAtLeast(v["neg"], "/neg", 0.0); }), "f.json: /neg: -1 is out of range: expected >= 0");
    EXPECT_EQ(r.integerIn(v["whole"], "/whole", 1, 16384), 1920);
    EXPECT_EQ(errorOf([&] { r.integerIn(v["frac"], "/frac", 1, 16384); }), "f.json: /frac: expected an integer, got 1920.5");
    EXPECT_EQ(errorOf([&] { r.integerIn(v["huge"], "/huge", 1, 16384); }),
              "f.json: /huge: 18446744073709551615 is out of range [1, 16384]");
    EXPECT_EQ(r.wholeNumber(v["huge"], "/huge"), 18446744073709551615ull);
    EXPECT_EQ(errorOf([&] { r.wholeNumber(v["whole"], "/whole"); }), "f.json: /whole: expected a whole number, got 1920.0");
    EXPECT_EQ(errorOf([&] { r.choice(v["half"], "/half", {"high", "low"}); }),
              "f.json: /half: expected one of \"high\", \"low\", got 0.5");
}

TEST(JsonReader, ReadsFilesAndNamesAMissingOne) {
    EXPECT_NE(errorOf([] { JsonReader::fromFile("/nonexistent/ohref/f.json"); }).find("/nonexistent/ohref/f.json: cannot read"),
              std::string::npos);
}

}  // namespace
}  // namespace ohref::ref
