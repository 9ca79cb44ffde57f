#include "harness/recording/offscreen_renderer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "harness/recording/recording_error.h"

namespace sage {
namespace {

// Checked before any MuJoCo rendering call, since MuJoCo reports its own errors by exiting.
const mjModel* CheckedModel(const EglContext& gl, const mjModel* model,
                            const RenderSettings& settings) {
  if (model == nullptr) throw RecordingError("recording: no model to render");
  if (settings.width <= 0 || settings.height <= 0) {
    throw RecordingError("recording: frame size " + std::to_string(settings.width) + "x" +
                         std::to_string(settings.height) + " is not positive");
  }
  const int offwidth = model->vis.global.offwidth;
  const int offheight = model->vis.global.offheight;
  if (offwidth < settings.width || offheight < settings.height) {
    throw RecordingError("recording: the model's offscreen buffer is " + std::to_string(offwidth) +
                         "x" + std::to_string(offheight) + " but a " +
                         std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                         " frame was requested: set <visual><global offwidth=\"" +
                         std::to_string(settings.width) + "\" offheight=\"" +
                         std::to_string(settings.height) + "\"/> (or larger) in the MJCF");
  }
  for (const int setting :
       {settings.shadows, settings.multisamples, settings.shadow_size, settings.reflections}) {
    if (setting < 0 && setting != RenderSettings::kAuto && setting != RenderSettings::kModelValue) {
      throw RecordingError(
          "recording: shadows, multisamples, shadow_size and reflections must be kAuto, "
          "kModelValue or "
          "not negative, got " +
          std::to_string(setting));
    }
  }
  if (settings.max_overlay_geoms < 0) {
    throw RecordingError("recording: max_overlay_geoms is negative");
  }
  gl.MakeCurrent();
  return model;
}

int Resolve(int setting, int model_value, bool software, int software_value) {
  if (setting == RenderSettings::kModelValue) return model_value;
  if (setting == RenderSettings::kAuto) return software ? software_value : model_value;
  return setting;  // CheckedModel refused every other negative value
}

int FontScale(const RenderSettings& settings) {
  if (settings.font_scale != 0) return settings.font_scale;
  return settings.height >= 720 ? mjFONTSCALE_150 : mjFONTSCALE_100;
}

}  // namespace

OffscreenRenderer::SceneOwner::SceneOwner(const mjModel* model, int maxgeom) {
  mjv_defaultScene(&scene);
  mjv_makeScene(model, &scene, maxgeom);
}

OffscreenRenderer::SceneOwner::~SceneOwner() { mjv_freeScene(&scene); }

OffscreenRenderer::ContextOwner::ContextOwner(const mjModel* model, int font_scale,
                                              int multisamples, int shadow_size) {
  mjr_defaultContext(&context);
  // mjr_makeContext reads these from the model: hand it a shallow copy of the model struct
  // (sharing every array, which the call only reads) with the two numbers replaced.
  mjModel adjusted = *model;
  adjusted.vis.quality.offsamples = multisamples;
  adjusted.vis.quality.shadowsize = shadow_size;
  mjr_makeContext(&adjusted, &context, font_scale);
}

OffscreenRenderer::ContextOwner::~ContextOwner() { mjr_freeContext(&context); }

OffscreenRenderer::OffscreenRenderer(const EglContext& gl, const mjModel* model,
                                     const RenderSettings& settings)
    : gl_(&gl),
      model_(CheckedModel(gl, model, settings)),
      settings_(settings),
      layout_(LayoutFrame(settings.width, settings.height, settings.side_panel)),
      snapshot_(mj_makeData(model)),
      // Room for the model's geoms and the decor MuJoCo adds itself, then the overlays.
      scene_(model, 2 * model->ngeom + 200 + settings.max_overlay_geoms),
      context_(
          model, FontScale(settings),
          Resolve(settings.multisamples, model->vis.quality.offsamples, gl.IsSoftware(), 0),
          Resolve(settings.shadow_size, model->vis.quality.shadowsize, gl.IsSoftware(),
                  std::min(model->vis.quality.shadowsize, RenderSettings::kSoftwareShadowSize))) {
  if (snapshot_ == nullptr) throw RecordingError("recording: mj_makeData failed");
  mjr_setBuffer(mjFB_OFFSCREEN, &context_.context);
  if (context_.context.offFBO == 0 || context_.context.currentBuffer != mjFB_OFFSCREEN) {
    throw RecordingError("recording: MuJoCo made no offscreen framebuffer (OpenGL context: " +
                         gl.Description() + ")");
  }
  if (context_.context.offWidth < settings.width || context_.context.offHeight < settings.height) {
    throw RecordingError("recording: the offscreen framebuffer is " +
                         std::to_string(context_.context.offWidth) + "x" +
                         std::to_string(context_.context.offHeight) + ", smaller than the frame");
  }
  mjv_defaultOption(&option_);
  mjv_defaultPerturb(&perturb_);
  scene_.scene.flags[mjRND_SHADOW] = Resolve(settings.shadows, 1, gl.IsSoftware(), 0) != 0 ? 1 : 0;
  scene_.scene.flags[mjRND_REFLECTION] =
      Resolve(settings.reflections, 1, gl.IsSoftware(), 0) != 0 ? 1 : 0;
}

OffscreenRenderer::~OffscreenRenderer() {
  // The members free OpenGL objects after this body: the context must be current for that.
  try {
    gl_->MakeCurrent();
  } catch (const RecordingError&) {
    // Nothing else can be done in a destructor; the objects die with the context.
  }
}

OverlayGeomCount OffscreenRenderer::Render(const mjData* data, const mjvCamera& camera,
                                           const OverlayFrame& frame,
                                           const OverlaySwitches& switches,
                                           const OverlayStyle& style) {
  gl_->MakeCurrent();
  // mjv_updateScene takes a mutable mjData (it may use its stack as scratch memory): give it a
  // copy so that recording can never change the simulation.
  mj_copyData(snapshot_.get(), model_, data);
  mjvCamera view = camera;
  mjvScene& scene = scene_.scene;
  mjv_updateScene(model_, snapshot_.get(), &option_, &perturb_, &view, mjCAT_ALL, &scene);
  const OverlayGeomCount count = AppendOverlayGeoms(frame, switches, style, &scene);

  mjrContext& context = context_.context;
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  mjr_render(layout_.scene, &scene, &context);
  if (layout_.panel.width > 0) {
    DrawPanel(frame, switches, style);
  } else if (switches.text) {
    char time_text[32];
    std::snprintf(time_text, sizeof(time_text), "%.2f s", frame.time);
    std::string titles = "time";
    std::string values = time_text;
    if (!frame.planner.empty()) {
      titles += "\nplanner";
      values += "\n" + frame.planner;
    }
    for (const auto& [title, value] : frame.text) {
      titles += "\n" + title;
      values += "\n" + value;
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, layout_.scene, titles.c_str(), values.c_str(),
                &context);
  }
  mjr_finish();
  return count;
}

void OffscreenRenderer::DrawPanel(const OverlayFrame& frame, const OverlaySwitches& switches,
                                  const OverlayStyle& style) {
  const mjrContext& context = context_.context;
  const mjrRect& panel = layout_.panel;
  mjr_rectangle(panel, 0.11f, 0.12f, 0.14f, 1.0f);
  const int pad = std::max(4, context.charHeight / 3);
  const int row = context.charHeight + pad / 2;
  const auto pixels = [&](const std::string& text) {
    int sum = 0;
    for (const char c : text) {
      const int k = static_cast<unsigned char>(c);
      sum += k < 127 ? context.charWidth[k] : context.charWidth[static_cast<int>('?')];
    }
    return sum;
  };
  // One row per text line from the top (wrapped short of the width: mjr_overlay pads its text and
  // does not clip it), then the legend below it while rows remain: the
  // numbers first, the legend's least important lines are the ones left out.
  int top = panel.bottom + panel.height - pad;
  const auto text_row = [&](int indent, const std::string& text) {
    const mjrRect rect = {panel.left + indent, top - row, panel.width - indent - pad, row};
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, rect, text.c_str(), nullptr, &context);
    top -= row;
  };
  if (switches.text) {
    for (const std::string& line : PanelLines(frame, panel.width - 4 * pad, pixels)) {
      if (top - row < panel.bottom) break;
      text_row(pad, line);
    }
    top -= row / 2;
  }
  if (switches.legend) {
    const int swatch = std::max(4, context.charHeight - 4);
    for (const LegendEntry& entry : Legend(frame, switches, style)) {
      if (top - row < panel.bottom) break;
      int x = panel.left + 2 * pad;
      for (const Rgba& rgba : entry.swatches) {
        mjr_rectangle({x, top - row + (row - swatch) / 2, swatch, swatch}, rgba[0], rgba[1],
                      rgba[2], 1.0f);
        x += swatch + 2;
      }
      text_row(x - panel.left + pad / 2, entry.label);
    }
  }
}

void OffscreenRenderer::ReadPixels(std::vector<unsigned char>* rgb) {
  gl_->MakeCurrent();
  const size_t row = 3 * static_cast<size_t>(settings_.width);
  const size_t rows = static_cast<size_t>(settings_.height);
  bottom_up_.resize(row * rows);
  rgb->resize(row * rows);
  const mjrRect viewport = {0, 0, settings_.width, settings_.height};
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_.context);
  for (size_t r = 0; r < rows; ++r) {
    std::memcpy(rgb->data() + r * row, bottom_up_.data() + (rows - 1 - r) * row, row);
  }
}

}  // namespace sage
