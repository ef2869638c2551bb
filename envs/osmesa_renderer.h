#pragma once
// Headless rendering of a MuJoCo scene with OSMesa (Mesa's software rasteriser), the way
// dm_control's osmesa backend does it, into uint8 CHW frames.
//
// Quality: `default` keeps dm_control's visuals (the model's shadow map, 2048 in the suite's
// visual settings, and MuJoCo's 4x multisampling), so frames match dm_control's. `fast` turns
// both off: 3-10x faster, different pixels (docs/tasks.md).
#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <string>
#include <vector>

namespace skipframe {

enum class RenderQuality { Default, Fast };

RenderQuality parse_render_quality(const std::string& name);  // "default" | "fast"
const char* to_string(RenderQuality quality);

class OsmesaRenderer {
 public:
  // Prepares an OSMesa context and a MuJoCo render context for `model` at width x height.
  // Sets the model's offscreen buffer size (and, for `fast`, its multisampling) before the
  // render context is made; physics does not read those fields.
  OsmesaRenderer(mjModel* model, int width, int height, RenderQuality quality);
  ~OsmesaRenderer();
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

  // Renders `data` from fixed camera `camera_id` into out (3 x height x width, row 0 at the top).
  void render(const mjModel* model, mjData* data, int camera_id, std::uint8_t* chw_out);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void make_current();

  int width_, height_;
  RenderQuality quality_;
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> dummy_buffer_;  // MuJoCo draws into its own framebuffer object
  std::vector<std::uint8_t> rgb_rows_;      // read-back buffer, bottom row first
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjvPerturb perturb_;
  mjrContext render_context_;
};

}  // namespace skipframe
