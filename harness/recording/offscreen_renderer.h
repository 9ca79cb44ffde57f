// Renders a MuJoCo model's state with overlays into an offscreen framebuffer of a headless EGL
// context and reads the pixels back: RAII owners of mjvScene, mjrContext and a state snapshot.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "harness/recording/egl_context.h"
#include "harness/recording/frame_panel.h"
#include "harness/recording/overlay_frame.h"
#include "harness/recording/overlay_geoms.h"

namespace sage {

struct RenderSettings {
  // For multisamples and shadow_size: the model's value (<visual><quality offsamples=..
  // shadowsize=../>), or the model's on hardware OpenGL and a cheaper one on software OpenGL,
  // where 4x multisampling triples the cost of a frame with overlays and a 4096^2 shadow map
  // doubles that of a bare one.
  static constexpr int kModelValue = -1;
  static constexpr int kAuto = -2;
  static constexpr int kSoftwareShadowSize = 1024;

  int width = 640;
  int height = 480;
  int max_overlay_geoms = 20000;  // scene room beyond the model's own geoms
  // Shadows: 1 or kModelValue draw them, 0 does not, kAuto draws them on hardware OpenGL only
  // (on software they cost 40 % of a frame with overlays and show little from above).
  int shadows = kAuto;
  int multisamples = kAuto;  // offscreen anti-aliasing samples; kAuto: 0 on software OpenGL
  int shadow_size = kAuto;   // shadow map texels per side; kAuto: at most 1024 on software
  // Floor reflections (materials with reflectance) draw every geom twice: 1 or kModelValue
  // draws them, 0 does not, kAuto draws them on hardware OpenGL only.
  int reflections = kAuto;
  int font_scale = 0;  // mjtFontScale; 0 picks 100 below 720 rows and 150 from there
  // The text and a legend of the overlay colours in a strip at the left of the frame
  // (frame_panel.h), the scene beside it; off: the scene fills the frame, the text over it.
  bool side_panel = false;
};

class OffscreenRenderer {
 public:
  // `gl` and `model` must outlive the renderer. Throws RecordingError when the model's
  // offscreen buffer (<visual><global offwidth=.. offheight=../>) is smaller than the frame.
  OffscreenRenderer(const EglContext& gl, const mjModel* model, const RenderSettings& settings);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Draws `data`'s state seen from `camera`, then the overlays, then the text; returns when the
  // GPU is done. `data` is only read: the scene is built from a private copy of it.
  OverlayGeomCount Render(const mjData* data, const mjvCamera& camera, const OverlayFrame& frame,
                          const OverlaySwitches& switches, const OverlayStyle& style);

  // The last rendered frame as rgb24, top row first (OpenGL reads bottom row first).
  void ReadPixels(std::vector<unsigned char>* rgb);

  int width() const { return settings_.width; }
  // Where the scene and the panel are drawn; the scene camera's aspect is layout().scene's.
  const FrameLayout& layout() const { return layout_; }
  // What the OpenGL context was made with, kAuto and kModelValue resolved.
  int multisamples() const { return context_.context.offSamples; }
  int shadow_size() const { return context_.context.shadowSize; }
  bool reflections() const { return scene_.scene.flags[mjRND_REFLECTION] != 0; }
  bool shadows() const { return scene_.scene.flags[mjRND_SHADOW] != 0; }
  int height() const { return settings_.height; }
  const mjModel* model() const { return model_; }
  // The scene of the last Render (its OpenGL cameras say where the view was).
  const mjvScene& scene() const { return scene_.scene; }

 private:
  struct SceneOwner {
    SceneOwner(const mjModel* model, int maxgeom);
    ~SceneOwner();
    mjvScene scene;
  };
  struct ContextOwner {
    ContextOwner(const mjModel* model, int font_scale, int multisamples, int shadow_size);
    ~ContextOwner();  // needs the GL context current: see ~OffscreenRenderer
    mjrContext context;
  };
  struct DataDeleter {
    void operator()(mjData* data) const { mj_deleteData(data); }
  };

  const EglContext* gl_;
  const mjModel* model_;
  RenderSettings settings_;
  FrameLayout layout_;
  std::unique_ptr<mjData, DataDeleter> snapshot_;
  SceneOwner scene_;
  ContextOwner context_;
  mjvOption option_;
  mjvPerturb perturb_;
  std::vector<unsigned char> bottom_up_;

  void DrawPanel(const OverlayFrame& frame, const OverlaySwitches& switches,
                 const OverlayStyle& style);
};

}  // namespace sage
