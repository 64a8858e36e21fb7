// ref/io/oiio/oiio_image_library.cpp: libohref_oiio.so, the plugin of ref/io/image_library.h:
// the operations ohref needs OpenImageIO for. The only target that links OpenImageIO; it
// throws nothing across the boundary (errors come back as text).
#include "ref/io/image_library.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <exception>
#include <memory>

namespace ohref::ref {
namespace {

ImageReadResult readImage(const std::string& path, const ImageReadRequest& request) {
    ImageReadResult result;
    try {
        OIIO::ImageSpec config;
        if (request.unassociatedAlpha) config.attribute("oiio:UnassociatedAlpha", 1);
        auto in = OIIO::ImageInput::open(path, &config);
        if (!in) {
            result.status = ImageReadStatus::CannotOpen;
            result.error = OIIO::geterror();
            return result;
        }
        const OIIO::ImageSpec& spec = in->spec();
        ImageFileInfo& info = result.info;
        info.width = spec.width;
        info.height = spec.height;
        info.channels = spec.nchannels;
        for (int c = 0; c < spec.nchannels; ++c) info.channelNames.push_back(spec.channel_name(c));
        info.format = spec.format.c_str();
        info.eightBit = spec.format == OIIO::TypeDesc::UINT8;
        if (request.check) {
            result.error = request.check(info);
            if (!result.error.empty()) {
                result.status = ImageReadStatus::Refused;
                return result;
            }
        }
        const int channels = request.maxChannels > 0 ? std::min(request.maxChannels, spec.nchannels) : spec.nchannels;
        result.channelsRead = channels;
        const std::size_t samples = static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                                    static_cast<std::size_t>(channels);
        bool ok;
        if (request.samples == ImageSamples::Float) {
            result.floats.resize(samples);
            ok = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, result.floats.data());
        } else {
            result.bytes.resize(samples);
            ok = in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, result.bytes.data());
        }
        if (!ok) {
            result.status = ImageReadStatus::CannotDecode;
            result.error = in->geterror();
            result.floats.clear();
            result.bytes.clear();
            return result;
        }
        in->close();
    } catch (const std::exception& e) {
        result.status = ImageReadStatus::CannotDecode;
        result.error = e.what();
    }
    return result;
}

std::string decodeDds(std::span<const std::uint8_t> dds, int width, int height, std::vector<std::uint8_t>& out) {
    try {
        OIIO::Filesystem::IOMemReader proxy(const_cast<std::uint8_t*>(dds.data()), dds.size());
        std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::create("dds");
        if (!in) return "OpenImageIO has no DDS reader";
        // One thread: the reader's own pool would decode blocks on threads of OpenImageIO's, which
        // the frame's fixed partition knows nothing of (and ThreadSanitizer cannot see into).
        in->threads(1);
        in->set_ioproxy(&proxy);
        OIIO::ImageSpec spec;
        if (!in->open("bc7.dds", spec)) return "OpenImageIO's DDS reader refused the blocks: " + in->geterror();
        if (spec.width != width || spec.height != height || spec.nchannels != 4)
            return "OpenImageIO decoded " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " with " +
                   std::to_string(spec.nchannels) + " channels, expected " + std::to_string(width) + "x" +
                   std::to_string(height) + " RGBA";
        out.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
        if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, out.data()))
            return "OpenImageIO could not decode the blocks: " + in->geterror();
        in->close();
        return {};
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string drawLabels(std::uint8_t* rgb, int width, int height, std::span<const TextLabel> labels,
                       const std::string& fontFile) {
    try {
        // Wraps the caller's pixels: the labels are drawn into them.
        OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8), rgb);
        for (const TextLabel& label : labels)
            if (!OIIO::ImageBufAlgo::render_text(image, label.x, label.y, label.text, label.size, fontFile))
                return "cannot draw the label '" + label.text + "': " + image.geterror();
        return {};
    } catch (const std::exception& e) {
        return e.what();
    }
}

const ImageLibraryTable kTable{kImageLibraryVersion, &readImage, &decodeDds, &drawLabels};

}  // namespace
}  // namespace ohref::ref

extern "C" __attribute__((visibility("default"))) const ohref::ref::ImageLibraryTable* ohref_image_library_v1() {
    // OpenImageIO's own thread pool stays at one thread: ohref's work is partitioned by ohref
    // (raster/parallel.h), and a decode on OpenImageIO's threads is invisible to that and to
    // ThreadSanitizer. Set once, before the first image call.
    static const bool singleThreaded = OIIO::attribute("threads", 1);
    (void)singleThreaded;
    return &ohref::ref::kTable;
}
