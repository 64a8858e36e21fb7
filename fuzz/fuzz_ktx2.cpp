// fuzz/fuzz_ktx2.cpp: KTX2 textures, as a glTF image or `ohref texture` reads them.
//
// Decodes the bytes with ref::decodeTexture (the KTX2 container, Zstandard levels, BC7 through
// OpenImageIO's DDS reader, BC5, the sRGB decode; PNG and JPEG when the bytes are not KTX2). An
// InputError is the expected outcome of bad input; any other exception, a crash, a sanitizer
// report, a leak, a hang or an allocation past -rss_limit_mb is a finding, and so is a decoded
// texture whose levels do not follow its level 0 (KTX2: the file's own levels, never more than
// the full chain) or whose 8-bit image is not level 0's size. Seeds: the KTX2 files of
// ../shared/assets/ktx2 and a 4x4 BC7 file written by fuzz/make-corpus.sh.
#include "fuzz/fuzz_util.h"
#include "ref/scene/texture_file.h"

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ohref;
    const std::vector<unsigned char> bytes(data, data + size);
    fuzz::expectCleanOrInputError([&] {
        const ref::Texture t = ref::decodeTexture(bytes, "input.ktx2", "input");
        if (!t.levels) return;
        const auto& levels = t.levels->levels;
        if (levels.empty() || levels[0].width != t.image.width || levels[0].height != t.image.height)
            fuzz::fail("a KTX2's 8-bit image is not its level 0's size");
        for (std::size_t l = 1; l < levels.size(); ++l)
            if (levels[l].width != std::max(1, levels[0].width >> l) || levels[l].height != std::max(1, levels[0].height >> l))
                fuzz::fail("a KTX2 level does not follow level 0");
    });
    return 0;
}
