// ref/io/text.h: joining names for messages ("expected one of: a, b, c").
#pragma once

#include <string>
#include <string_view>

namespace ohref::ref {

// The names in order, separated by `separator`; "" for none.
template <class Names>
std::string joinNames(const Names& names, std::string_view separator = ", ") {
    std::string out;
    bool first = true;
    for (const auto& n : names) {
        if (!first) out += separator;
        out += std::string_view(n);
        first = false;
    }
    return out;
}

}  // namespace ohref::ref
