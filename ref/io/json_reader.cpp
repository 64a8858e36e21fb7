#include "ref/io/json_reader.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/text.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

namespace ohref::ref {

namespace {

using Json = JsonReader::Json;

// One open object or array while parsing, for duplicate-key detection and its pointer.
struct ParseFrame {
    bool isObject = false;
    std::vector<std::string> keys;  // keys seen so far (objects)
    std::string key;                // the current key (objects)
    long index = -1;                // the current element (arrays)
};

// nlohmann's text is "[json.exception.parse_error.101] parse error at line L, column C: why";
// the message keeps "at line L, column C", adds the byte and drops the exception's name.
std::string parseErrorText(const Json::parse_error& e) {
    std::string what = e.what();
    if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    if (what.starts_with("parse error")) what = what.substr(std::string_view("parse error").size());
    const std::string byte = " (byte " + std::to_string(e.byte) + ")";
    if (const size_t p = what.find(": "); what.starts_with(" at line") && p != std::string::npos)
        what = what.substr(0, p) + byte + what.substr(p);
    else
        what += byte;
    return "malformed JSON" + what;
}

// Below the bound: value < lo, or value <= lo for an open bound.
template <class T>
bool below(T value, T lo, bool open) {
    return open ? value <= lo : value < lo;
}

std::string formatDouble(double d) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, d);
    return std::string(buf, res.ptr);
}

}  // namespace

std::string formatFloat(float f) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, f);
    return std::string(buf, res.ptr);
}

JsonReader::JsonReader(std::string file, std::string_view text) : file_(std::move(file)) {
    std::vector<ParseFrame> stack;
    const auto elementStarts = [&] {
        if (!stack.empty() && !stack.back().isObject) ++stack.back().index;
    };
    const Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
        switch (event) {
        case Json::parse_event_t::object_start: elementStarts(); stack.push_back({true, {}, {}, -1}); break;
        case Json::parse_event_t::array_start: elementStarts(); stack.push_back({false, {}, {}, -1}); break;
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end: stack.pop_back(); break;
        case Json::parse_event_t::value: elementStarts(); break;
        case Json::parse_event_t::key: {
            ParseFrame& top = stack.back();
            top.key = parsed.get<std::string>();
            for (const std::string& k : top.keys) {
                if (k != top.key) continue;
                std::string pointer;
                for (const ParseFrame& f : stack)
                    pointer = f.isObject ? jsonChild(pointer, f.key) : jsonChild(pointer, static_cast<size_t>(f.index));
                fail(pointer, "duplicate key");
            }
            top.keys.push_back(top.key);
            break;
        }
        }
        return true;
    };
    try {
        root_ = Json::parse(text, callback);
    } catch (const Json::parse_error& e) {
        fail("", parseErrorText(e));
    } catch (const Json::exception& e) {
        // Number overflow ("1e400") and the like: no position from nlohmann, so the text it quotes.
        std::string what = e.what();
        if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        fail("", "malformed JSON: " + what);
    }
}

JsonReader JsonReader::fromFile(const std::string& path) {
    return JsonReader(path, readFile(path));
}

void JsonReader::fail(const std::string& pointer, const std::string& what) const {
    throw InputError(file_ + ": " + (pointer.empty() ? std::string() : pointer + ": ") + what);
}

const Json& JsonReader::topObject(std::initializer_list<std::string_view> allowed) const {
    if (!root_.is_object()) fail("", "expected a JSON object at the top level, got " + jsonCompact(root_));
    return object(root_, "", allowed);
}

const Json& JsonReader::object(const Json& v, const std::string& pointer) const {
    if (!v.is_object()) fail(pointer, "expected an object, got " + jsonCompact(v));
    return v;
}

const Json& JsonReader::object(const Json& v, const std::string& pointer,
                               std::initializer_list<std::string_view> allowed) const {
    object(v, pointer);
    for (const auto& [key, value] : v.items()) {
        bool known = false;
        for (std::string_view a : allowed) known = known || key == a;
        if (!known) fail(jsonChild(pointer, key), "unknown key (expected one of: " + joinNames(allowed) + ")");
    }
    return v;
}

const Json& JsonReader::array(const Json& v, const std::string& pointer, std::string_view what) const {
    if (!v.is_array()) fail(pointer, "expected " + std::string(what) + ", got " + jsonCompact(v));
    return v;
}

const Json* jsonFind(const Json& obj, std::string_view key) {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

const Json& JsonReader::required(const Json& obj, const std::string& pointer, std::string_view key,
                                 std::string_view what) const {
    const Json* v = jsonFind(obj, key);
    if (!v)
        fail(pointer, "missing required key \"" + std::string(key) + "\"" +
                          (what.empty() ? std::string() : " (" + std::string(what) + ")"));
    return *v;
}

double JsonReader::number(const Json& v, const std::string& pointer) const {
    if (!v.is_number()) fail(pointer, "expected a number, got " + jsonCompact(v));
    return v.get<double>();
}

float JsonReader::floatNumber(const Json& v, const std::string& pointer) const {
    const double d = number(v, pointer);
    const float f = static_cast<float>(d);
    if (!std::isfinite(d) || !std::isfinite(f)) fail(pointer, jsonCompact(v) + " is not a finite float");
    return f;
}

float JsonReader::floatIn(const Json& v, const std::string& pointer, float lo, float hi, bool loOpen,
                          bool hiOpen) const {
    const float f = floatNumber(v, pointer);
    if (below(f, lo, loOpen) || (hiOpen ? f >= hi : f > hi))
        fail(pointer, jsonCompact(v) + " is out of range " + (loOpen ? "(" : "[") + formatFloat(lo) + ", " + formatFloat(hi) +
                          (hiOpen ? ")" : "]"));
    return f;
}

float JsonReader::floatAtLeast(const Json& v, const std::string& pointer, float lo, bool open) const {
    const float f = floatNumber(v, pointer);
    if (below(f, lo, open))
        fail(pointer, jsonCompact(v) + " is out of range: expected " + (open ? "> " : ">= ") + formatFloat(lo));
    return f;
}

double JsonReader::numberAtLeast(const Json& v, const std::string& pointer, double lo, bool open) const {
    const double d = number(v, pointer);
    if (below(d, lo, open))
        fail(pointer, jsonCompact(v) + " is out of range: expected " + (open ? "> " : ">= ") + formatDouble(lo));
    return d;
}

int JsonReader::integerIn(const Json& v, const std::string& pointer, int lo, int hi) const {
    if (!v.is_number()) fail(pointer, "expected an integer, got " + jsonCompact(v));
    double d = 0.0;
    if (v.is_number_unsigned()) {
        const auto u = v.get<std::uint64_t>();
        d = u > static_cast<std::uint64_t>(hi) ? static_cast<double>(hi) + 1.0 : static_cast<double>(u);
    } else if (v.is_number_integer()) {
        d = static_cast<double>(v.get<std::int64_t>());
    } else {
        d = v.get<double>();
        if (!std::isfinite(d) || d != std::floor(d)) fail(pointer, "expected an integer, got " + jsonCompact(v));
    }
    if (d < lo || d > hi)
        fail(pointer, jsonCompact(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(d);
}

std::uint64_t JsonReader::wholeNumber(const Json& v, const std::string& pointer) const {
    if (!v.is_number_unsigned()) fail(pointer, "expected a whole number, got " + jsonCompact(v));
    return v.get<std::uint64_t>();
}

bool JsonReader::boolean(const Json& v, const std::string& pointer) const {
    if (!v.is_boolean()) fail(pointer, "expected true or false, got " + jsonCompact(v));
    return v.get<bool>();
}

std::string JsonReader::string(const Json& v, const std::string& pointer) const {
    if (!v.is_string()) fail(pointer, "expected a string, got " + jsonCompact(v));
    return v.get<std::string>();
}

std::string JsonReader::nonEmptyString(const Json& v, const std::string& pointer) const {
    std::string s = string(v, pointer);
    if (s.empty()) fail(pointer, "expected a non-empty string");
    return s;
}

int JsonReader::choice(const Json& v, const std::string& pointer, std::initializer_list<std::string_view> names) const {
    std::string quoted;
    for (std::string_view n : names) quoted += (quoted.empty() ? "\"" : ", \"") + std::string(n) + "\"";
    if (!v.is_string()) fail(pointer, "expected one of " + quoted + ", got " + jsonCompact(v));
    int i = 0;
    for (std::string_view n : names) {
        if (v.get<std::string>() == n) return i;
        ++i;
    }
    fail(pointer, "expected one of " + quoted + ", got " + jsonCompact(v));
}

std::string jsonChild(const std::string& pointer, std::string_view key) {
    std::string out = pointer + "/";
    for (char ch : key) {
        if (ch == '~') out += "~0";
        else if (ch == '/') out += "~1";
        else out += ch;
    }
    return out;
}

std::string jsonChild(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
}

std::string jsonCompact(const Json& v) {
    std::string s = v.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

}  // namespace ohref::ref
