// backends/gles/egl_context.h: a headless OpenGL ES 3.0 context through EGL, and GL failures.
//
// No window: the display is the first GPU of EGL_EXT_platform_device (NVIDIA's headless path),
// else EGL_PLATFORM_SURFACELESS_MESA (llvmpipe here), else Mesa's software device, each made
// current with no surface (EGL_KHR_surfaceless_context); where none works, the default display
// with a 1×1 pbuffer. The renderer string (renderer()) says which one was taken. The context asks for
// ES 3.0 exactly (EGL_CONTEXT_MAJOR_VERSION 3, minor 0), and the backend uses only what WebGL 2
// has; EXT_color_buffer_float is required (RGBA16F and R32F colour targets) and its absence is a
// GlError naming it. Everything rendered goes to framebuffer objects.
//
// GlError is how a GL or EGL failure travels to main (exit code 3, the message names the call and
// the GL error). Bad input is ohref's InputError (exit 2), never a GlError.
#pragma once

#include <EGL/egl.h>
#include <GLES3/gl3.h>

#include <stdexcept>
#include <string>

namespace ohref::gles {

class GlError : public std::runtime_error {
  public:
    explicit GlError(const std::string& message) : std::runtime_error(message) {}
};

// "GL_INVALID_OPERATION" for 0x0502, or the hex value.
std::string glErrorName(GLenum error);

// Throws GlError naming `what` when glGetError() reports an error.
void checkGl(const char* what);

class EglContext {
  public:
    // Creates and makes current the context. Throws GlError when no display, config or ES 3.0
    // context can be had, or when EXT_color_buffer_float is missing.
    EglContext();
    ~EglContext();
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    std::string renderer() const;  // "llvmpipe (LLVM 15.0.6, 256 bits) / OpenGL ES 3.2 Mesa 22.3.6"
    bool surfaceless() const { return surface_ == EGL_NO_SURFACE; }

  private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    EGLSurface surface_ = EGL_NO_SURFACE;
};

// True when an EGL display with an ES 3.0 context can be created here (for tests that skip).
bool eglAvailable(std::string* why = nullptr);

}  // namespace ohref::gles
