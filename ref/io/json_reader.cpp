#include "ref/io/json_reader.h"

#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/io/text.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <vector>

namespace ohref::ref {

namespace {

using Json = JsonReader::Json;

// The SAX handler that builds the ordered tree (nlohmann::json::sax_parse), in place of nlohmann's
// own DOM builder: that one inserts each key through ordered_map::emplace, a linear search of the
// object's keys so far, which makes a hostile object of 90 000 keys (a 1 MiB job) take 20 s. Here
// a hash set per open object finds a key given twice, and the value is appended to the object's
// vector directly. The values and number types are the ones nlohmann's builder makes.
class TreeBuilder {
  public:
    using number_integer_t = Json::number_integer_t;
    using number_unsigned_t = Json::number_unsigned_t;
    using number_float_t = Json::number_float_t;
    using string_t = Json::string_t;
    using binary_t = Json::binary_t;

    TreeBuilder(const JsonReader& reader, Json& root) : reader_(reader), root_(root) {}

    bool null() { return put(Json(nullptr)), true; }
    bool boolean(bool b) { return put(Json(b)), true; }
    bool number_integer(number_integer_t v) { return put(Json(v)), true; }
    bool number_unsigned(number_unsigned_t v) { return put(Json(v)), true; }
    bool number_float(number_float_t v, const string_t&) { return put(Json(v)), true; }
    bool string(string_t& v) { return put(Json(std::move(v))), true; }
    bool binary(binary_t& v) { return put(Json::binary(std::move(v))), true; }
    bool start_object(std::size_t) {
        frames_.push_back({put(Json::object()), true, {}, {}, -1});
        return true;
    }
    bool key(string_t& k) {
        Frame& top = frames_.back();
        top.key = k;
        if (!top.keys.insert(k).second) reader_.fail(pointer(), "duplicate key");
        return true;
    }
    bool end_object() { return frames_.pop_back(), true; }
    bool start_array(std::size_t) {
        frames_.push_back({put(Json::array()), false, {}, {}, -1});
        return true;
    }
    bool end_array() { return frames_.pop_back(), true; }
    template <class Exception>
    bool parse_error(std::size_t, const std::string&, const Exception& e) {
        throw e;
    }

  private:
    // One open object or array: where it is, and for its pointer the current key or index.
    struct Frame {
        Json* value;
        bool isObject;
        std::unordered_set<std::string> keys;  // keys seen so far (objects)
        std::string key;                       // the current key (objects)
        long index;                            // the current element (arrays)
    };

    // Places `v` as the root, the current key's value or the next element; returns where it went.
    // A pointer into a parent stays valid: only the innermost open container grows.
    Json* put(Json&& v) {
        if (frames_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        Frame& top = frames_.back();
        if (top.isObject) {
            auto& object = top.value->get_ref<Json::object_t&>();
            object.emplace_back(top.key, std::move(v));  // ordered_map is a vector of (key, value)
            return &object.back().second;
        }
        auto& array = top.value->get_ref<Json::array_t&>();
        ++top.index;
        array.push_back(std::move(v));
        return &array.back();
    }

    std::string pointer() const {
        std::string out;
        for (const Frame& f : frames_) out = f.isObject ? jsonChild(out, f.key) : jsonChild(out, static_cast<std::size_t>(f.index));
        return out;
    }

    const JsonReader& reader_;
    Json& root_;
    std::vector<Frame> frames_;
};

// nlohmann quotes the offending token in its message ("number overflow parsing '1e400'", "last
// read: '...'"), whole: a 2 MB number would make a 2 MB message. The quoted text is cut at 60.
std::string cutQuotedToken(std::string what) {
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    if (open == std::string::npos || close <= open + 61) return what;
    return what.substr(0, open + 1 + 57) + "..." + what.substr(close);
}

// nlohmann's text is "[json.exception.parse_error.101] parse error at line L, column C: why";
// the message keeps "at line L, column C", adds the byte and drops the exception's name.
std::string parseErrorText(const Json::parse_error& e) {
    std::string what = cutQuotedToken(e.what());
    if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    if (what.starts_with("parse error")) what = what.substr(std::string_view("parse error").size());
    const std::string byte = " (byte " + std::to_string(e.byte) + ")";
    if (const size_t p = what.find(": "); what.starts_with(" at line") && p != std::string::npos)
        what = what.substr(0, p) + byte + what.substr(p);
    else
        what += byte;
    return "malformed JSON" + what;
}

// "at line L, column C (byte B)" of the byte at `offset`, counted as nlohmann counts them (from 1).
std::string position(std::string_view text, std::size_t offset) {
    std::size_t line = 1, lineStart = 0;
    for (std::size_t i = 0; i < offset; ++i)
        if (text[i] == '\n') ++line, lineStart = i + 1;
    return "at line " + std::to_string(line) + ", column " + std::to_string(offset - lineStart + 1) + " (byte " +
           std::to_string(offset + 1) + ")";
}

// What the text holds that nlohmann would mishandle, found in one pass before it parses: a NUL
// byte (nlohmann reads one as the end of the input, so "{}\0garbage" would pass; JSON text holds
// none, not even inside a string, where control characters must be escaped) and an array or
// object opened deeper than kMaxJsonDepth (nlohmann parses any depth, but serialising such a value,
// as a message quoting it would, recurses once per level and overflows the stack).
void checkBytesAndDepth(const JsonReader& r, std::string_view text) {
    int depth = 0;
    bool inString = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\0') r.fail("", "malformed JSON " + position(text, i) + ": a NUL byte (JSON text holds none)");
        if (inString) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth)
                r.fail("", "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels " + position(text, i));
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

// The compact JSON of `v` into `out`, as nlohmann's dump(-1) writes it, stopping once `out` is
// longer than `budget`: a message quotes 60 characters, so a huge or deep value is never
// serialised whole (and never recursed into beyond kMaxJsonDepth).
void compactInto(const Json& v, std::string& out, std::size_t budget, int depth) {
    const auto scalar = [&](const Json& x) { out += x.dump(-1, ' ', false, Json::error_handler_t::replace); };
    const auto string = [&](const std::string& s) {
        // A long string is cut before it is escaped: what follows the cut is beyond the budget.
        scalar(Json(s.size() > budget ? s.substr(0, budget + 4) : s));
    };
    if (out.size() > budget) return;
    if (depth > kMaxJsonDepth) {
        out += "...";
        return;
    }
    if (v.is_object()) {
        out += '{';
        bool first = true;
        for (auto it = v.begin(); it != v.end() && out.size() <= budget; ++it) {
            if (!first) out += ',';
            first = false;
            string(it.key());
            out += ':';
            compactInto(it.value(), out, budget, depth + 1);
        }
        out += '}';
    } else if (v.is_array()) {
        out += '[';
        for (std::size_t i = 0; i < v.size() && out.size() <= budget; ++i) {
            if (i) out += ',';
            compactInto(v[i], out, budget, depth + 1);
        }
        out += ']';
    } else if (v.is_string()) {
        string(v.get_ref<const std::string&>());
    } else {
        scalar(v);
    }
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
    checkBytesAndDepth(*this, text);
    try {
        TreeBuilder builder(*this, root_);
        Json::sax_parse(text, &builder);
    } catch (const Json::parse_error& e) {
        fail("", parseErrorText(e));
    } catch (const Json::exception& e) {
        // Number overflow ("1e400") and the like: no position from nlohmann, so the text it quotes.
        std::string what = e.what();
        if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        fail("", "malformed JSON: " + cutQuotedToken(what));
    }
}

JsonReader JsonReader::fromFile(const std::string& path, std::uint64_t maxBytes) {
    return JsonReader(path, readInputFile(path, maxBytes, "a JSON file"));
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
    std::string s;
    compactInto(v, s, 60, 1);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

}  // namespace ohref::ref
