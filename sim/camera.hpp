#pragma once
// Camera rendering through MuJoCo's offscreen renderer on a headless EGL context: RGB (or a
// multispectral camera's R, G, NIR) as the sensor sends it, and as Truth the metric depth and the
// instance id and material of every pixel. Both passes draw the render model's tile meshes, the
// Truth pass with each surface's id for a texture (see render_model.hpp); geoms beyond the far
// distance or outside the view are culled before drawing (the CPU renders). The sky is painted
// where nothing was drawn.
// Camera frame: OpenCV (x right, y down, z forward).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/agents.hpp"
#include "sim/egl_context.hpp"
#include "sim/world.hpp"
#include "system/msgs/messages.hpp"

namespace sylva::sim {

struct CameraConfig {
  int width = 640, height = 480;      // reduced from the Alvium's 5496 x 3672 (SPEC.md)
  double focal_mm = 8.5;              // lens
  double sensor_width_mm = 14.1;      // Alvium 1800 U-2040c
  // Lens distortion, OpenCV radial-tangential: k1 k2 p1 p2 k3 (all 0: a pinhole). The image is
  // rendered as a pinhole wide enough to cover the distorted view, then resampled.
  std::array<double, 5> distortion{};
  double near_m = 0.05;
  double max_distance_m = 80;         // far plane and culling distance
  // Level of detail: each tile of the render model is drawn at the coarsest level whose chord
  // error projects to at most this many pixels at the tile's nearest point (the finest otherwise).
  double lod_pixel_error = 3.0;
  // Imaging: digital numbers = gain x exposure x rendered + shot noise + read noise, clipped.
  double exposure = 1.0;              // relative exposure (low light: < 1)
  // Motion blur: the image is the mean of motion_blur_samples renders spread over
  // exposure_time_s around the frame time (1: an instant).
  double exposure_time_s = 0.005;
  int motion_blur_samples = 1;
  // Rolling shutter: rows are read out top to bottom over rolling_shutter_s (0: global shutter),
  // rendered in rolling_shutter_bands bands, each from the pose at its middle row's time.
  double rolling_shutter_s = 0;
  int rolling_shutter_bands = 16;
  double gain = 1.0;
  double shot_noise = 0.35;           // sigma = shot_noise x sqrt(DN) (photon noise)
  double read_noise_dn = 1.5;         // sigma in DN
  std::string Validate() const;       // empty when valid
};

// The sensor's noise and exposure applied to a rendered 8-bit image, in place (deterministic for a
// given seed and frame index).
void ApplyImaging(const CameraConfig& config, std::uint64_t seed, const std::string& camera, int frame,
                  std::vector<std::uint8_t>* rgb);

// Intrinsics of a config (square pixels, principal point at the centre) with its distortion.
msgs::CameraIntrinsics Intrinsics(const CameraConfig& config);

// OpenCV's radial-tangential model on normalised image coordinates, and its inverse (fixed-point
// iteration, as cv::undistortPoints does).
Eigen::Vector2d Distort(const std::array<double, 5>& d, const Eigen::Vector2d& undistorted);
Eigen::Vector2d Undistort(const std::array<double, 5>& d, const Eigen::Vector2d& distorted);

constexpr std::uint32_t kSkyId = 0xFFFFFFFEu;  // instance id of pixels that see no geometry
constexpr std::int32_t kAgentMaterial = -2;     // CameraFrame::material of pixels that see an agent
constexpr int kMaxDrawnAgents = 256;            // per frame (the scene's spare capacity)

struct CameraFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;        // row-major, top row first, 3 channels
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

class CameraRenderer {
 public:
  // Opens an EGL context and MuJoCo's GL resources for the world's render model; throws
  // std::runtime_error when the world has none or EGL fails. `slot` of `renderers` working at
  // once: each slot its own display where there are several, and the cores shared out among
  // their rasterisers (see EglContext).
  explicit CameraRenderer(const World& world, int slot = 0, int renderers = 1);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  // truth = false: RGB only (one pass instead of two; depth, instance and material stay empty).
  // `agents` (may be null): dynamic agents drawn where they are at true time t_ns.
  CameraFrame Render(const Eigen::Isometry3d& T_world_cam, const CameraConfig& config, bool truth = true,
                     const std::vector<AgentSet>* agents = nullptr, msgs::TimeNs t_ns = 0, Bands bands = Bands::kRgb);
  // A moving camera: T_world_cam at any true time, for motion blur and rolling shutter; the
  // frame is taken at t_ns (the middle of the exposure, the first row's readout).
  using PoseAt = std::function<Eigen::Isometry3d(msgs::TimeNs)>;
  CameraFrame Render(const PoseAt& pose_at, msgs::TimeNs t_ns, const CameraConfig& config, bool truth = true,
                     const std::vector<AgentSet>* agents = nullptr, Bands bands = Bands::kRgb);

  const std::string& gl_renderer() const { return egl_.renderer(); }
  // Releases the GL context from the calling thread; the next Render (on any thread) takes it.
  void Release() const { egl_.Release(); }

 private:
  struct Gl;
  struct Remap;
  // The remap of a distorted camera (kept while the config's intrinsics stay the same): a pinhole
  // focal length short enough that every distorted pixel's ray falls inside the pinhole image,
  // and each pixel's source in it.
  static void PrepareRemap(const CameraConfig& config, Remap* map);
  // The scene of one pass (colour or Truth) seen from T_world_cam at t_ns (culled, levels of
  // detail chosen, front to back, agents added, colours for `bands`) with the GL camera's frustum
  // on rows [row0, row1); adds its counts to stats.
  void Prepare(const Eigen::Isometry3d& T_world_cam, msgs::TimeNs t_ns, const CameraConfig& config,
               const msgs::CameraIntrinsics& k, int row0, int row1, const std::vector<AgentSet>* agents,
               bool truth_pass, Bands bands, CameraFrame* stats);
  CameraFrame Resample(const CameraFrame& pinhole, const Remap& map) const;
  // The sky, where a colour pass drew nothing (depth 1), in an OpenGL-ordered image; `row_pose`
  // is the camera pose of each image row (top first), `k` the intrinsics rendered.
  static void PaintSky(const std::vector<float>& depth, const std::vector<Eigen::Isometry3d>& row_pose,
                       const msgs::CameraIntrinsics& k, Bands bands, std::vector<unsigned char>* rgb);
  const World& world_;
  EglContext egl_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace sylva::sim
