// ref/frame/materials.h: the frame's textures and materials as the forward pass samples them.
//
// TextureSet builds one mip chain (shading/texture.h) per (scene texture, colour space) that a
// drawn material uses, once per frame and in a fixed order (a KTX2 texture's own decoded levels
// are used as they are, in any slot); surfaceMaterial binds a glTF material
// (ref/scene/scene.h) to those chains with its samplers and texture transforms. BLEND is drawn as
// MASK (the frame is opaque; docs/scene.md).
#pragma once

#include "ref/scene/scene.h"
#include "shading/forward.h"
#include "shading/texture.h"

#include <memory>
#include <vector>

namespace ohref::ref {

class TextureSet {
  public:
    explicit TextureSet(const Scene& scene) : scene_(scene), built_(scene.textures.size() * 2) {}
    // Asks for the chain of `ref` (nothing for an absent texture); build() makes the ones asked for.
    void require(const TextureRef& ref, bool srgb);
    void build();
    shading::TextureBinding bind(const TextureRef& ref, bool srgb) const;

  private:
    const Scene& scene_;
    std::vector<std::unique_ptr<shading::Texture2D>> built_;
    std::vector<int> wanted_;
};

// Asks `set` for every texture of material `material` (−1: glTF's default material, none).
void requireTextures(const Scene& scene, int material, TextureSet& set);

// The forward pass's view of material `material` (−1: glTF's default material: white, metallic 1,
// roughness 1), bound to the built chains of `textures`.
shading::SurfaceMaterial surfaceMaterial(const Scene& scene, int material, const TextureSet& textures);

}  // namespace ohref::ref
