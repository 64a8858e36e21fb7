// ref/scene/gltf_material.h: glTF images, samplers and materials into ohref's Texture and
// Material (part of ref/scene/gltf_loader.h).
//
// decodeImages decodes every image through ref/scene/texture_file.h: PNG/JPEG to RGBA8, a KTX2 of
// BC7/BC5 blocks to its own levels in linear float, refusing before it decodes an encoded image,
// or a size its header declares, above ref/scene/limits.h; a KTX2 ohref does not decode (Basis
// Universal, other formats: Ktx2Unsupported) becomes a Texture without texels whose
// `undecodable` says why. A texture's image is KHR_texture_basisu's `source` when that is a
// KTX2 ohref decodes, else its `source`, else KHR_texture_basisu's. convertMaterial reads the metallic-roughness factors,
// KHR_materials_emissive_strength, the five textureInfos (their samplers and
// KHR_texture_transform), alphaMode (BLEND drawn as MASK, with a warning) and `extras.sss`.
// Bad values are InputErrors naming the material, the slot, the texture and the image.
#pragma once

#include "ref/scene/scene.h"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace ohref::ref::gltf {

// Appends one Texture per image of `model` to scene.textures, in order.
void decodeImages(const tinygltf::Model& model, const std::string& file, Scene& scene);

// Material `index` of `model`; its texture indices are image indices (scene.textures).
Material convertMaterial(const tinygltf::Model& model, int index, const std::string& file,
                         std::vector<std::string>& warnings);

}  // namespace ohref::ref::gltf
