#include "envs/osmesa_renderer.h"

#include <GL/gl.h>

#include <algorithm>

#include "core/util/errors.h"
#include "envs/mujoco_errors.h"

namespace skipframe {

RenderQuality parse_render_quality(const std::string& name) {
  if (name == "default") return RenderQuality::Default;
  if (name == "fast") return RenderQuality::Fast;
  usage_error("render quality '{}' is not one of: default, fast", name);
}

const char* to_string(RenderQuality quality) { return quality == RenderQuality::Fast ? "fast" : "default"; }

OsmesaRenderer::OsmesaRenderer(mjModel* model, int width, int height, RenderQuality quality)
    : width_(width), height_(height), quality_(quality), dummy_buffer_(4), rgb_rows_(3u * width * height) {
  install_mujoco_error_handlers();
  if (width < 1 || height < 1 || width > 4096 || height > 4096) {
    usage_error("render size {}x{} is out of range: width and height must be in 1..4096", width, height);
  }
  // A compatibility context: MuJoCo 2.2's renderer needs legacy GL (a core profile fails with
  // "ARB_framebuffer_object required").
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context_ == nullptr) throw MujocoError("OSMesaCreateContextExt failed");
  make_current();

  // The offscreen framebuffer only needs to hold the requested frame; shrinking it from the
  // 640x480 default gives byte-identical pixels and less work per frame.
  model->vis.global.offwidth = width;
  model->vis.global.offheight = height;
  if (quality == RenderQuality::Fast) model->vis.quality.offsamples = 0;

  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjv_defaultPerturb(&perturb_);
  mjr_defaultContext(&render_context_);
  mjv_makeScene(model, &scene_, 1000);
  mjr_makeContext(model, &render_context_, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &render_context_);
  if (render_context_.currentBuffer != mjFB_OFFSCREEN) throw MujocoError("offscreen rendering is not supported");
  if (quality == RenderQuality::Fast) scene_.flags[mjRND_SHADOW] = 0;
  camera_.type = mjCAMERA_FIXED;
}

OsmesaRenderer::~OsmesaRenderer() {
  if (context_ != nullptr) {
    make_current();
    mjr_freeContext(&render_context_);
    mjv_freeScene(&scene_);
    OSMesaDestroyContext(context_);
  }
}

void OsmesaRenderer::make_current() {
  // Several renderers (train and eval environments) can share a thread; each call binds its own.
  if (OSMesaGetCurrentContext() != context_ &&
      !OSMesaMakeCurrent(context_, dummy_buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw MujocoError("OSMesaMakeCurrent failed");
  }
}

void OsmesaRenderer::render(const mjModel* model, mjData* data, int camera_id, std::uint8_t* chw_out) {
  make_current();
  camera_.fixedcamid = camera_id;
  mjr_setBuffer(mjFB_OFFSCREEN, &render_context_);
  mjv_updateScene(model, data, &option_, &perturb_, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &render_context_);
  mjr_readPixels(rgb_rows_.data(), nullptr, viewport, &render_context_);
  // GL's row 0 is the bottom of the image: flip while splitting RGB into channel planes.
  const std::size_t plane = static_cast<std::size_t>(width_) * height_;
  for (int row = 0; row < height_; ++row) {
    const std::uint8_t* source = rgb_rows_.data() + static_cast<std::size_t>(height_ - 1 - row) * width_ * 3;
    const std::size_t offset = static_cast<std::size_t>(row) * width_;
    for (int col = 0; col < width_; ++col) {
      chw_out[offset + col] = source[3 * col];
      chw_out[plane + offset + col] = source[3 * col + 1];
      chw_out[2 * plane + offset + col] = source[3 * col + 2];
    }
  }
}

}  // namespace skipframe
