// ref/io/json_reader.h: ohref's one strict reader of JSON input (jobs, pose files, the golden
// manifest and reports, diff tolerance files).
//
// Every failure is an InputError "<file>: <JSON pointer>: <problem>" (RFC 6901 pointers, "~" and "/"
// inside a key escaped as "~0" and "~1"), or "<file>: <problem>" for the document itself, e.g.
//   "job.json: /lighting/key/intensity: expected a number, got \"bright\"".
// The text is parsed into an ordered tree (file order is kept), with a parser callback that rejects
// a key given twice in one object (nlohmann would keep the last). The typed readers name the
// pointer and quote the value (compact, cut after 60 characters) when it is not what was expected;
// object() rejects keys it was not told about, naming the keys expected there. Cross-field rules
// are the caller's: it calls fail() with the pointer of the key the user gave.
//
// Hostile text (docs/robustness.md "Inputs"): arrays and objects nest at most kMaxJsonDepth levels
// ("<file>: JSON nested deeper than 64 levels at line L, column C (byte B)"), a NUL byte anywhere
// is malformed (nlohmann would stop at it and accept "{}\0garbage"), duplicate keys are found with
// a hash set (no quadratic time on huge objects), and a quoted value is serialised only as far as
// the 60 characters a message shows.
#pragma once

#include "ref/io/input_file.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>

namespace ohref::ref {

// The deepest nesting of arrays and objects the reader accepts (the top-level value is level 1);
// ohref's own files nest at most 4 levels.
inline constexpr int kMaxJsonDepth = 64;

class JsonReader {
  public:
    using Json = nlohmann::ordered_json;

    // Parses `text`, naming `file` in every message. Throws InputError "<file>: malformed JSON at
    // line L, column C (byte B): <why>" for text that is not JSON (a NUL byte included), "<file>:
    // JSON nested deeper than 64 levels at ...", and "<file>: <pointer>: duplicate key" for a key
    // given twice in one object.
    JsonReader(std::string file, std::string_view text);
    // Reads the regular file at `path`, at most `maxBytes` (ref/io/input_file.h: InputError
    // "<path>: cannot read: ..."), and parses it.
    static JsonReader fromFile(const std::string& path, std::uint64_t maxBytes = kMaxJsonFileBytes);

    const std::string& file() const { return file_; }
    const Json& root() const { return root_; }

    // Throws InputError "<file>: <pointer>: <what>", or "<file>: <what>" for the pointer "".
    [[noreturn]] void fail(const std::string& pointer, const std::string& what) const;

    // The root, which must be an object with no key outside `allowed` ("expected a JSON object at
    // the top level, got ...").
    const Json& topObject(std::initializer_list<std::string_view> allowed) const;
    // `v` must be an object ("expected an object, got ..."); the second form also rejects every key
    // not in `allowed`: "<pointer>/<key>: unknown key (expected one of: a, b, c)".
    const Json& object(const Json& v, const std::string& pointer) const;
    const Json& object(const Json& v, const std::string& pointer, std::initializer_list<std::string_view> allowed) const;
    // `v` must be an array ("expected <what>, got ...", e.g. what = "an array of clips").
    const Json& array(const Json& v, const std::string& pointer, std::string_view what = "an array") const;

    // `obj[key]`; absent: "<pointer>: missing required key \"<key>\"" (then " (<what>)" when given).
    const Json& required(const Json& obj, const std::string& pointer, std::string_view key,
                         std::string_view what = {}) const;

    // A number ("expected a number, got ..."), as a double (JSON numbers are finite doubles: a
    // literal beyond the double range is malformed JSON).
    double number(const Json& v, const std::string& pointer) const;
    // A number that is also finite as a float ("... is not a finite float").
    float floatNumber(const Json& v, const std::string& pointer) const;
    // A float in [lo, hi], (lo, hi), [lo, hi) or (lo, hi]: "... is out of range [0, 1]".
    float floatIn(const Json& v, const std::string& pointer, float lo, float hi, bool loOpen = false,
                  bool hiOpen = false) const;
    // A float >= lo (> lo when `open`), compared as a float: "... is out of range: expected >= 0".
    float floatAtLeast(const Json& v, const std::string& pointer, float lo, bool open = false) const;
    // The same for a double.
    double numberAtLeast(const Json& v, const std::string& pointer, double lo, bool open = false) const;
    // An integer in [lo, hi] ("expected an integer, got ..."); 1920.0 counts as 1920, 1920.5 does not.
    int integerIn(const Json& v, const std::string& pointer, int lo, int hi) const;
    // A non-negative integer as JSON writes one, no fraction or exponent ("expected a whole number, got ...").
    std::uint64_t wholeNumber(const Json& v, const std::string& pointer) const;
    bool boolean(const Json& v, const std::string& pointer) const;
    std::string string(const Json& v, const std::string& pointer) const;
    std::string nonEmptyString(const Json& v, const std::string& pointer) const;
    // One of `names`, returned as its index: "expected one of \"a\", \"b\", got ...".
    int choice(const Json& v, const std::string& pointer, std::initializer_list<std::string_view> names) const;

  private:
    std::string file_;
    Json root_;
};

// `obj[key]`, or null when absent.
const JsonReader::Json* jsonFind(const JsonReader::Json& obj, std::string_view key);

// `pointer` extended by one reference token (RFC 6901 escapes) or one array index.
std::string jsonChild(const std::string& pointer, std::string_view key);
std::string jsonChild(const std::string& pointer, std::size_t index);

// A value as messages quote it: compact JSON, cut to 57 characters and "..." beyond 60 (only
// the first 61 or so characters are ever serialised).
std::string jsonCompact(const JsonReader::Json& v);

// The shortest decimal that reads back as `f` (std::to_chars' round-trip guarantee).
std::string formatFloat(float f);

}  // namespace ohref::ref
