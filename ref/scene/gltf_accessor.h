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
#pragma once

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

}  // namespace ohref::ref::gltf
