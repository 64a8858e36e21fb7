// ref/scene/gltf_accessor.h: bounds-checked reading of glTF accessors (glTF 2.0 §3.6, §3.6.2.3).
//
// The loader's only way into buffer bytes. Every accessor is checked against its bufferView
// and buffer before a byte is read (tinygltf does not check), sparse substitution is applied
// (tinygltf does not apply it), and normalized integers are decoded per glTF §3.11:
// UNSIGNED_BYTE c/255, UNSIGNED_SHORT c/65535, BYTE max(c/127, -1), SHORT max(c/32767, -1).
// Non-normalized integers (KHR_mesh_quantization) are converted to float as they are.
// Values come back as doubles: every float32 and every 32-bit integer is exact in a double, so
// a caller narrowing to float or uint32 gets the stored bits back. Does not know what an
// attribute means; callers check the element type and count they expect.
// Also the loader's checks of an index into the model (checkIndex) and of a boolean extra.
#pragma once

#include "ref/io/error.h"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace ohref::ref::gltf {

struct AccessorValues {
    std::vector<double> values;  // count × components, element by element
    int count = 0;
    int components = 0;  // 1 SCALAR … 16 MAT4
    int componentType = 0;
};

// Reads accessor `index`. `file` and `what` ("POSITION", "indices") name it in errors:
// "<file>: accessor 3 (POSITION): ...". Throws InputError on any out-of-range reference.
AccessorValues readAccessor(const tinygltf::Model& model, int index, const std::string& file, const std::string& what);

// Same, and also checks the element width: throws unless the accessor has `components`
// components per element.
AccessorValues readAccessor(const tinygltf::Model& model, int index, const std::string& file, const std::string& what,
                            int components);

// Throws InputError "<place>: <what> <index> does not exist (<n> <what>s)" unless `index` is one
// of `items`.
template <class T>
void checkIndex(int index, const std::vector<T>& items, const std::string& place, const char* what) {
    if (index < 0 || index >= static_cast<int>(items.size()))
        throw InputError(place + ": " + what + " " + std::to_string(index) + " does not exist (" +
                         std::to_string(items.size()) + " " + what + "s)");
}

// `extras.<key>` as a boolean: false when absent, InputError when not true or false.
bool boolExtra(const tinygltf::Value& extras, const char* key, const std::string& place);

}  // namespace ohref::ref::gltf
