#include "harness/recording/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

#include "harness/recording/recording_error.h"

namespace sage {
namespace {

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default: {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "EGL error 0x%x", static_cast<unsigned>(error));
      return buffer;
    }
  }
}

std::string Failed(const char* call) {
  return std::string(call) + " failed: " + EglErrorName(eglGetError());
}

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const size_t length = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool starts = p == extensions || p[-1] == ' ';
    const bool ends = p[length] == '\0' || p[length] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

bool DisabledByEnvironment() {
  const char* value = std::getenv("SAGE_DISABLE_EGL");
  return value != nullptr && value[0] != '\0' && std::strcmp(value, "0") != 0;
}

bool IsSoftwareRenderer(const char* renderer) {
  if (renderer == nullptr) return false;
  return std::strstr(renderer, "llvmpipe") != nullptr ||
         std::strstr(renderer, "softpipe") != nullptr || std::strstr(renderer, "swrast") != nullptr;
}

struct MadeContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
  std::string details;  // "EGL 1.5, Mesa Project, surfaceless"
};

// Initializes `display` and makes an OpenGL context current on it; on failure returns nullopt
// and says why. An initialized display is left initialized: EGL displays are process-wide, so
// terminating one would also invalidate contexts that other owners made on it.
std::optional<MadeContext> TryDisplay(EGLDisplay display, std::string* failure) {
  if (display == EGL_NO_DISPLAY) {
    *failure = Failed("eglGetPlatformDisplayEXT");
    return std::nullopt;
  }
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
    *failure = Failed("eglInitialize");
    return std::nullopt;
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    *failure = Failed("eglBindAPI(EGL_OPENGL_API)");
    return std::nullopt;
  }
  const bool surfaceless =
      HasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context");
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_SURFACE_TYPE,
                                      surfaceless ? 0 : EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &num_configs) != EGL_TRUE) {
    *failure = Failed("eglChooseConfig");
    return std::nullopt;
  }
  if (num_configs < 1) {
    *failure = "no OpenGL-renderable config";
    return std::nullopt;
  }
  MadeContext made;
  made.display = display;
  if (!surfaceless) {
    const EGLint pbuffer_attributes[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    made.surface = eglCreatePbufferSurface(display, config, pbuffer_attributes);
    if (made.surface == EGL_NO_SURFACE) {
      *failure = Failed("eglCreatePbufferSurface");
      return std::nullopt;
    }
  }
  made.context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (made.context == EGL_NO_CONTEXT) {
    *failure = Failed("eglCreateContext");
    if (made.surface != EGL_NO_SURFACE) eglDestroySurface(display, made.surface);
    return std::nullopt;
  }
  if (eglMakeCurrent(display, made.surface, made.surface, made.context) != EGL_TRUE) {
    *failure = Failed("eglMakeCurrent");
    eglDestroyContext(display, made.context);
    if (made.surface != EGL_NO_SURFACE) eglDestroySurface(display, made.surface);
    return std::nullopt;
  }
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  made.details = "EGL " + std::to_string(major) + "." + std::to_string(minor) + ", " +
                 (vendor != nullptr ? vendor : "unknown vendor") + ", " +
                 (surfaceless ? "surfaceless" : "1x1 pbuffer");
  return made;
}

template <typename Function>
Function LoadEgl(const char* name) {
  return reinterpret_cast<Function>(eglGetProcAddress(name));
}

}  // namespace

EglContext::EglContext(const EglOptions& options) {
  if (options.disable) throw RecordingError("EGL: disabled by EglOptions::disable");
  if (DisabledByEnvironment()) throw RecordingError("EGL: disabled by SAGE_DISABLE_EGL=1");

  std::vector<std::string> tried;
  std::optional<MadeContext> made;
  std::string label;
  bool software_device = false;

  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const auto get_platform_display =
      LoadEgl<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");

  // The device platform: hardware devices first, Mesa's software device last.
  const auto query_devices = LoadEgl<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  const auto query_device_string =
      LoadEgl<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  if (!HasExtension(client_extensions, "EGL_EXT_platform_device") || query_devices == nullptr ||
      get_platform_display == nullptr) {
    tried.push_back("device platform (not supported)");
  } else {
    EGLint count = 0;
    if (query_devices(0, nullptr, &count) != EGL_TRUE) count = 0;
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
    if (count > 0 && query_devices(count, devices.data(), &count) != EGL_TRUE) count = 0;
    devices.resize(static_cast<size_t>(count));
    if (devices.empty()) tried.push_back("device platform (0 devices)");
    std::vector<std::pair<int, bool>> order;  // (index, software)
    for (int i = 0; i < count; ++i) {
      const char* extensions =
          query_device_string != nullptr ? query_device_string(devices[i], EGL_EXTENSIONS) : "";
      order.emplace_back(i, HasExtension(extensions, "EGL_MESA_device_software"));
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& a, const auto& b) { return !a.second && b.second; });
    for (const auto& [index, software] : order) {
      const std::string device_label = "device platform, device " + std::to_string(index) + " of " +
                                       std::to_string(count) + (software ? " (software)" : "");
      if (software && !options.allow_software) {
        tried.push_back(device_label + " (software not allowed)");
        continue;
      }
      std::string failure;
      made = TryDisplay(get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[index], nullptr),
                        &failure);
      if (made) {
        label = device_label;
        software_device = software;
        break;
      }
      tried.push_back(device_label + " (" + failure + ")");
    }
  }

  if (!made) {
    if (!HasExtension(client_extensions, "EGL_MESA_platform_surfaceless") ||
        get_platform_display == nullptr) {
      tried.push_back("surfaceless platform (not supported)");
    } else {
      std::string failure;
      made = TryDisplay(
          get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
          &failure);
      if (made) {
        label = "surfaceless platform";
      } else {
        tried.push_back("surfaceless platform (" + failure + ")");
      }
    }
  }

  if (!made) {
    std::string message = "EGL: no OpenGL context: ";
    for (size_t i = 0; i < tried.size(); ++i) message += (i ? ", " : "") + tried[i];
    throw RecordingError(message);
  }

  display_ = made->display;
  context_ = made->context;
  surface_ = made->surface;
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  software_ = software_device || IsSoftwareRenderer(renderer);
  if (software_ && !options.allow_software) {
    Release();
    throw RecordingError("EGL: only a software renderer (" + std::string(renderer) +
                         ") is available and EglOptions::allow_software is false");
  }
  description_ =
      label + ": " + made->details + ", " + (renderer != nullptr ? renderer : "unknown renderer");
}

EglContext::~EglContext() { Release(); }

EglContext::EglContext(EglContext&& other) noexcept
    : display_(std::exchange(other.display_, nullptr)),
      context_(std::exchange(other.context_, nullptr)),
      surface_(std::exchange(other.surface_, nullptr)),
      software_(other.software_),
      description_(std::move(other.description_)) {}

EglContext& EglContext::operator=(EglContext&& other) noexcept {
  if (this != &other) {
    Release();
    display_ = std::exchange(other.display_, nullptr);
    context_ = std::exchange(other.context_, nullptr);
    surface_ = std::exchange(other.surface_, nullptr);
    software_ = other.software_;
    description_ = std::move(other.description_);
  }
  return *this;
}

bool EglContext::IsCurrent() const {
  return context_ != nullptr && eglGetCurrentContext() == static_cast<EGLContext>(context_);
}

void EglContext::MakeCurrent() const {
  if (context_ == nullptr) throw RecordingError("EGL: the context was moved from");
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    throw RecordingError("EGL: " + Failed("eglBindAPI(EGL_OPENGL_API)"));
  }
  if (IsCurrent()) return;
  const auto surface = static_cast<EGLSurface>(surface_);
  if (eglMakeCurrent(static_cast<EGLDisplay>(display_), surface, surface,
                     static_cast<EGLContext>(context_)) != EGL_TRUE) {
    throw RecordingError("EGL: " + Failed("eglMakeCurrent"));
  }
}

void EglContext::Release() noexcept {
  if (context_ == nullptr) return;
  const auto display = static_cast<EGLDisplay>(display_);
  eglBindAPI(EGL_OPENGL_API);
  if (IsCurrent()) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  if (surface_ != nullptr) eglDestroySurface(display, static_cast<EGLSurface>(surface_));
  // The display stays initialized: see TryDisplay.
  display_ = context_ = surface_ = nullptr;
}

}  // namespace sage
