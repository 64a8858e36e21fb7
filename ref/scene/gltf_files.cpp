#include "ref/scene/gltf_files.h"

#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/scene/limits.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>

namespace ohref::ref::gltf {

namespace {

constexpr std::uint64_t kWhole = std::numeric_limits<std::uint64_t>::max();

// glTF URIs are URI references with percent-encoding (glTF §3.3): "my%20file.png". A % not
// followed by two hex digits is refused, naming where it is.
std::string percentDecoded(const std::string& uri, const std::string& place) {
    const auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] != '%') {
            out.push_back(uri[i]);
            continue;
        }
        if (i + 2 >= uri.size() || !hex(uri[i + 1]) || !hex(uri[i + 2]))
            throw InputError(place + ": \"" + uri + "\" has a bad percent escape at byte " + std::to_string(i) +
                             " (a % must be followed by two hex digits)");
        out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
        i += 2;
    }
    if (out.find('\0') != std::string::npos) throw InputError(place + ": \"" + uri + "\" decodes to a name with a NUL byte");
    return out;
}

}  // namespace

void checkUri(const std::string& file, const std::string& uri, const std::string& place, std::uint64_t byteLength,
              ExternalFiles& files) {
    if (uri.rfind("data:", 0) == 0) {
        const std::size_t comma = uri.find(',');
        const std::uint64_t decoded = comma == std::string::npos ? 0 : (uri.size() - comma - 1) / 4 * 3;
        if (decoded > kMaxDataUriBytes)
            throw InputError(place + ": a data: URI of " + std::to_string(decoded) + " bytes, above the limit of " +
                             std::to_string(kMaxDataUriBytes) + " (docs/scene.md \"Limits\")");
        return;
    }
    const std::size_t colon = uri.find(':'), slash = uri.find('/');
    const bool scheme = colon != std::string::npos && colon > 0 && (slash == std::string::npos || colon < slash) &&
                        std::isalpha(static_cast<unsigned char>(uri[0])) &&
                        std::all_of(uri.begin(), uri.begin() + static_cast<std::ptrdiff_t>(colon), [](char c) {
                            return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
                        });
    if (scheme)
        throw InputError(place + ": uri \"" + uri + "\" is a URL (" + uri.substr(0, colon) +
                         ":); ohref reads only files beside the asset and data: URIs");
    namespace fs = std::filesystem;
    const fs::path path(percentDecoded(uri, place));
    std::error_code ec;
    const fs::path folder = fs::absolute(fs::path(file), ec).parent_path();
    if (!allowUrisOutsideAssetFolder()) {
        if (path.is_absolute() || uri.rfind('\\', 0) == 0)
            throw InputError(place + ": uri \"" + uri + "\" is an absolute path, outside the asset's folder (ohref --allow-outside-uris permits it)");
        const fs::path base = fs::weakly_canonical(folder, ec);
        const fs::path target = fs::weakly_canonical(base / path, ec);
        const auto [b, t] = std::mismatch(base.begin(), base.end(), target.begin(), target.end());
        if (b != base.end())
            throw InputError(place + ": uri \"" + uri + "\" leads outside the asset's folder (to " + target.string() +
                             "; ohref --allow-outside-uris permits it)");
    }
    // The file itself: a regular file within its limit, before tinygltf opens it.
    const fs::path named = path.is_absolute() ? path : (folder / path).lexically_normal();
    const bool image = byteLength == kWhole;
    try {
        checkInputFile(named.string(), image ? kMaxEncodedImageBytes : kMaxInputFileBytes, image ? "an image file" : "a buffer file");
    } catch (const InputError& e) {
        throw InputError(place + ": \"" + uri + "\" names " + e.what());
    }
    struct stat st {};
    if (::stat(named.c_str(), &st) == 0) {
        std::uint64_t& keep = files.keep.try_emplace({st.st_dev, st.st_ino}, 0).first->second;
        keep = std::max(keep, byteLength);
    }
}

tinygltf::FsCallbacks fileCallbacks(ExternalFiles* files) {
    tinygltf::FsCallbacks callbacks{};
    callbacks.FileExists = [](const std::string& path, void*) {
        struct stat st {};
        return !path.empty() && ::stat(path.c_str(), &st) == 0;
    };
    callbacks.ExpandFilePath = [](const std::string& path, void*) { return path; };
    callbacks.ReadWholeFile = [](std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
        auto* files = static_cast<ExternalFiles*>(user);
        try {
            struct stat st {};
            std::uint64_t keep = kWhole;
            if (::stat(path.c_str(), &st) == 0)
                if (const auto it = files->keep.find({st.st_dev, st.st_ino}); it != files->keep.end()) keep = it->second;
            const std::string bytes = readInputFile(path, keep == kWhole ? kMaxEncodedImageBytes : kMaxInputFileBytes,
                                                    keep == kWhole ? "an image file" : "a buffer file");
            // A buffer's file may hold more than its byteLength: the buffer is the first byteLength bytes.
            const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(bytes.size(), keep));
            out->assign(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
            return true;
        } catch (const InputError& e) {
            if (files->error.empty()) files->error = files->file + ": " + e.what();
            if (err) *err = e.what();
            return false;
        }
    };
    callbacks.WriteWholeFile = nullptr;
    callbacks.user_data = files;
    return callbacks;
}

}  // namespace ohref::ref::gltf
