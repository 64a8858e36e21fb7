// backends/gles/gl_util.h: small owners of GL objects and the read-backs into ohref's images.
//
// Programs (compiled GLSL ES 3.00, link errors as GlError with the info log), textures,
// framebuffers and buffers as move-only owners; a render target is a texture of one of the
// formats the frame uses (RGBA16F, RGBA8, R32F, R32UI, DEPTH_COMPONENT24) with its framebuffer.
// Read-backs go through glReadPixels with the formats ES 3.0 always allows (RGBA/FLOAT for float
// targets, RGBA/UNSIGNED_BYTE for RGBA8, RGBA_INTEGER/UNSIGNED_INT for R32UI) and flip rows: GL's
// row 0 is the bottom, ohref's images are top row first. A half read back as float is exact, so
// its bits are recovered exactly.
#pragma once

#include "backends/gles/egl_context.h"
#include "raster/formats.h"
#include "raster/image.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ohref::gles {

// A GL name with its deleter; move-only.
template <void (*Delete)(GLuint)>
class GlName {
  public:
    GlName() = default;
    explicit GlName(GLuint id) : id_(id) {}
    GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
    GlName& operator=(GlName&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = std::exchange(o.id_, 0);
        }
        return *this;
    }
    ~GlName() { reset(); }
    GLuint id() const { return id_; }
    void reset() {
        if (id_) Delete(id_);
        id_ = 0;
    }

  private:
    GLuint id_ = 0;
};

void deleteTexture(GLuint id);
void deleteBuffer(GLuint id);
void deleteFramebuffer(GLuint id);
void deleteVertexArray(GLuint id);
void deleteProgram(GLuint id);
void deleteTransformFeedback(GLuint id);

using Texture = GlName<deleteTexture>;
using Buffer = GlName<deleteBuffer>;
using Framebuffer = GlName<deleteFramebuffer>;
using VertexArray = GlName<deleteVertexArray>;
using TransformFeedback = GlName<deleteTransformFeedback>;

Texture makeTexture();
Buffer makeBuffer();
VertexArray makeVertexArray();

// A linked program. `name` is for messages. `feedbackVaryings` (interleaved) for transform feedback.
class Program {
  public:
    Program() = default;
    Program(const std::string& name, const std::string& vertexSource, const std::string& fragmentSource,
            const std::vector<const char*>& feedbackVaryings = {});
    GLuint id() const { return id_.id(); }
    void use() const;
    GLint uniform(const char* name) const;  // -1 when optimised away
    void set(const char* name, int v) const;
    void set(const char* name, float v) const;
    void set(const char* name, glm::vec2 v) const;
    void set(const char* name, glm::vec3 v) const;
    void set(const char* name, glm::vec4 v) const;
    void set(const char* name, const glm::mat4& m) const;
    // Binds `texture` of `target` to unit `unit` and sets the sampler uniform.
    void bindTexture(const char* name, int unit, GLenum target, GLuint texture) const;

  private:
    GlName<deleteProgram> id_;
    std::string name_;
};

enum class TargetFormat { Rgba16f, Rgba32f, Rgba8, R32f, R32ui, Depth24 };

// A texture render target with its framebuffer (colour or depth attachment), optionally with a
// DEPTH_COMPONENT24 depth texture for the depth test.
struct RenderTarget {
    int width = 0, height = 0;
    TargetFormat format = TargetFormat::Rgba16f;
    Texture texture;
    Texture depth;  // only with withDepth
    Framebuffer fbo;
};

// Creates the target; filtering LINEAR for float/unorm colour (the post passes sample them),
// NEAREST otherwise; CLAMP_TO_EDGE. Throws GlError when the framebuffer is incomplete.
RenderTarget makeTarget(int width, int height, TargetFormat format, bool withDepth = false);

// Several colour targets sharing one framebuffer (the forward pass's MRT); `targets` keep their
// own textures, the returned framebuffer draws into all of them in order, with `depth` attached.
Framebuffer makeMrtFramebuffer(const std::vector<const RenderTarget*>& colours, GLuint depthTexture);

void bindTarget(const RenderTarget& t);

// The shared full-screen triangle of the post passes (attribute-less: gl_VertexID).
void drawFullscreen();

// Read-backs, rows flipped to top first.
raster::Image<raster::Rgba16f> readRgba16f(const RenderTarget& t);
raster::Image<raster::Rgb16f> readRgb16f(const RenderTarget& t);  // of an RGBA16F target, alpha dropped
raster::Image<raster::Rgba8> readRgba8(const RenderTarget& t);
raster::Image<raster::Rgba32f> readRgba32f(const RenderTarget& t);
raster::Image<float> readR32f(const RenderTarget& t);            // channel R
raster::Image<std::uint32_t> readR32ui(const RenderTarget& t);   // channel R

}  // namespace ohref::gles
