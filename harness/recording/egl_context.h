// A headless OpenGL context through EGL, with no window system: the EGL device platform first
// (the NVIDIA driver on a GPU machine, Mesa's software device elsewhere), Mesa's surfaceless
// platform as the fallback.
#pragma once

#include <string>

namespace sage {

struct EglOptions {
  // Behave as if no EGL were present (tests); the environment variable SAGE_DISABLE_EGL=1 does
  // the same for a whole process.
  bool disable = false;
  // Accept a software renderer (Mesa llvmpipe) when no hardware device works.
  bool allow_software = true;
};

// Owns an EGL OpenGL (compatibility profile) context and, where the display lacks
// EGL_KHR_surfaceless_context, a 1x1 pbuffer. Rendering goes to MuJoCo's own framebuffer
// object, so the surface is never drawn into. Move-only; throws RecordingError with one line
// naming every platform and device tried when no context can be made.
class EglContext {
 public:
  explicit EglContext(const EglOptions& options = {});
  ~EglContext();
  EglContext(EglContext&& other) noexcept;
  EglContext& operator=(EglContext&& other) noexcept;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on the calling thread (a no-op when it already is).
  void MakeCurrent() const;
  bool IsCurrent() const;

  // E.g. "device platform, device 0 of 1 (software): Mesa Project, EGL 1.5, surfaceless".
  const std::string& Description() const { return description_; }
  bool IsSoftware() const { return software_; }

 private:
  void Release() noexcept;

  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  void* surface_ = nullptr;  // EGLSurface; null when surfaceless
  bool software_ = false;
  std::string description_;
};

}  // namespace sage
