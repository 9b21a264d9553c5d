#pragma once
// Camera rendering through MuJoCo's offscreen renderer on a headless EGL context: RGB (or a
// multispectral camera's R, G, NIR) as the sensor sends it, and as Truth the metric depth and the
// instance id and material of every pixel. One pass draws the render model's tile meshes and
// writes, beside the colour, each surface's id from its texel of the Truth texture (see
// render_model.hpp; the fixed pipeline, Shading::kFixedFunction, draws a second pass for it); geoms
// beyond the far distance or outside the view are culled before drawing (the CPU renders). The
// sky is painted where nothing was drawn.
// Camera frame: OpenCV (x right, y down, z forward).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/sensors/camera_model.hpp"
#include "sim/sensors/egl_context.hpp"
#include "sim/world/agents.hpp"
#include "sim/world/world.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

constexpr std::uint32_t kSkyId = 0xFFFFFFFEu;  // instance id of pixels that see no geometry
constexpr std::int32_t kAgentMaterial = -2;    // CameraFrame::material of pixels that see an agent
constexpr int kMaxDrawnAgents = 256;           // per frame (the scene's spare capacity)

struct CameraFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 channels
  // Truth (empty when rendered without it):
  std::vector<float> depth_m;           // Truth: z along the optical axis (0 for sky)
  std::vector<std::uint32_t> instance;  // Truth: instance id (0 terrain, kSkyId sky)
  std::vector<std::int32_t> material;   // Truth: material index (-1 sky, kAgentMaterial an agent)
  // Of the colour pass: geoms drawn, culled and drawn at a level coarser than the finest, and the
  // triangles of the meshes drawn.
  int geoms_drawn = 0, geoms_culled = 0, geoms_coarse = 0;
  long triangles_drawn = 0;
};

// What a colour pass records: the visible R, G, B, or a multispectral camera's R, G and NIR (the
// Survey3W's bands). NIR is each surface's NIR reflectance lit as its colours are (agents:
// AgentSet::kNir); the sky's NIR is the mean of its R and G.
enum class Bands { kRgb, kRgn };

// How the passes shade. kProgram: a GL program that lights each vertex as MuJoCo's fixed-function
// set-up does and takes its surface texel at the vertex, so that a CPU renderer sets up no texture
// coordinates and samples no texture (see camera.cpp); the images are the fixed pipeline's within
// 1 DN, with the same depths and ids. kFixedFunction: that pipeline itself (the program's
// reference).
enum class Shading { kProgram, kFixedFunction };

class CameraRenderer {
 public:
  // Opens an EGL context and MuJoCo's GL resources for the world's render model; throws
  // std::runtime_error when the world has none or EGL fails. `slot` of `renderers` working at
  // once: each slot its own display where there are several, and the cores shared out among
  // their rasterisers (see EglContext).
  explicit CameraRenderer(const World& world, int slot = 0, int renderers = 1,
                          Shading shading = Shading::kProgram);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  // truth = false: RGB only (depth, instance and material stay empty; the fixed pipeline draws
  // one pass instead of two).
  // `agents` (may be null): dynamic agents drawn where they are at true time t_ns.
  CameraFrame Render(const Eigen::Isometry3d& T_world_cam, const CameraConfig& config,
                     bool truth = true, const std::vector<AgentSet>* agents = nullptr,
                     msgs::TimeNs t_ns = 0, Bands bands = Bands::kRgb);
  // A moving camera: T_world_cam at any true time, for motion blur and rolling shutter; the
  // frame is taken at t_ns (the middle of the exposure, the first row's readout).
  using PoseAt = std::function<Eigen::Isometry3d(msgs::TimeNs)>;
  CameraFrame Render(const PoseAt& pose_at, msgs::TimeNs t_ns, const CameraConfig& config,
                     bool truth = true, const std::vector<AgentSet>* agents = nullptr,
                     Bands bands = Bands::kRgb);

  const std::string& gl_renderer() const { return egl_.renderer(); }
  // Releases the GL context from the calling thread; the next Render (on any thread) takes it.
  void Release() const { egl_.Release(); }

 private:
  struct Gl;
  // The scene of one pass seen from T_world_cam at t_ns (culled, levels of detail chosen, front to
  // back, agents added, colours for `bands`) with the GL camera's frustum on rows [row0, row1);
  // adds its counts to stats. truth_pass: the fixed pipeline's Truth pass (surface-id textures,
  // unlit); record_agents: keeps the agents drawn, for the Truth's instances.
  void Prepare(const Eigen::Isometry3d& T_world_cam, msgs::TimeNs t_ns, const CameraConfig& config,
               const msgs::CameraIntrinsics& k, int row0, int row1,
               const std::vector<AgentSet>* agents, bool truth_pass, bool record_agents,
               Bands bands, CameraFrame* stats);
  // Sorts the scene's first `kept` geoms front to back from `eye` (see camera.cpp).
  void SortFrontToBack(const Eigen::Vector3d& eye, int kept);
  // Adds the agents present at t_ns to the scene after its first `kept` geoms (at most
  // kMaxDrawnAgents, within the scene's capacity), coloured as Prepare's pass; returns the geoms
  // kept with them. record_agents: keeps their axes in Gl::agents.
  int AddAgents(const std::vector<AgentSet>* agents, msgs::TimeNs t_ns, bool truth_pass,
                bool record_agents, Bands bands, int kept);
  // Draws the scene prepared on image rows [row0, row1); with the program, writing the surface ids
  // too when with_truth.
  void Draw(const CameraConfig& config, int row0, int row1, bool with_truth);
  // Reads a colour pass back into Gl::rgb, the sky painted (PaintSky, with each row's pose of the
  // sub-exposure); with_truth: also the depth and, with the program, the surface ids.
  void ReadColour(const CameraConfig& config, const msgs::CameraIntrinsics& k,
                  const std::vector<Eigen::Isometry3d>& sample_pose, bool with_truth, Bands bands);
  // The Truth of the frame's pixels (depth, instance, material) from the read-back depth and
  // surface ids, `row_pose` each image row's camera pose of the Truth's sub-exposure.
  void DecodeTruth(const CameraConfig& config, const msgs::CameraIntrinsics& k,
                   const std::vector<Eigen::Isometry3d>& row_pose, CameraFrame* frame) const;
  // The GL program of a pass of the scene, writing the surface ids too or not (compiled on first
  // use; see camera.cpp).
  unsigned Program(const struct mjvScene_& scn, bool ids);
  const World& world_;
  Shading shading_;
  EglContext egl_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace sylva::sim
