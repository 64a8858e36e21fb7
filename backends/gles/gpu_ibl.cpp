#include "backends/gles/gpu_ibl.h"

#include <vector>

namespace ohref::gles {

namespace {

Texture uploadCube(const shading::CubeMap& cube, bool mipmapped) {
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_CUBE_MAP, t.id());
    glTexStorage2D(GL_TEXTURE_CUBE_MAP, cube.levels, GL_RGB16F, cube.size, cube.size);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (int f = 0; f < 6; ++f)
        for (int l = 0; l < cube.levels; ++l) {
            const raster::Image<raster::Rgb32f>& level = cube.faces[f][l];
            glTexSubImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + static_cast<GLenum>(f), l, 0, 0, level.width, level.height, GL_RGB,
                            GL_FLOAT, level.pixels.data());
        }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, mipmapped ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, cube.levels - 1);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_CUBE_MAP, wrap, GL_CLAMP_TO_EDGE);
    checkGl("uploading an IBL cube map");
    return t;
}

}  // namespace

GpuIbl uploadIbl(const shading::IblMaps& maps) {
    GpuIbl ibl;
    ibl.irradiance = uploadCube(maps.irradiance, false);
    ibl.prefiltered = uploadCube(maps.prefiltered, true);
    ibl.prefilteredLevels = maps.prefiltered.levels;
    ibl.brdfLut = makeTexture();
    glBindTexture(GL_TEXTURE_2D, ibl.brdfLut.id());
    const raster::Image<shading::Rg32f>& lut = maps.brdfLut;
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG16F, lut.width, lut.height);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, lut.width, lut.height, GL_RG, GL_FLOAT, lut.pixels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    checkGl("uploading the BRDF LUT");
    return ibl;
}

}  // namespace ohref::gles
