#include "ref/scene/facs.h"

#include <cctype>
#include <string>

namespace ohref::ref {

const std::array<std::string_view, kFacsCount> kFacsNames = {
    "browDownLeft",      "browDownRight",     "browInnerUp",       "browOuterUpLeft",
    "browOuterUpRight",  "cheekPuff",         "cheekSquintLeft",   "cheekSquintRight",
    "eyeBlinkLeft",      "eyeBlinkRight",     "eyeLookDownLeft",   "eyeLookDownRight",
    "eyeLookInLeft",     "eyeLookInRight",    "eyeLookOutLeft",    "eyeLookOutRight",
    "eyeLookUpLeft",     "eyeLookUpRight",    "eyeSquintLeft",     "eyeSquintRight",
    "eyeWideLeft",       "eyeWideRight",      "jawForward",        "jawLeft",
    "jawOpen",           "jawRight",          "mouthClose",        "mouthDimpleLeft",
    "mouthDimpleRight",  "mouthFrownLeft",    "mouthFrownRight",   "mouthFunnel",
    "mouthLeft",         "mouthLowerDownLeft", "mouthLowerDownRight", "mouthPressLeft",
    "mouthPressRight",   "mouthPucker",       "mouthRight",        "mouthRollLower",
    "mouthRollUpper",    "mouthShrugLower",   "mouthShrugUpper",   "mouthSmileLeft",
    "mouthSmileRight",   "mouthStretchLeft",  "mouthStretchRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "noseSneerLeft",     "noseSneerRight",    "tongueOut",
};

namespace {

// Lower-case, without separators.
std::string squash(std::string_view s) {
    std::string out;
    for (char c : s) {
        if (c == '_' || c == '-' || c == ' ' || c == '.') continue;
        out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
    return out;
}

bool endsWith(const std::string& s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int lookup(const std::string& key) {
    for (int i = 0; i < kFacsCount; ++i)
        if (squash(kFacsNames[i]) == key) return i;
    return -1;
}

// An exact squashed match, else a short side suffix: "eyeblinkl" for eyeBlinkLeft. The suffix
// is tried only after the exact match, since "mouthFunnel" and "mouthPucker" end in l and r.
int lookupWithSide(const std::string& key) {
    if (const int exact = lookup(key); exact >= 0) return exact;
    if (endsWith(key, "l")) return lookup(key.substr(0, key.size() - 1) + "left");
    if (endsWith(key, "r")) return lookup(key.substr(0, key.size() - 1) + "right");
    return -1;
}

}  // namespace

int facsIndex(std::string_view targetName) {
    // Strip a namespace prefix such as "blendShape1." or "head_geo.": everything up to the last '.'.
    if (const auto dot = targetName.rfind('.'); dot != std::string_view::npos) targetName = targetName.substr(dot + 1);
    const std::string key = squash(targetName);
    if (const int i = lookupWithSide(key); i >= 0) return i;
    for (std::string_view prefix : {"arkit", "bs"})
        if (key.rfind(prefix, 0) == 0)
            if (const int i = lookupWithSide(key.substr(prefix.size())); i >= 0) return i;
    return -1;
}

}  // namespace ohref::ref
