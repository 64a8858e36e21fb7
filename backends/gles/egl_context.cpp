#include "backends/gles/egl_context.h"

#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>

namespace ohref::gles {

namespace {

std::string hex(unsigned v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%04X", v);
    return buf;
}

[[noreturn]] void eglFail(const char* what) {
    throw GlError(std::string(what) + " failed (EGL error " + hex(static_cast<unsigned>(eglGetError())) + ")");
}

// EGL_PLATFORM_SURFACELESS_MESA through whichever entry point this EGL has.
EGLDisplay surfacelessDisplay() {
    const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!clientExts || !std::strstr(clientExts, "EGL_MESA_platform_surfaceless")) return EGL_NO_DISPLAY;
    using GetPlatformDisplay = EGLDisplay (*)(EGLenum, void*, const EGLint*);
    auto get = reinterpret_cast<GetPlatformDisplay>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get) return EGL_NO_DISPLAY;
    return get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
}

// The first EGL device of EGL_EXT_platform_device (NVIDIA's headless path) that is a GPU, i.e.
// not Mesa's software device (EGL_MESA_device_software), or with `anyDevice` the first at all.
EGLDisplay deviceDisplay(bool anyDevice) {
    const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!clientExts || !std::strstr(clientExts, "EGL_EXT_platform_device")) return EGL_NO_DISPLAY;
    using QueryDevices = EGLBoolean (*)(EGLint, EGLDeviceEXT*, EGLint*);
    using QueryDeviceString = const char* (*)(EGLDeviceEXT, EGLint);
    using GetPlatformDisplay = EGLDisplay (*)(EGLenum, void*, const EGLint*);
    auto query = reinterpret_cast<QueryDevices>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto queryString = reinterpret_cast<QueryDeviceString>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    auto get = reinterpret_cast<GetPlatformDisplay>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!query || !get || !query(16, devices, &count)) return EGL_NO_DISPLAY;
    for (EGLint i = 0; i < count; ++i) {
        const char* exts = queryString ? queryString(devices[i], EGL_EXTENSIONS) : nullptr;
        const bool software = exts && std::strstr(exts, "EGL_MESA_device_software");
        if (anyDevice || !software) return get(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    }
    return EGL_NO_DISPLAY;
}

EGLDisplay gpuDeviceDisplay() { return deviceDisplay(false); }
EGLDisplay anyDeviceDisplay() { return deviceDisplay(true); }

bool hasGlExtension(const char* name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i)
        if (std::strcmp(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i))), name) == 0)
            return true;
    return false;
}

}  // namespace

std::string glErrorName(GLenum error) {
    switch (error) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        default: return hex(error);
    }
}

void checkGl(const char* what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) throw GlError(std::string(what) + ": " + glErrorName(e));
}

EglContext::EglContext() {
    // A GPU's EGL device first (so that a machine with both an NVIDIA driver and Mesa renders on
    // the GPU), then surfaceless Mesa, then any device; each renders with no surface at all
    // (EGL_KHR_surfaceless_context). Else the default display with a pbuffer.
    EGLint major = 0, minor = 0;
    bool surfaceless = false;
    for (EGLDisplay (*candidate)() : {&gpuDeviceDisplay, &surfacelessDisplay, &anyDeviceDisplay}) {
        display_ = candidate();
        if (display_ != EGL_NO_DISPLAY && eglInitialize(display_, &major, &minor)) {
            const char* exts = eglQueryString(display_, EGL_EXTENSIONS);
            surfaceless = exts && std::strstr(exts, "EGL_KHR_surfaceless_context");
            if (surfaceless) break;
            eglTerminate(display_);
        }
    }
    if (!surfaceless) {
        display_ = eglGetDisplay(EGL_DEFAULT_DISPLAY);
        if (display_ == EGL_NO_DISPLAY) eglFail("eglGetDisplay(EGL_DEFAULT_DISPLAY)");
        if (!eglInitialize(display_, &major, &minor)) eglFail("eglInitialize");
    }
    if (!eglBindAPI(EGL_OPENGL_ES_API)) eglFail("eglBindAPI(EGL_OPENGL_ES_API)");
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                    EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, configAttribs, &config, 1, &count) || count < 1) eglFail("eglChooseConfig (ES 3, pbuffer)");
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttribs);
    if (context_ == EGL_NO_CONTEXT) eglFail("eglCreateContext (OpenGL ES 3.0)");
    if (!surfaceless) {
        const EGLint pbufferAttribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        surface_ = eglCreatePbufferSurface(display_, config, pbufferAttribs);
        if (surface_ == EGL_NO_SURFACE) eglFail("eglCreatePbufferSurface");
    }
    if (!eglMakeCurrent(display_, surface_, surface_, context_)) eglFail("eglMakeCurrent");
    if (!hasGlExtension("GL_EXT_color_buffer_float"))
        throw GlError("GL_EXT_color_buffer_float is not supported by " + renderer() +
                      ": RGBA16F and R32F render targets need it");
}

EglContext::~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
}

std::string EglContext::renderer() const {
    return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + " / " +
           reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

bool eglAvailable(std::string* why) {
    try {
        EglContext context;
        return true;
    } catch (const GlError& e) {
        if (why) *why = e.what();
        return false;
    }
}

}  // namespace ohref::gles
