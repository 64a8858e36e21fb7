#include "ref/io/image_library.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

namespace ohref::ref {

namespace {

namespace fs = std::filesystem;

struct Loaded {
    const ImageLibraryTable* table = nullptr;
    std::string path;
};

Loaded& loaded() {
    static Loaded state;
    return state;
}

std::mutex& loadMutex() {
    static std::mutex mutex;
    return mutex;
}

std::string joinTried(const std::vector<std::string>& tried) {
    std::string all;
    for (const std::string& t : tried) all += "\n  " + t;
    return all;
}

Loaded load() {
    std::vector<std::string> tried;
    for (const std::string& candidate : imageLibraryCandidates()) {
        std::error_code ec;
        if (!fs::is_regular_file(candidate, ec)) {
            tried.push_back(candidate + " (not there)");
            continue;
        }
        // RTLD_LOCAL: OpenImageIO's symbols stay the plugin's own. Never closed: its
        // libraries' destructors run at exit as those of a linked library would.
        void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = ::dlerror();
            tried.push_back(candidate + " (" + (why ? why : "dlopen failed") + ")");
            continue;
        }
        using Entry = const ImageLibraryTable* (*)();
        const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "ohref_image_library_v1"));
        const ImageLibraryTable* table = entry ? entry() : nullptr;
        if (!table || table->version != kImageLibraryVersion) {
            tried.push_back(candidate + " (not ohref's image library version " + std::to_string(kImageLibraryVersion) + ")");
            continue;
        }
        return {table, candidate};
    }
    throw MissingLibraryError(std::string("cannot load ") + kImageLibraryFile +
                              ", the OpenImageIO plugin this operation needs (ohref's installation is incomplete); tried:" +
                              joinTried(tried));
}

std::string executableFolder() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string() : exe.parent_path().string();
}

}  // namespace

std::vector<std::string> imageLibraryCandidates() {
    if (const char* path = std::getenv("OHREF_IMAGE_LIBRARY"); path && *path) return {path};
    std::vector<std::string> out;
    if (const std::string folder = executableFolder(); !folder.empty()) {
        out.push_back((fs::path(folder) / kImageLibraryFile).string());
        out.push_back((fs::path(folder) / ".." / "lib" / "ohref" / kImageLibraryFile).lexically_normal().string());
    }
#ifdef OHREF_IMAGE_LIBRARY_BUILD_DIR
    const std::string built = (fs::path(OHREF_IMAGE_LIBRARY_BUILD_DIR) / kImageLibraryFile).string();
    if (std::find(out.begin(), out.end(), built) == out.end()) out.push_back(built);
#endif
    return out;
}

const ImageLibraryTable& imageLibrary() {
    // A failed load is not remembered: each operation that needs the plugin reports it.
    std::lock_guard<std::mutex> lock(loadMutex());
    Loaded& state = loaded();
    if (!state.table) state = load();
    return *state.table;
}

std::string imageLibraryPath() {
    std::lock_guard<std::mutex> lock(loadMutex());
    return loaded().path;
}

}  // namespace ohref::ref
