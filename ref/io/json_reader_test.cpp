#include "ref/io/json_reader.h"
#include "tests/support/input_error.h"

#include "ref/io/error.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace ohref::ref {
namespace {

// The message of the InputError that `f` throws ("" and a failure when it throws none).
const auto errorOf = [](const auto& f) { return testutil::inputErrorOf(f); };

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

// Hostile text (docs/robustness.md "Inputs"): 80 000 levels of nesting overflowed the stack when a
// message quoted the value; now anything deeper than 64 levels is refused at the parse, naming the
// place, and 64 levels still parse (and quote).
TEST(JsonReader, NestingDeeperThan64LevelsIsRefusedWithItsPlace) {
    const auto nested = [](int levels) { return std::string(levels, '[') + std::string(levels, ']'); };
    EXPECT_EQ(errorOf([&] { JsonReader("f.json", nested(80000)); }), "f.json: JSON nested deeper than 64 levels at line 1, column 65 (byte 65)");
    EXPECT_EQ(errorOf([&] { JsonReader("f.json", "{\n\"camera\": {\"fovY\": " + nested(80000) + "}}"); }),
              "f.json: JSON nested deeper than 64 levels at line 2, column 82 (byte 84)");
    // Brackets inside strings (escaped quotes included) do not count.
    EXPECT_NO_THROW(JsonReader("f.json", "{\"a\": \"\\\"" + std::string(100, '[') + "\"}"));
    const JsonReader deep("f.json", "{\"a\": " + nested(63) + "}");
    EXPECT_EQ(errorOf([&] { deep.number(deep.root()["a"], "/a"); }), "f.json: /a: expected a number, got " + nested(57).substr(0, 57) + "...");
}

// nlohmann reads a NUL byte as the end of the input, so "{}\0garbage" was accepted: a NUL byte is
// malformed wherever it is.
TEST(JsonReader, ANulByteIsMalformedWhereverItIs) {
    EXPECT_EQ(errorOf([] { JsonReader("f.json", std::string("{\"a\": 1}\0garbage", 17)); }),
              "f.json: malformed JSON at line 1, column 9 (byte 9): a NUL byte (JSON text holds none)");
    EXPECT_EQ(errorOf([] { JsonReader("f.json", std::string("{\"a\": \"x\0y\"}", 12)); }),
              "f.json: malformed JSON at line 1, column 9 (byte 9): a NUL byte (JSON text holds none)");
    EXPECT_NE(errorOf([] { JsonReader("f.json", "{\"a\": 1} garbage"); }).find("f.json: malformed JSON at line 1"), std::string::npos);
}

// Huge values: 90 000 keys in one object parse (a hash set per object, not a linear search per
// key, which took 20 s), a key given twice among them is still found, and a message quotes a huge array or
// string without serialising it whole.
TEST(JsonReader, HugeObjectsParseAndHugeValuesAreQuotedCut) {
    std::string text = "{";
    for (int i = 0; i < 90000; ++i) text += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
    const JsonReader r("f.json", text + "}");
    EXPECT_EQ(r.root().size(), 90000u);
    EXPECT_EQ(r.root().begin().key(), "k0");
    EXPECT_EQ(errorOf([&] { JsonReader("f.json", text + ",\"k89999\":1}"); }), "f.json: /k89999: duplicate key");
    std::string ones;
    for (int i = 0; i < 1000000; ++i) ones += "1,";
    const JsonReader big("f.json", "{\"a\": [" + ones + "1], \"s\": \"" + std::string(1000, 'y') + "\"}");
    EXPECT_EQ(errorOf([&] { big.string(big.root()["a"], "/a"); }).size(), std::string("f.json: /a: expected a string, got ").size() + 60);
    EXPECT_EQ(jsonCompact(big.root()["s"]), "\"" + std::string(56, 'y') + "...");
    // nlohmann's own messages quote the token: cut too.
    EXPECT_EQ(errorOf([] { JsonReader("f.json", "[" + std::string(100000, '9') + "]"); }),
              "f.json: malformed JSON: number overflow parsing '" + std::string(57, '9') + "...'");
    EXPECT_EQ(jsonCompact(JsonReader::Json::parse(R"({"a":[1,2.5,"x",null,true],"b":{}})")), R"({"a":[1,2.5,"x",null,true],"b":{}})");
}

TEST(JsonReader, ReadsFilesAndNamesAMissingOne) {
    EXPECT_NE(errorOf([] { JsonReader::fromFile("/nonexistent/ohref/f.json"); }).find("/nonexistent/ohref/f.json: cannot read"),
              std::string::npos);
}

}  // namespace
}  // namespace ohref::ref
