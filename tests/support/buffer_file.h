// tests/support/buffer_file.h: a buffer of a file written by ohref, read back with ohref's own input
// reader (ref/frame/pass_inputs.h) for the job's size and format, and its bytes, to compare two
// buffers bit for bit (test-only, header-only).
#pragma once

#include "ref/frame/frame.h"
#include "ref/frame/pass_inputs.h"

#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace ohref::testing {

// The pixels (or, for posed vertices, the vertex floats) of a loaded buffer as bytes.
inline std::string bytesOf(const ref::BufferData& data) {
    return std::visit(
        [](const auto& b) -> std::string {
            if constexpr (std::is_same_v<std::decay_t<decltype(b)>, ref::PosedVertexFile>) {
                std::string out;
                for (const ref::PosedVertexPrimitive& p : b.primitives)
                    out.append(reinterpret_cast<const char*>(p.vertices.data()), p.vertices.size() * sizeof(float));
                return out;
            } else {
                return std::string(reinterpret_cast<const char*>(b.pixels.data()), b.pixels.size() * sizeof(b.pixels[0]));
            }
        },
        data);
}

// Buffer `buffer` of `file` (the layer of that name), checked against the job's size and format.
inline ref::BufferData loadBuffer(const std::string& file, const std::string& buffer, const ref::Job& job) {
    const std::vector<ref::BufferDesc> descs = ref::frameBufferDescs(job);
    return ref::loadGivenBuffer({buffer, file, buffer}, *ref::findBuffer(descs, buffer)).data;
}

inline std::string bufferBytes(const std::string& file, const std::string& buffer, const ref::Job& job) {
    return bytesOf(loadBuffer(file, buffer, job));
}

}  // namespace ohref::testing
