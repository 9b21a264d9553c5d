#include "sim/world/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/world/primitives.hpp"
#include "sim/world/tessellation.hpp"

namespace sylva::sim {
namespace {

constexpr unsigned kTerrainGeom = 0;
constexpr unsigned kPartsGeom = 1;

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3f ClosestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a,
                                  const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct QueryState {
  const TriangleMesh* terrain;
  const std::vector<Primitive>* parts;
  Eigen::Vector3d point;
  NearestSurface* result;
  unsigned geom = 0;
  unsigned prim = 0;
};

bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* s = static_cast<QueryState*>(args->userPtr);
  Eigen::Vector3d q;
  if (args->geomID == kTerrainGeom) {
    const TriangleMesh& m = *s->terrain;
    const std::uint32_t* idx = &m.indices[3 * args->primID];
    auto vtx = [&](std::uint32_t i) {
      return Eigen::Vector3f(m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]);
    };
    q = ClosestOnTriangle(s->point.cast<float>(), vtx(idx[0]), vtx(idx[1]), vtx(idx[2]))
            .cast<double>();
  } else {
    q = ClosestSurfacePoint((*s->parts)[args->primID], s->point);
  }
  const double d = (q - s->point).norm();
  if (d < args->query->radius) {
    args->query->radius = static_cast<float>(d);
    s->result->found = true;
    s->result->distance = d;
    s->result->point = q;
    s->geom = args->geomID;
    s->prim = args->primID;
    return true;
  }
  return false;
}

// Embree's callbacks for the parts (a user geometry: primitive i is global part i).
void PartBounds(const RTCBoundsFunctionArguments* args) {
  const auto& parts = *static_cast<const std::vector<Primitive>*>(args->geometryUserPtr);
  const Aabb b = Bounds(parts[args->primID]);
  RTCBounds* out = args->bounds_o;
  // Rounded outwards to float, so that the box still holds the solid.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  out->lower_x = std::nextafter(static_cast<float>(b.lower.x()), -kInf);
  out->lower_y = std::nextafter(static_cast<float>(b.lower.y()), -kInf);
  out->lower_z = std::nextafter(static_cast<float>(b.lower.z()), -kInf);
  out->upper_x = std::nextafter(static_cast<float>(b.upper.x()), kInf);
  out->upper_y = std::nextafter(static_cast<float>(b.upper.y()), kInf);
  out->upper_z = std::nextafter(static_cast<float>(b.upper.z()), kInf);
}

// The part's hit of lane i of a ray packet, if it is nearer than the lane's current one.
bool LaneHit(const Primitive& p, RTCRayN* ray, unsigned n, unsigned i, PrimitiveHit* hit) {
  const Eigen::Vector3d o(RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i),
                          RTCRayN_org_z(ray, n, i));
  const Eigen::Vector3d d(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i),
                          RTCRayN_dir_z(ray, n, i));
  return Intersect(p, o, d, RTCRayN_tnear(ray, n, i), RTCRayN_tfar(ray, n, i), hit);
}

// Writes a hit into lane i, if it is nearer than the lane's current one (float t).
void WriteHit(const RTCIntersectFunctionNArguments* args, unsigned i, float t,
              const Eigen::Vector3d& normal) {
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  if (!(t < RTCRayN_tfar(ray, n, i))) return;
  RTCRayN_tfar(ray, n, i) = t;
  RTCHitN_Ng_x(hit, n, i) = static_cast<float>(normal.x());
  RTCHitN_Ng_y(hit, n, i) = static_cast<float>(normal.y());
  RTCHitN_Ng_z(hit, n, i) = static_cast<float>(normal.z());
  RTCHitN_u(hit, n, i) = 0;
  RTCHitN_v(hit, n, i) = 0;
  RTCHitN_primID(hit, n, i) = args->primID;
  RTCHitN_geomID(hit, n, i) = args->geomID;
  RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
}

void PartIntersect(const RTCIntersectFunctionNArguments* args) {
  const Primitive& p =
      (*static_cast<const std::vector<Primitive>*>(args->geometryUserPtr))[args->primID];
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  const unsigned n = args->N;
  if (p.shape != scenes::Shape::kCapsule && n >= 4 && n <= 16) {
    // Nine in ten lane tests are of ellipsoids (the crowns' leaf clusters, two in three) and
    // cylinders (trunks): a packet at once (Embree splits CastBatch's 16-ray packets to its own
    // width: 8 with AVX2).
    const RayPacket lanes{static_cast<int>(n),       args->valid,
                          &RTCRayN_org_x(ray, n, 0), &RTCRayN_org_y(ray, n, 0),
                          &RTCRayN_org_z(ray, n, 0), &RTCRayN_dir_x(ray, n, 0),
                          &RTCRayN_dir_y(ray, n, 0), &RTCRayN_dir_z(ray, n, 0),
                          &RTCRayN_tnear(ray, n, 0), &RTCRayN_tfar(ray, n, 0)};
    int hit[16];
    float t[16];
    if (p.shape == scenes::Shape::kEllipsoid) {
      IntersectEllipsoidPacket(p, lanes, hit, t);
    } else {
      IntersectCylinderPacket(p, lanes, hit, t);
    }
    for (unsigned i = 0; i < n; ++i) {
      if (!hit[i]) continue;
      const Eigen::Vector3d o(lanes.org_x[i], lanes.org_y[i], lanes.org_z[i]);
      const Eigen::Vector3d d(lanes.dir_x[i], lanes.dir_y[i], lanes.dir_z[i]);
      WriteHit(args, i, t[i], SurfaceNormal(p, o + static_cast<double>(t[i]) * d));
    }
    return;
  }
  for (unsigned i = 0; i < n; ++i) {
    PrimitiveHit h;
    if (args->valid[i] && LaneHit(p, ray, n, i, &h))
      WriteHit(args, i, static_cast<float>(h.t), h.normal);
  }
}

void PartOccluded(const RTCOccludedFunctionNArguments* args) {
  const Primitive& p =
      (*static_cast<const std::vector<Primitive>*>(args->geometryUserPtr))[args->primID];
  RTCRayN* ray = args->ray;
  for (unsigned i = 0; i < args->N; ++i) {
    PrimitiveHit h;
    if (args->valid[i] && LaneHit(p, ray, args->N, i, &h)) {
      RTCRayN_tfar(ray, args->N, i) = -std::numeric_limits<float>::infinity();
    }
  }
}

void InitRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
             RTCRay* r) {
  r->org_x = static_cast<float>(o.x());
  r->org_y = static_cast<float>(o.y());
  r->org_z = static_cast<float>(o.z());
  r->dir_x = static_cast<float>(d.x());
  r->dir_y = static_cast<float>(d.y());
  r->dir_z = static_cast<float>(d.z());
  r->tnear = static_cast<float>(t_min);
  r->tfar = t_max >= std::numeric_limits<float>::max() ? std::numeric_limits<float>::infinity()
                                                       : static_cast<float>(t_max);
  r->time = 0;
  r->mask = 0xFFFFFFFF;
  r->id = 0;
  r->flags = 0;
}

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  TriangleMesh terrain;
  std::vector<Primitive> parts;  // global part index -> its exact shape
  int packet_width = 4;          // of CastBatch's packets: the widest Embree runs natively here
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void AttachTerrain() {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               terrain.vertices.data(), 0, 3 * sizeof(float),
                               terrain.num_vertices());
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               terrain.indices.data(), 0, 3 * sizeof(std::uint32_t),
                               terrain.num_triangles());
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene, g, kTerrainGeom);
    rtcReleaseGeometry(g);
  }
  void AttachParts() {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(parts.size()));
    rtcSetGeometryUserData(g, &parts);
    rtcSetGeometryBoundsFunction(g, PartBounds, &parts);
    rtcSetGeometryIntersectFunction(g, PartIntersect);
    rtcSetGeometryOccludedFunction(g, PartOccluded);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene, g, kPartsGeom);
    rtcReleaseGeometry(g);
  }
  RayHit ToHit(const RTCRayHit& rh, const std::vector<std::uint32_t>& part_object) const {
    RayHit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.hit = true;
    h.distance = rh.ray.tfar;
    Eigen::Vector3d n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    const Eigen::Vector3d dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
    n.normalize();
    if (n.dot(dir) > 0) n = -n;
    h.normal = n;
    if (rh.hit.geomID == kPartsGeom) {
      h.part = static_cast<std::int32_t>(rh.hit.primID);
      h.object_id = part_object[h.part];
    }
    return h;
  }
};

RayCaster::RayCaster(const scenes::Forest& forest) : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& o : forest.objects) {
    part_object_.insert(part_object_.end(), o.parts.size(), o.id);
    for (const auto& p : o.parts) impl_->parts.push_back(MakePrimitive(p));
  }
  impl_->terrain = TessellateTerrain(forest.terrain);
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error("Embree: cannot create a device");
  if (rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) {
    impl_->packet_width = 16;
  } else if (rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) {
    impl_->packet_width = 8;
  }
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  // Robust traversal: no ray slips through a shared edge of the terrain's triangles.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  impl_->AttachTerrain();
  impl_->AttachParts();
  rtcCommitScene(impl_->scene);
  stats_.terrain_triangles = impl_->terrain.num_triangles();
  stats_.primitives = impl_->parts.size();
  stats_.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RayCaster::~RayCaster() = default;

RayHit RayCaster::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                       double t_min, double t_max) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  InitRay(origin, direction, t_min, t_max, &rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return impl_->ToHit(rh, part_object_);
}

bool RayCaster::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double t_max) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  InitRay(origin, direction, 0.0, t_max, &ray);
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf when occluded
}

namespace {

void IntersectPacket(const int* valid, RTCScene scene, RTCIntersectContext* ctx,
                     RTCRayHit4* packet) {
  rtcIntersect4(valid, scene, ctx, packet);
}
void IntersectPacket(const int* valid, RTCScene scene, RTCIntersectContext* ctx,
                     RTCRayHit8* packet) {
  rtcIntersect8(valid, scene, ctx, packet);
}
void IntersectPacket(const int* valid, RTCScene scene, RTCIntersectContext* ctx,
                     RTCRayHit16* packet) {
  rtcIntersect16(valid, scene, ctx, packet);
}

// CastBatch in packets of kWidth rays; to_hit turns a lane's RTCRayHit into a RayHit.
template <typename Packet, int kWidth, typename ToHit>
void CastPackets(RTCScene scene, const std::vector<Eigen::Vector3d>& origins,
                 const std::vector<Eigen::Vector3d>& directions, double t_max,
                 RTCIntersectContext* ctx, const ToHit& to_hit, std::vector<RayHit>* hits) {
  const std::size_t n = origins.size();
  for (std::size_t base = 0; base < n; base += kWidth) {
    alignas(64) Packet packet;
    alignas(64) int valid[kWidth];
    for (int k = 0; k < kWidth; ++k) {
      const std::size_t i = base + k;
      valid[k] = i < n ? -1 : 0;
      const Eigen::Vector3d o = i < n ? origins[i] : Eigen::Vector3d::Zero();
      const Eigen::Vector3d d = i < n ? directions[i] : Eigen::Vector3d::UnitZ();
      packet.ray.org_x[k] = static_cast<float>(o.x());
      packet.ray.org_y[k] = static_cast<float>(o.y());
      packet.ray.org_z[k] = static_cast<float>(o.z());
      packet.ray.dir_x[k] = static_cast<float>(d.x());
      packet.ray.dir_y[k] = static_cast<float>(d.y());
      packet.ray.dir_z[k] = static_cast<float>(d.z());
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = static_cast<float>(std::min(t_max, 1e30));
      packet.ray.time[k] = 0;
      packet.ray.mask[k] = 0xFFFFFFFF;
      packet.ray.id[k] = k;
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    IntersectPacket(valid, scene, ctx, &packet);
    for (int k = 0; k < kWidth && base + k < n; ++k) {
      RTCRayHit one;
      one.ray.dir_x = packet.ray.dir_x[k];
      one.ray.dir_y = packet.ray.dir_y[k];
      one.ray.dir_z = packet.ray.dir_z[k];
      one.ray.tfar = packet.ray.tfar[k];
      one.hit.geomID = packet.hit.geomID[k];
      one.hit.primID = packet.hit.primID[k];
      one.hit.Ng_x = packet.hit.Ng_x[k];
      one.hit.Ng_y = packet.hit.Ng_y[k];
      one.hit.Ng_z = packet.hit.Ng_z[k];
      (*hits)[base + k] = to_hit(one);
    }
  }
}

}  // namespace

void RayCaster::CastBatch(const std::vector<Eigen::Vector3d>& origins,
                          const std::vector<Eigen::Vector3d>& directions, double t_max,
                          std::vector<RayHit>* hits, bool coherent) const {
  hits->resize(origins.size());
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags =
      coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  const auto to_hit = [this](const RTCRayHit& one) { return impl_->ToHit(one, part_object_); };
  switch (impl_->packet_width) {
    case 16:
      return CastPackets<RTCRayHit16, 16>(impl_->scene, origins, directions, t_max, &ctx, to_hit,
                                          hits);
    case 8:
      return CastPackets<RTCRayHit8, 8>(impl_->scene, origins, directions, t_max, &ctx, to_hit,
                                        hits);
    default:
      return CastPackets<RTCRayHit4, 4>(impl_->scene, origins, directions, t_max, &ctx, to_hit,
                                        hits);
  }
}

NearestSurface RayCaster::Nearest(const Eigen::Vector3d& point, double radius) const {
  NearestSurface result;
  QueryState state{&impl_->terrain, &impl_->parts, point, &result};
  RTCPointQuery query;
  query.x = static_cast<float>(point.x());
  query.y = static_cast<float>(point.y());
  query.z = static_cast<float>(point.z());
  query.time = 0;
  query.radius = static_cast<float>(radius);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(impl_->scene, &query, &ctx, PointQueryCallback, &state);
  if (result.found && state.geom == kPartsGeom) {
    result.object_id = part_object_[state.prim];
  }
  return result;
}

}  // namespace sylva::sim
