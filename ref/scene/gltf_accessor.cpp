#include "ref/scene/gltf_accessor.h"

#include "ref/io/error.h"
#include "ref/scene/limits.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace ohref::ref::gltf {

namespace {

int componentSize(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

// Rows and columns of an element type; 0 when unknown.
void shapeOf(int type, int* rows, int* cols) {
    *cols = 1;
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            *rows = 1;
            break;
        case TINYGLTF_TYPE_VEC2:
            *rows = 2;
            break;
        case TINYGLTF_TYPE_VEC3:
            *rows = 3;
            break;
        case TINYGLTF_TYPE_VEC4:
            *rows = 4;
            break;
        case TINYGLTF_TYPE_MAT2:
            *rows = *cols = 2;
            break;
        case TINYGLTF_TYPE_MAT3:
            *rows = *cols = 3;
            break;
        case TINYGLTF_TYPE_MAT4:
            *rows = *cols = 4;
            break;
        default:
            *rows = 0;
            break;
    }
}

// One component at `p`, decoded per glTF §3.11 when normalized. The normalized formulas are
// evaluated in float, as a GPU's unorm/snorm conversion is, then widened.
double decode(const unsigned char* p, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const std::int8_t c = static_cast<std::int8_t>(p[0]);
            return normalized ? std::max(static_cast<float>(c) / 127.0f, -1.0f) : c;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalized ? static_cast<float>(p[0]) / 255.0f : p[0];
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t c;
            std::memcpy(&c, p, 2);
            return normalized ? std::max(static_cast<float>(c) / 32767.0f, -1.0f) : c;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t c;
            std::memcpy(&c, p, 2);
            return normalized ? static_cast<float>(c) / 65535.0f : c;
        }
        case TINYGLTF_COMPONENT_TYPE_INT: {
            std::int32_t c;
            std::memcpy(&c, p, 4);
            return c;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t c;
            std::memcpy(&c, p, 4);
            return c;
        }
        default: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
    }
}

struct Span {
    const unsigned char* data = nullptr;
    std::uint64_t size = 0;
};

// The bytes of bufferView `index`, checked against its buffer.
Span viewBytes(const tinygltf::Model& model, int index, const std::string& where) {
    if (index < 0 || index >= static_cast<int>(model.bufferViews.size()))
        throw InputError(where + ": bufferView " + std::to_string(index) + " does not exist (" +
                         std::to_string(model.bufferViews.size()) + " bufferViews)");
    const tinygltf::BufferView& view = model.bufferViews[index];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
        throw InputError(where + ": bufferView " + std::to_string(index) + ": buffer " + std::to_string(view.buffer) +
                         " does not exist");
    const tinygltf::Buffer& buffer = model.buffers[view.buffer];
    const std::uint64_t end = static_cast<std::uint64_t>(view.byteOffset) + view.byteLength;
    if (end > buffer.data.size())
        throw InputError(where + ": bufferView " + std::to_string(index) + " (bytes " +
                         std::to_string(view.byteOffset) + ".." + std::to_string(end) + ") lies beyond buffer " +
                         std::to_string(view.buffer) + " (" + std::to_string(buffer.data.size()) + " bytes)");
    return {buffer.data.data() + view.byteOffset, view.byteLength};
}

constexpr std::uint64_t kMaxValues = kMaxAccessorValues;  // ref/scene/limits.h

struct Layout {
    Span span;
    std::uint64_t columnBytes = 0, stride = 0;
};

// Where `count` elements of `rows`×`cols` components of `type` lie in a view; throws when
// offset + stride × (count - 1) + element size passes the end of the view.
Layout checkElements(const tinygltf::Model& model, int viewIndex, std::uint64_t byteOffset, std::uint64_t count,
                     int type, int rows, int cols, const std::string& where) {
    Layout l;
    l.span = viewBytes(model, viewIndex, where);
    const int size = componentSize(type);
    // Matrix columns start on 4-byte boundaries (glTF §3.6.2.4).
    l.columnBytes =
        cols > 1 ? (static_cast<std::uint64_t>(rows) * size + 3) / 4 * 4 : static_cast<std::uint64_t>(rows) * size;
    const std::uint64_t elementBytes = l.columnBytes * (cols - 1) + static_cast<std::uint64_t>(rows) * size;
    const int declaredStride = model.bufferViews[viewIndex].byteStride;
    l.stride = declaredStride > 0 ? declaredStride : l.columnBytes * cols;
    if (count == 0) return l;
    const std::uint64_t end = byteOffset + l.stride * (count - 1) + elementBytes;
    if (end > l.span.size)
        throw InputError(where + ": " + std::to_string(count) + " elements of " + std::to_string(elementBytes) +
                         " bytes at offset " + std::to_string(byteOffset) + ", stride " + std::to_string(l.stride) +
                         ", end at byte " + std::to_string(end) + ", beyond bufferView " + std::to_string(viewIndex) +
                         " (" + std::to_string(l.span.size) + " bytes)");
    return l;
}

// Reads `count` checked elements into `out`.
void readElements(const tinygltf::Model& model, int viewIndex, std::uint64_t byteOffset, std::uint64_t count, int type,
                  int rows, int cols, bool normalized, const std::string& where, double* out) {
    const Layout l = checkElements(model, viewIndex, byteOffset, count, type, rows, cols, where);
    const Span span = l.span;
    const std::uint64_t columnBytes = l.columnBytes, stride = l.stride;
    const int size = componentSize(type);
    for (std::uint64_t i = 0; i < count; ++i) {
        const unsigned char* element = span.data + byteOffset + stride * i;
        for (int c = 0; c < cols; ++c)
            for (int r = 0; r < rows; ++r) *out++ = decode(element + columnBytes * c + r * size, type, normalized);
    }
}

}  // namespace

AccessorValues readAccessor(const tinygltf::Model& model, int index, const std::string& file, const std::string& what) {
    const std::string where = file + ": accessor " + std::to_string(index) + " (" + what + ")";
    if (index < 0 || index >= static_cast<int>(model.accessors.size()))
        throw InputError(where + ": does not exist (" + std::to_string(model.accessors.size()) + " accessors)");
    const tinygltf::Accessor& acc = model.accessors[index];
    int rows = 0, cols = 0;
    shapeOf(acc.type, &rows, &cols);
    if (rows == 0) throw InputError(where + ": unknown type " + std::to_string(acc.type));
    if (componentSize(acc.componentType) == 0)
        throw InputError(where + ": unknown componentType " + std::to_string(acc.componentType));
    // Checked before anything is allocated: a corrupt count must not become a huge allocation.
    if (static_cast<std::uint64_t>(acc.count) * rows * cols > kMaxValues)
        throw InputError(where + ": count " + std::to_string(acc.count) + " is implausibly large");
    if (acc.bufferView >= 0)
        checkElements(model, acc.bufferView, acc.byteOffset, acc.count, acc.componentType, rows, cols, where);

    AccessorValues result;
    result.count = static_cast<int>(acc.count);
    result.components = rows * cols;
    result.componentType = acc.componentType;
    result.values.assign(static_cast<std::size_t>(acc.count) * result.components, 0.0);
    // An accessor without a bufferView is all zeros (glTF §3.6.2.3), then sparse values apply.
    if (acc.bufferView >= 0)
        readElements(model, acc.bufferView, acc.byteOffset, acc.count, acc.componentType, rows, cols, acc.normalized,
                     where, result.values.data());

    if (acc.sparse.isSparse) {
        const auto& sp = acc.sparse;
        const std::string sparseWhere = where + ": sparse";
        if (sp.count < 0 || static_cast<std::size_t>(sp.count) > acc.count)
            throw InputError(sparseWhere + ": count " + std::to_string(sp.count) + " exceeds accessor count " +
                             std::to_string(acc.count));
        const int indexType = sp.indices.componentType;
        if (indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            throw InputError(sparseWhere + ": indices componentType " + std::to_string(indexType) + " is not unsigned");
        std::vector<double> indices(sp.count);
        readElements(model, sp.indices.bufferView, sp.indices.byteOffset, sp.count, indexType, 1, 1, false,
                     sparseWhere + " indices", indices.data());
        std::vector<double> values(static_cast<std::size_t>(sp.count) * result.components);
        readElements(model, sp.values.bufferView, sp.values.byteOffset, sp.count, acc.componentType, rows, cols,
                     acc.normalized, sparseWhere + " values", values.data());
        for (int i = 0; i < sp.count; ++i) {
            const double target = indices[i];
            if (target >= static_cast<double>(acc.count))
                throw InputError(sparseWhere + ": index " + std::to_string(static_cast<std::uint64_t>(target)) +
                                 " exceeds accessor count " + std::to_string(acc.count));
            std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(i) * result.components, result.components,
                        result.values.begin() + static_cast<std::ptrdiff_t>(target) * result.components);
        }
    }
    return result;
}

AccessorValues readAccessor(const tinygltf::Model& model, int index, const std::string& file, const std::string& what,
                            int components) {
    AccessorValues values = readAccessor(model, index, file, what);
    if (values.components != components)
        throw InputError(file + ": accessor " + std::to_string(index) + " (" + what + "): has " +
                         std::to_string(values.components) + " components per element, expected " +
                         std::to_string(components));
    return values;
}

bool boolExtra(const tinygltf::Value& extras, const char* key, const std::string& place) {
    if (!extras.IsObject() || !extras.Has(key)) return false;
    const tinygltf::Value& v = extras.Get(key);
    if (!v.IsBool()) throw InputError(place + ": extras." + key + ": expected true or false");
    return v.Get<bool>();
}

}  // namespace ohref::ref::gltf
