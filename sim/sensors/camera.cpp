#include "sim/sensors/camera.hpp"

#include "sim/sensors/camera_cull.hpp"
#include "sim/sensors/camera_image.hpp"
#include "sim/sensors/camera_shading.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace sylva::sim {

struct CameraRenderer::Gl {
  MjDataPtr data;
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  int tex_rgn = -1, tex_truth = -1,
      tex_plain = -1;  // the render model's R-G-NIR, Truth and white textures
  // The programs the passes draw with (camera_shading.hpp), by their lights' kinds (directional or
  // not) and whether they write the surface ids too.
  struct Program {
    std::vector<bool> directional;
    bool ids;
    GLuint id;
  };
  std::vector<Program> programs;
  GLuint ids_buffer = 0;  // the offscreen framebuffer's second colour buffer: the surface ids

  std::vector<mjvGeom> sorted;
  CameraRemap remap;
  std::vector<unsigned char> rgba, rgb, ids;
  std::vector<float> depth;  // of the Truth sub-exposure
  struct DrawnAgent {
    Eigen::Vector3d bottom, top;  // the capsule's axis
    std::uint32_t id;
  };
  std::vector<DrawnAgent> agents;  // of the Truth's sub-exposure
  std::vector<std::int8_t>
      group_level;  // per level-of-detail group: the level drawn (< 0: undecided, or none)
};

namespace {

// The Truth's flat colour for the agents, which have no surface texel: never a surface's
// id, which keeps every channel under 255 (EncodeSurface).
constexpr std::uint8_t kAgentTruthRgb[3] = {255, 0, 0};
const std::array<float, 4> kAgentTruthId = {kAgentTruthRgb[0] / 255.0f, kAgentTruthRgb[1] / 255.0f,
                                            kAgentTruthRgb[2] / 255.0f, 1.0f};

bool IsColour(const unsigned char* px, const std::uint8_t (&rgb)[3]) {
  return px[0] == rgb[0] && px[1] == rgb[1] && px[2] == rgb[2];
}

// llvmpipe's rasteriser threads for each of `renderers` working at once: alone, llvmpipe's
// default (one per core); else the cores left over by the renderers' own threads, shared out. Where
// the renderers fill the cores, each rasterises its own scenes: on 2 cores, 2 renderers without
// rasteriser threads made 10 % more images per second than with one each, on 8 % less CPU
// (camera_bench PayloadSecond/2, medians of 15 alternated pairs).
int RasterThreads(int renderers) {
  if (renderers <= 1) return -1;
  return std::max(0, static_cast<int>(std::thread::hardware_concurrency()) / renderers - 1);
}

}  // namespace

CameraRenderer::CameraRenderer(const World& world, int slot, int renderers, Shading shading)
    : world_(world),
      shading_(shading),
      egl_(slot, RasterThreads(renderers)),
      gl_(std::make_unique<Gl>()) {
  const mjModel* m = world_.render_model();
  if (!m) throw std::runtime_error("camera: the world was built without its render model");
  InstallMujocoHandlers();
  gl_->data.reset(mj_makeData(m));
  mj_forward(m, gl_->data.get());
  mjv_defaultScene(&gl_->scene);
  mjv_makeScene(m, &gl_->scene, m->ngeom + 100 + kMaxDrawnAgents);
  mjr_defaultContext(&gl_->context);
  mjr_makeContext(m, &gl_->context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->context);
  // The surface textures hold one texel per surface: sampled nearest, never blended (MuJoCo
  // uploads them filtered, with mipmaps).
  gl_->tex_rgn = mj_name2id(m, mjOBJ_TEXTURE, kRgnTexture);
  gl_->tex_truth = mj_name2id(m, mjOBJ_TEXTURE, kTruthTexture);
  gl_->tex_plain = mj_name2id(m, mjOBJ_TEXTURE, kPlainTexture);
  if (gl_->tex_rgn < 0 || gl_->tex_truth < 0 || gl_->tex_plain < 0)
    throw std::runtime_error("camera: the render model has no surface textures");
  for (const char* name : {kColourTexture, kRgnTexture, kTruthTexture, kPlainTexture}) {
    glBindTexture(GL_TEXTURE_2D, gl_->context.texture[mj_name2id(m, mjOBJ_TEXTURE, name)]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  if (shading_ == Shading::kProgram) {
    // The surface ids' colour buffer, beside MuJoCo's own in its offscreen framebuffer.
    glGenRenderbuffers(1, &gl_->ids_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, gl_->ids_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, gl_->context.offWidth, gl_->context.offHeight);
    glBindFramebuffer(GL_FRAMEBUFFER, gl_->context.offFBO);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER,
                              gl_->ids_buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error(
          "camera: the GL cannot add a colour buffer to MuJoCo's offscreen framebuffer");
  }
  mjv_defaultOption(&gl_->option);
  for (int g = 0; g < mjNGROUP; ++g) gl_->option.geomgroup[g] = g < 3;  // not the UAV (group 3)
  gl_->scene.flags[mjRND_SHADOW] = 0;
  gl_->scene.flags[mjRND_REFLECTION] = 0;
  // The sky is painted after the readback, where no geometry was drawn: MuJoCo's skybox shades
  // every pixel once more, which costs a CPU renderer a tenth of its time. No horizon haze.
  gl_->scene.flags[mjRND_SKYBOX] = 0;
  gl_->scene.flags[mjRND_HAZE] = 0;
}

CameraRenderer::~CameraRenderer() {
  try {
    egl_.MakeCurrent();
    for (const Gl::Program& p : gl_->programs) glDeleteProgram(p.id);
    if (gl_->ids_buffer) glDeleteRenderbuffers(1, &gl_->ids_buffer);
    mjr_freeContext(&gl_->context);
  } catch (const std::exception&) {
    // Current on another thread: the GL objects go with the context itself.
  }
  mjv_freeScene(&gl_->scene);
}

CameraFrame CameraRenderer::Render(const Eigen::Isometry3d& T_world_cam, const CameraConfig& c,
                                   bool truth, const std::vector<AgentSet>* agents,
                                   msgs::TimeNs t_ns, Bands bands) {
  return Render([&](msgs::TimeNs) { return T_world_cam; }, t_ns, c, truth, agents, bands);
}

unsigned CameraRenderer::Program(const mjvScene& scn, bool ids) {
  // MuJoCo enables GL lights 0.. for the scene's lights in order, at most 8.
  std::vector<bool> directional(std::min(scn.nlight, 8));
  for (std::size_t i = 0; i < directional.size(); ++i)
    directional[i] = scn.lights[i].directional != 0;
  for (const Gl::Program& p : gl_->programs) {
    if (p.directional == directional && p.ids == ids) return p.id;
  }
  gl_->programs.push_back(
      {directional, ids, CompileCameraProgram(ids, directional, kAgentTruthId)});
  return gl_->programs.back().id;
}

namespace {

constexpr std::int8_t kUndecided = -1;  // Gl::group_level: no level chosen yet

// The GL camera: MuJoCo looks along `forward` with `up`; OpenCV's z forward, y down. The
// frustum of image rows [row0, row1) (the whole image, or a rolling shutter's band).
void SetGlCamera(const Eigen::Isometry3d& T_world_cam, const CameraConfig& c,
                 const msgs::CameraIntrinsics& k, int row0, int row1, mjvScene* scn) {
  const Eigen::Vector3d eye = T_world_cam.translation(), forward = T_world_cam.linear().col(2),
                        up = -T_world_cam.linear().col(1);
  for (mjvGLCamera& cam : scn->camera) {
    for (int i = 0; i < 3; ++i) {
      cam.pos[i] = static_cast<float>(eye[i]);
      cam.forward[i] = static_cast<float>(forward[i]);
      cam.up[i] = static_cast<float>(up[i]);
    }
    cam.frustum_near = static_cast<float>(c.near_m);
    cam.frustum_far = static_cast<float>(c.max_distance_m);
    cam.frustum_center = 0;
    cam.frustum_top = static_cast<float>(c.near_m * (k.cy - row0) / k.fy);
    cam.frustum_bottom = static_cast<float>(c.near_m * (k.cy - row1) / k.fy);
  }
}

}  // namespace

void CameraRenderer::Prepare(const Eigen::Isometry3d& T_world_cam, msgs::TimeNs t_ns,
                             const CameraConfig& c, const msgs::CameraIntrinsics& k, int row0,
                             int row1, const std::vector<AgentSet>* agents, bool truth_pass,
                             bool record_agents, Bands bands, CameraFrame* stats) {
  const mjModel* m = world_.render_model();
  mjvScene& scn = gl_->scene;
  mjvCamera free_camera;
  mjv_defaultCamera(&free_camera);
  mjv_updateScene(m, gl_->data.get(), &gl_->option, nullptr, &free_camera, mjCAT_ALL, &scn);

  // Cull: keep the geoms whose bounding sphere is within the far distance and inside the view of
  // rows [row0, row1): inside the cone round its corners, and not wholly outside one of its four
  // side planes. The level of detail is chosen per group (tile), from the least depth
  // of the group's box inside the image's side planes.
  const CullView view = MakeCullView(T_world_cam, c, k, row0, row1);
  const std::vector<TessellationConfig>& levels = world_.config().render.levels;
  const std::vector<LodGroup>& groups = world_.render_groups();
  gl_->group_level.assign(groups.size(), kUndecided);
  int kept = 0, coarse = 0;
  long triangles = 0;
  for (int i = 0; i < scn.ngeom; ++i) {
    mjvGeom& g = scn.geoms[i];
    const RenderGeom* info = g.objtype == mjOBJ_GEOM ? world_.RenderGeomInfo(g.objid) : nullptr;
    bool keep = true;
    if (info && info->group >= 0) {
      std::int8_t& level = gl_->group_level[info->group];
      if (level == kUndecided)
        level = GroupLevel(groups[info->group], view, levels, k.fx, c.lod_pixel_error);
      keep =
          info->lod < 0 ? level != kOutOfView : info->lod == level;  // a terrain tile: every level
    }
    if (keep && g.objtype == mjOBJ_GEOM)
      keep = InView(view, Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]), m->geom_rbound[g.objid],
                    c.max_distance_m);
    // Every geom of the render model has a surface texel; one without a texture (MuJoCo's decor,
    // none with these options) would take the previous geom's texel in the program.
    if (!keep || g.texid < 0) continue;
    if (info && info->lod > 0) ++coarse;
    if (g.objtype == mjOBJ_GEOM && g.type == mjGEOM_MESH)
      triangles += m->mesh_facenum[m->geom_dataid[g.objid]];
    if (truth_pass) {
      // Truth: the surface-id texture, unlit (the emission saturates the lit colour to white,
      // which the texture then multiplies: each texel exactly).
      if (g.texid >= 0) g.texid = gl_->tex_truth;  // every geom of the render model has one
      for (int ch = 0; ch < 3; ++ch) g.rgba[ch] = 1.0f;
      g.rgba[3] = 1.0f;
      g.emission = 1.0f;
      g.specular = 0.0f;
    } else if (bands == Bands::kRgn) {
      // The multispectral camera: R, G and NIR reflectance in the three channels, lit alike.
      if (g.texid >= 0) g.texid = gl_->tex_rgn;
    }
    scn.geoms[kept++] = g;
  }
  SortFrontToBack(view.eye, kept);
  kept = AddAgents(agents, t_ns, truth_pass, record_agents, bands, kept);
  if (stats) {
    stats->geoms_drawn += kept;
    stats->geoms_culled += scn.ngeom - kept;
    stats->geoms_coarse += coarse;
    stats->triangles_drawn += triangles;
  }
  scn.ngeom = kept;
  SetGlCamera(T_world_cam, c, k, row0, row1, &scn);
}

void CameraRenderer::SortFrontToBack(const Eigen::Vector3d& eye, int kept) {
  const mjModel* m = world_.render_model();
  mjvScene& scn = gl_->scene;
  // Front to back, so that the depth test rejects hidden fragments before they are shaded (the
  // canopy overdraws itself many times); the terrain tiles, larger, behind the forest's of the
  // same distance.
  std::vector<std::pair<double, int>> order(kept);
  for (int i = 0; i < kept; ++i) {
    const mjvGeom& g = scn.geoms[i];
    const RenderGeom* info = g.objtype == mjOBJ_GEOM ? world_.RenderGeomInfo(g.objid) : nullptr;
    const double d = (Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]) - eye).norm() +
                     (info && info->lod < 0 ? m->geom_rbound[g.objid] : 0.0);
    order[i] = {d, i};
  }
  std::sort(order.begin(), order.end());
  gl_->sorted.assign(scn.geoms, scn.geoms + kept);
  for (int i = 0; i < kept; ++i) scn.geoms[i] = gl_->sorted[order[i].second];
}

int CameraRenderer::AddAgents(const std::vector<AgentSet>* agents, msgs::TimeNs t_ns,
                              bool truth_pass, bool record_agents, Bands bands, int kept) {
  mjvScene& scn = gl_->scene;
  // Dynamic agents: upright capsules; in the Truth all in one flat colour, told apart
  // afterwards by where the pixel's point lies (gl_->agents: those of every band).
  float agent_rgba[4] = {
      AgentSet::kRgb[0], AgentSet::kRgb[1],
      bands == Bands::kRgn ? static_cast<float>(AgentSet::kNir) : AgentSet::kRgb[2], 1.0f};
  if (truth_pass) {
    for (int ch = 0; ch < 3; ++ch) agent_rgba[ch] = kAgentTruthRgb[ch] / 255.0f;
  }
  int drawn_agents = 0;
  for (const AgentSet& set : agents ? *agents : std::vector<AgentSet>{}) {
    if (!set.Present(t_ns)) continue;
    for (int a = 0; a < set.size() && kept < scn.maxgeom && drawn_agents < kMaxDrawnAgents;
         ++a, ++drawn_agents) {
      const Eigen::Vector3d foot = set.Position(a, t_ns);
      const mjtNum size[3] = {set.radius(), 0.5 * set.height() - set.radius(), 0};
      const mjtNum pos[3] = {foot.x(), foot.y(), foot.z() + 0.5 * set.height()};
      const mjtNum mat[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      mjvGeom& g = scn.geoms[kept++];
      mjv_initGeom(&g, mjGEOM_CAPSULE, size, pos, mat, agent_rgba);
      g.category = mjCAT_DECOR;
      g.texid = gl_->tex_plain;
      if (truth_pass) {
        g.emission = 1.0f;
        g.specular = 0.0f;
      }
      if (record_agents) {
        gl_->agents.push_back({foot + Eigen::Vector3d(0, 0, set.radius()),
                               foot + Eigen::Vector3d(0, 0, set.height() - set.radius()),
                               set.id(a)});
      }
    }
  }
  return kept;
}

void CameraRenderer::Draw(const CameraConfig& c, int row0, int row1, bool with_truth) {
  const bool program = shading_ == Shading::kProgram;
  const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  const mjrRect viewport = {0, c.height - row1, c.width, row1 - row0};
  if (program) {
    glUseProgram(Program(gl_->scene, with_truth));
    if (with_truth) {
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, gl_->context.texture[gl_->tex_truth]);
      glActiveTexture(GL_TEXTURE0);
      glDrawBuffers(2, both);
    }
  }
  mjr_render(viewport, &gl_->scene, &gl_->context);
  if (program) {
    glUseProgram(0);
    if (with_truth) glDrawBuffers(1, both);
  }
}

void CameraRenderer::ReadColour(const CameraConfig& c, const msgs::CameraIntrinsics& k,
                                const std::vector<Eigen::Isometry3d>& sample_pose, bool with_truth,
                                Bands bands) {
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  // The colour with its alpha, 0 where nothing was drawn (MuJoCo clears to 0 0 0 0, every
  // geom is opaque): the sky goes there. The depth for Truth (the middle sub-exposure's).
  gl_->rgba.resize(4 * n);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl_->context.offFBO);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, c.width, c.height, GL_RGBA, GL_UNSIGNED_BYTE, gl_->rgba.data());
  if (with_truth)
    glReadPixels(0, 0, c.width, c.height, GL_DEPTH_COMPONENT, GL_FLOAT, gl_->depth.data());
  PaintSky(gl_->rgba, sample_pose, k, bands, &gl_->rgb);
  if (shading_ == Shading::kProgram && with_truth) {  // the surface ids, from the second buffer
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, c.width, c.height, GL_RGB, GL_UNSIGNED_BYTE, gl_->ids.data());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
  }
}

CameraFrame CameraRenderer::Render(const PoseAt& pose_at, msgs::TimeNs t_ns, const CameraConfig& c,
                                   bool truth, const std::vector<AgentSet>* agents, Bands bands) {
  if (std::string e = c.Validate(); !e.empty()) throw std::invalid_argument("camera." + e);
  egl_.MakeCurrent();
  const bool distorted =
      std::any_of(c.distortion.begin(), c.distortion.end(), [](double d) { return d != 0; });
  if (distorted) PrepareRemap(c, &gl_->remap);
  msgs::CameraIntrinsics k = Intrinsics(c);  // of the pinhole image rendered
  if (distorted) k.fx = k.fy = gl_->remap.render_fx;

  // Sub-exposures spread over the exposure time (motion blur: their mean), each read out in
  // bands of rows, each band at its own time (rolling shutter). Truth: the middle sub-exposure.
  const int bands_n = c.rolling_shutter_s > 0 ? c.rolling_shutter_bands : 1;
  const int samples = c.motion_blur_samples, middle = samples / 2;
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  // GL read-back buffers, kept between frames.
  std::vector<unsigned char>& rgb = gl_->rgb;
  rgb.resize(3 * n);
  gl_->ids.resize(3 * n);
  gl_->depth.resize(n);
  std::vector<std::uint32_t> sum(samples > 1 ? 3 * n : 0, 0);
  std::vector<Eigen::Isometry3d> row_pose(c.height);     // of the middle sub-exposure
  std::vector<Eigen::Isometry3d> sample_pose(c.height);  // of the sub-exposure being rendered
  CameraFrame f;
  gl_->agents.clear();
  // The program writes the Truth's surface ids in the colour pass (a second colour buffer); the
  // fixed pipeline draws a Truth pass of its own (segment 1) with the surface-id texture.
  const bool program = shading_ == Shading::kProgram;
  for (int sample = 0; sample < samples; ++sample) {
    const msgs::TimeNs ts =
        t_ns + msgs::SecondsToNs(c.exposure_time_s * ((sample + 0.5) / samples - 0.5));
    const bool with_truth = truth && sample == middle;
    for (int segment = 0; segment <= (with_truth && !program ? 1 : 0); ++segment) {
      for (int b = 0; b < bands_n; ++b) {
        const int row0 = b * c.height / bands_n, row1 = (b + 1) * c.height / bands_n;
        const msgs::TimeNs tb =
            ts + msgs::SecondsToNs(c.rolling_shutter_s * 0.5 * (row0 + row1) / c.height);
        const Eigen::Isometry3d T = pose_at(tb);
        Prepare(T, tb, c, k, row0, row1, agents, segment == 1, with_truth && segment == 0, bands,
                sample == middle && segment == 0 ? &f : nullptr);
        std::fill(sample_pose.begin() + row0, sample_pose.begin() + row1, T);
        if (sample == middle) std::fill(row_pose.begin() + row0, row_pose.begin() + row1, T);
        Draw(c, row0, row1, with_truth);
      }
      if (segment == 0) {
        ReadColour(c, k, sample_pose, with_truth, bands);
      } else {
        const mjrRect whole = {0, 0, c.width, c.height};
        mjr_readPixels(gl_->ids.data(), nullptr, whole, &gl_->context);
      }
    }
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += rgb[i];
  }
  if (samples > 1) {
    for (std::size_t i = 0; i < sum.size(); ++i)
      rgb[i] = static_cast<unsigned char>((sum[i] + samples / 2) / samples);
  }

  // OpenGL rows run bottom-up; depth is the z-buffer of a perspective projection.
  f.width = c.width;
  f.height = c.height;
  f.rgb.resize(3 * n);
  for (int y = 0; y < c.height; ++y) {
    std::copy_n(&rgb[3 * static_cast<std::size_t>(c.height - 1 - y) * c.width], 3 * c.width,
                &f.rgb[3 * static_cast<std::size_t>(y) * c.width]);
  }
  if (truth) DecodeTruth(c, k, row_pose, &f);
  return distorted ? Resample(f, gl_->remap) : f;
}

void CameraRenderer::DecodeTruth(const CameraConfig& c, const msgs::CameraIntrinsics& k,
                                 const std::vector<Eigen::Isometry3d>& row_pose,
                                 CameraFrame* frame) const {
  CameraFrame& f = *frame;
  const std::vector<unsigned char>& ids = gl_->ids;
  const std::vector<float>& depth = gl_->depth;
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  f.depth_m.resize(n);
  f.instance.resize(n);
  f.material.resize(n);
  const double zn = c.near_m, zf = c.max_distance_m;
  const std::vector<RenderSurface>& surfaces = world_.render_surfaces();
  for (int y = 0; y < c.height; ++y) {
    const std::size_t src_row = static_cast<std::size_t>(c.height - 1 - y) * c.width,
                      dst_row = static_cast<std::size_t>(y) * c.width;
    for (int x = 0; x < c.width; ++x) {
      const std::size_t s = src_row + x, t = dst_row + x;
      const double d = depth[s];
      const unsigned char* px = &ids[3 * s];
      const std::int64_t surface = DecodeSurface(px);
      // Sky where nothing was drawn (and where a colour names nothing).
      f.instance[t] = kSkyId;
      f.material[t] = -1;
      f.depth_m[t] = 0.0f;
      if (d >= 1.0) continue;
      const double z = zn * zf / (zf - d * (zf - zn));
      if (surface >= 0 && surface < static_cast<std::int64_t>(surfaces.size())) {
        f.instance[t] = surfaces[surface].object;
        f.material[t] = surfaces[surface].material;
      } else if (IsColour(px, kAgentTruthRgb) && !gl_->agents.empty()) {
        // An agent: the one whose axis is nearest the pixel's point.
        const Eigen::Vector3d ray((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0);
        const Eigen::Vector3d p = row_pose[y] * (z * ray);
        double best = std::numeric_limits<double>::infinity();
        for (const Gl::DrawnAgent& a : gl_->agents) {
          const Eigen::Vector3d ab = a.top - a.bottom;
          const double u = std::clamp((p - a.bottom).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          const double dist = (p - (a.bottom + u * ab)).squaredNorm();
          if (dist < best) best = dist, f.instance[t] = a.id;
        }
        f.material[t] = kAgentMaterial;
      } else {
        continue;
      }
      f.depth_m[t] = static_cast<float>(z);
    }
  }
}

}  // namespace sylva::sim
