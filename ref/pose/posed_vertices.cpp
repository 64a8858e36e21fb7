#include "ref/pose/posed_vertices.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace ohref::ref {

namespace {

constexpr std::size_t kHeaderBytes = 16, kRecordBytes = 32;
constexpr std::uint32_t kCulledFlag = 1u, kBackgroundFlag = 2u;

// Little-endian stores and loads, whatever the host's order.
void putU32(std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void putF32(std::string& out, float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    putU32(out, v);
}

std::uint32_t getU32(const std::string& in, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
    return v;
}

float getF32(const std::string& in, std::size_t at) {
    const std::uint32_t v = getU32(in, at);
    float f;
    std::memcpy(&f, &v, 4);
    return f;
}

std::string describe(std::uint32_t node, std::uint32_t mesh, std::uint32_t prim, std::size_t count) {
    return "node " + std::to_string(node) + ", mesh " + std::to_string(mesh) + ", primitive " + std::to_string(prim) + " (" +
           std::to_string(count) + " vertices)";
}

}  // namespace

PosedVertexFile posedVertices(const PosedScene& posed) {
    PosedVertexFile file;
    for (const PosedMesh& mesh : posed.meshes)
        for (const PosedPrimitive& p : mesh.primitives) {
            PosedVertexPrimitive out;
            out.node = static_cast<std::uint32_t>(p.node);
            out.mesh = static_cast<std::uint32_t>(p.mesh);
            out.primitive = static_cast<std::uint32_t>(p.primitive);
            out.flags = (mesh.culled ? kCulledFlag : 0u) | (mesh.background ? kBackgroundFlag : 0u);
            out.vertices.reserve(p.positions.size() * kPosedFloatsPerVertex);
            for (std::size_t v = 0; v < p.positions.size(); ++v) {
                const glm::vec3 n = v < p.normals.size() ? p.normals[v] : glm::vec3(0.0f);
                const glm::vec4 t = v < p.tangents.size() ? p.tangents[v] : glm::vec4(0.0f);
                for (float f : {p.positions[v].x, p.positions[v].y, p.positions[v].z, n.x, n.y, n.z, t.x, t.y, t.z, t.w})
                    out.vertices.push_back(f);
            }
            file.primitives.push_back(std::move(out));
        }
    return file;
}

void writePosedVertices(const std::string& path, const PosedVertexFile& file) {
    std::string bytes(kPosedVerticesMagic, sizeof kPosedVerticesMagic);
    putU32(bytes, kPosedVerticesVersion);
    putU32(bytes, static_cast<std::uint32_t>(file.primitives.size()));
    for (const PosedVertexPrimitive& p : file.primitives) {
        for (std::uint32_t v : {p.node, p.mesh, p.primitive, static_cast<std::uint32_t>(p.vertexCount()), p.flags, 0u, 0u, 0u})
            putU32(bytes, v);
    }
    for (const PosedVertexPrimitive& p : file.primitives)
        for (float f : p.vertices) putF32(bytes, f);
    writeFileAtomic(path, bytes);
}

bool isPosedVertexFile(const std::string& path) {
    // Only a regular file is looked into: opening a FIFO would wait for a writer. What is not
    // one is refused by the reader that follows (ref/io/input_file.h).
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    std::ifstream in(path, std::ios::binary);
    char magic[sizeof kPosedVerticesMagic] = {};
    in.read(magic, sizeof magic);
    return in && std::memcmp(magic, kPosedVerticesMagic, sizeof magic) == 0;
}

PosedVertexFile readPosedVertices(const std::string& path) {
    const std::string bytes = readFile(path);
    if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kPosedVerticesMagic, sizeof kPosedVerticesMagic) != 0)
        throw InputError(path + ": not a posed vertex file (it does not start with \"OHPOSED\"; docs/passes.md)");
    const std::uint32_t version = getU32(bytes, 8);
    if (version != kPosedVerticesVersion)
        throw InputError(path + ": posed vertex file version " + std::to_string(version) + ", this ohref reads version " +
                         std::to_string(kPosedVerticesVersion));
    const std::uint64_t count = getU32(bytes, 12);
    const std::uint64_t recordsEnd = kHeaderBytes + count * kRecordBytes;
    if (bytes.size() < recordsEnd)
        throw InputError(path + ": the header announces " + std::to_string(count) + " primitives but the file ends at byte " +
                         std::to_string(bytes.size()) + ", inside their records");
    PosedVertexFile file;
    std::uint64_t expected = recordsEnd;
    std::vector<std::uint64_t> counts;
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::size_t at = kHeaderBytes + i * kRecordBytes;
        PosedVertexPrimitive p;
        p.node = getU32(bytes, at);
        p.mesh = getU32(bytes, at + 4);
        p.primitive = getU32(bytes, at + 8);
        counts.push_back(getU32(bytes, at + 12));
        p.flags = getU32(bytes, at + 16);
        expected += counts.back() * kPosedFloatsPerVertex * 4;
        file.primitives.push_back(std::move(p));
    }
    if (bytes.size() != expected)
        throw InputError(path + ": the records announce " + std::to_string(expected) + " bytes in all, the file has " +
                         std::to_string(bytes.size()));
    std::size_t at = recordsEnd;
    for (std::uint64_t i = 0; i < count; ++i) {
        std::vector<float>& v = file.primitives[i].vertices;
        v.resize(counts[i] * kPosedFloatsPerVertex);
        for (float& f : v) {
            f = getF32(bytes, at);
            at += 4;
        }
    }
    return file;
}

int installPosedVertices(const PosedVertexFile& file, const std::string& source, PosedScene& posed, const Camera& camera) {
    std::size_t total = 0;
    for (const PosedMesh& m : posed.meshes) total += m.primitives.size();
    if (file.primitives.size() != total)
        throw InputError(source + ": posed_vertices has " + std::to_string(file.primitives.size()) + " primitives, the frame has " +
                         std::to_string(total));
    // Check everything first, so that a bad file leaves the scene as it was.
    std::size_t i = 0;
    for (const PosedMesh& m : posed.meshes)
        for (const PosedPrimitive& p : m.primitives) {
            const PosedVertexPrimitive& f = file.primitives[i++];
            if (f.node != static_cast<std::uint32_t>(p.node) || f.mesh != static_cast<std::uint32_t>(p.mesh) ||
                f.primitive != static_cast<std::uint32_t>(p.primitive) || f.vertexCount() != p.positions.size())
                throw InputError(source + ": posed_vertices primitive " + std::to_string(i - 1) + " is " +
                                 describe(f.node, f.mesh, f.primitive, f.vertexCount()) + ", the frame's is " +
                                 describe(p.node, p.mesh, p.primitive, p.positions.size()));
        }
    i = 0;
    for (PosedMesh& m : posed.meshes) {
        m.worldBounds = Aabb{};
        for (PosedPrimitive& p : m.primitives) {
            const std::vector<float>& v = file.primitives[i++].vertices;
            for (std::size_t k = 0; k < p.positions.size(); ++k) {
                const float* f = &v[k * kPosedFloatsPerVertex];
                p.positions[k] = {f[0], f[1], f[2]};
                if (k < p.normals.size()) p.normals[k] = {f[3], f[4], f[5]};
                if (k < p.tangents.size()) p.tangents[k] = {f[6], f[7], f[8], f[9]};
                m.worldBounds.extend(p.positions[k]);
            }
        }
    }
    return cullMeshes(posed, camera);
}

}  // namespace ohref::ref
