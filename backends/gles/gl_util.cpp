#include "backends/gles/gl_util.h"

#include <glm/gtc/type_ptr.hpp>

namespace ohref::gles {

void deleteTexture(GLuint id) { glDeleteTextures(1, &id); }
void deleteBuffer(GLuint id) { glDeleteBuffers(1, &id); }
void deleteFramebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void deleteVertexArray(GLuint id) { glDeleteVertexArrays(1, &id); }
void deleteProgram(GLuint id) { glDeleteProgram(id); }
void deleteTransformFeedback(GLuint id) { glDeleteTransformFeedbacks(1, &id); }

Texture makeTexture() {
    GLuint id = 0;
    glGenTextures(1, &id);
    return Texture(id);
}

Buffer makeBuffer() {
    GLuint id = 0;
    glGenBuffers(1, &id);
    return Buffer(id);
}

VertexArray makeVertexArray() {
    GLuint id = 0;
    glGenVertexArrays(1, &id);
    return VertexArray(id);
}

namespace {

GLuint compile(const std::string& program, GLenum type, const std::string& source) {
    const GLuint shader = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        glDeleteShader(shader);
        throw GlError("compiling the " + std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader of '" +
                      program + "': " + log);
    }
    return shader;
}

// GL's read-back rows are bottom first; ohref's are top first.
template <class T, class Convert>
raster::Image<T> readFlipped(const RenderTarget& t, GLenum format, GLenum type, int channels, Convert convert) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo.id());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    const std::size_t texelBytes = (type == GL_UNSIGNED_BYTE ? 1 : 4) * static_cast<std::size_t>(channels);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(t.width) * t.height * texelBytes);
    glReadPixels(0, 0, t.width, t.height, format, type, bytes.data());
    checkGl("glReadPixels");
    raster::Image<T> out(t.width, t.height);
    for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x)
            out(x, t.height - 1 - y) = convert(bytes.data() + (static_cast<std::size_t>(y) * t.width + x) * texelBytes);
    return out;
}

raster::Half exactHalf(float v) {
    // v is a half read back as float: exact in either rounding mode.
    return raster::Half{raster::floatToHalfBits(v, raster::HalfRounding::NearestEven)};
}

const float* floats(const void* p) { return static_cast<const float*>(p); }

}  // namespace

Program::Program(const std::string& name, const std::string& vertexSource, const std::string& fragmentSource,
                 const std::vector<const char*>& feedbackVaryings)
    : name_(name) {
    const GLuint vs = compile(name, GL_VERTEX_SHADER, vertexSource);
    const GLuint fs = compile(name, GL_FRAGMENT_SHADER, fragmentSource);
    const GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    if (!feedbackVaryings.empty())
        glTransformFeedbackVaryings(p, static_cast<GLsizei>(feedbackVaryings.size()), feedbackVaryings.data(),
                                    GL_INTERLEAVED_ATTRIBS);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096];
        glGetProgramInfoLog(p, sizeof log, nullptr, log);
        glDeleteProgram(p);
        throw GlError("linking the program '" + name + "': " + log);
    }
    id_ = GlName<deleteProgram>(p);
}

void Program::use() const { glUseProgram(id()); }
GLint Program::uniform(const char* name) const { return glGetUniformLocation(id(), name); }
void Program::set(const char* name, int v) const { glUniform1i(uniform(name), v); }
void Program::set(const char* name, float v) const { glUniform1f(uniform(name), v); }
void Program::set(const char* name, glm::vec2 v) const { glUniform2fv(uniform(name), 1, glm::value_ptr(v)); }
void Program::set(const char* name, glm::vec3 v) const { glUniform3fv(uniform(name), 1, glm::value_ptr(v)); }
void Program::set(const char* name, glm::vec4 v) const { glUniform4fv(uniform(name), 1, glm::value_ptr(v)); }
void Program::set(const char* name, const glm::mat4& m) const {
    glUniformMatrix4fv(uniform(name), 1, GL_FALSE, glm::value_ptr(m));
}
void Program::bindTexture(const char* name, int unit, GLenum target, GLuint texture) const {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    glBindTexture(target, texture);
    glUniform1i(uniform(name), unit);
}

RenderTarget makeTarget(int width, int height, TargetFormat format, bool withDepth) {
    RenderTarget t;
    t.width = width;
    t.height = height;
    t.format = format;
    t.texture = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.texture.id());
    GLenum internal = GL_RGBA16F;
    bool filterable = true;
    switch (format) {
        case TargetFormat::Rgba16f: internal = GL_RGBA16F; break;
        case TargetFormat::Rgba32f: internal = GL_RGBA32F; filterable = false; break;
        case TargetFormat::Rgba8: internal = GL_RGBA8; break;
        case TargetFormat::R32f: internal = GL_R32F; filterable = false; break;
        case TargetFormat::R32ui: internal = GL_R32UI; filterable = false; break;
        case TargetFormat::Depth24: internal = GL_DEPTH_COMPONENT24; filterable = false; break;
    }
    glTexStorage2D(GL_TEXTURE_2D, 1, internal, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filterable ? GL_LINEAR : GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filterable ? GL_LINEAR : GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    t.fbo = Framebuffer(fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    if (format == TargetFormat::Depth24) {
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.texture.id(), 0);
        const GLenum none = GL_NONE;
        glDrawBuffers(1, &none);
    } else {
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.texture.id(), 0);
    }
    if (withDepth) {
        t.depth = makeTexture();
        glBindTexture(GL_TEXTURE_2D, t.depth.id());
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT24, width, height);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.depth.id(), 0);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw GlError("framebuffer of a " + std::to_string(width) + "x" + std::to_string(height) + " target is incomplete");
    checkGl("creating a render target");
    return t;
}

Framebuffer makeMrtFramebuffer(const std::vector<const RenderTarget*>& colours, GLuint depthTexture) {
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    std::vector<GLenum> buffers;
    for (std::size_t i = 0; i < colours.size(); ++i) {
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i), GL_TEXTURE_2D,
                               colours[i]->texture.id(), 0);
        buffers.push_back(GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(i));
    }
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depthTexture, 0);
    glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw GlError("the forward pass's framebuffer is incomplete");
    return Framebuffer(fbo);
}

void bindTarget(const RenderTarget& t) {
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    glViewport(0, 0, t.width, t.height);
}

void drawFullscreen() {
    static GLuint vao = 0;  // an empty VAO: ES needs one bound to draw
    if (!vao) glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

raster::Image<raster::Rgba16f> readRgba16f(const RenderTarget& t) {
    return readFlipped<raster::Rgba16f>(t, GL_RGBA, GL_FLOAT, 4, [](const void* p) {
        const float* f = floats(p);
        return raster::Rgba16f{exactHalf(f[0]), exactHalf(f[1]), exactHalf(f[2]), exactHalf(f[3])};
    });
}

raster::Image<raster::Rgb16f> readRgb16f(const RenderTarget& t) {
    return readFlipped<raster::Rgb16f>(t, GL_RGBA, GL_FLOAT, 4, [](const void* p) {
        const float* f = floats(p);
        return raster::Rgb16f{exactHalf(f[0]), exactHalf(f[1]), exactHalf(f[2])};
    });
}

raster::Image<raster::Rgba8> readRgba8(const RenderTarget& t) {
    return readFlipped<raster::Rgba8>(t, GL_RGBA, GL_UNSIGNED_BYTE, 4, [](const void* p) {
        const auto* b = static_cast<const std::uint8_t*>(p);
        return raster::Rgba8{b[0], b[1], b[2], b[3]};
    });
}

raster::Image<raster::Rgba32f> readRgba32f(const RenderTarget& t) {
    return readFlipped<raster::Rgba32f>(t, GL_RGBA, GL_FLOAT, 4, [](const void* p) {
        const float* f = floats(p);
        return raster::Rgba32f{f[0], f[1], f[2], f[3]};
    });
}

raster::Image<float> readR32f(const RenderTarget& t) {
    return readFlipped<float>(t, GL_RGBA, GL_FLOAT, 4, [](const void* p) { return floats(p)[0]; });
}

raster::Image<std::uint32_t> readR32ui(const RenderTarget& t) {
    return readFlipped<std::uint32_t>(t, GL_RGBA_INTEGER, GL_UNSIGNED_INT, 4,
                                      [](const void* p) { return static_cast<const std::uint32_t*>(p)[0]; });
}

}  // namespace ohref::gles
