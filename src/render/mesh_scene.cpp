#include "mesh_scene.hpp"

#include <algorithm>
#include <limits>

namespace dgtex::render::detail {

namespace {

RTCRay embree_ray(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                  double t_max) {
  RTCRay ray{};
  ray.org_x = float(origin(0)), ray.org_y = float(origin(1)), ray.org_z = float(origin(2));
  ray.dir_x = float(direction(0)), ray.dir_y = float(direction(1)), ray.dir_z = float(direction(2));
  ray.tnear = float(t_min);
  ray.tfar = float(std::min(t_max, double(std::numeric_limits<float>::max())));
  ray.mask = ~0u;
  return ray;
}

}  // namespace

void MeshData::prepare() {
  frames.clear();
  frames.reserve(tri.size());
  for (const auto& t : tri) {
    const std::array<Vec3<double>, 3> q = {p[t[0]], p[t[1]], p[t[2]]};
    std::array<Vec3<double>, 3> nn;
    if (n.empty()) {
      const Vec3<double> c = (q[1] - q[0]).cross(q[2] - q[0]);
      nn.fill(c.norm() > 0 ? Vec3<double>(c.normalized()) : Vec3<double>(0, 0, 1));
    } else {
      nn = {n[t[0]], n[t[1]], n[t[2]]};
    }
    const std::array<Vec2<double>, 3> w =
        uv.empty() ? std::array<Vec2<double>, 3>{} : std::array{uv[t[0]], uv[t[1]], uv[t[2]]};
    frames.push_back(triangle_frame(q, nn, uv.empty() ? nullptr : &w));
  }
}

TriangleHit MeshData::hit(int face, double b1, double b2, Mat23<double>& shading_tangents,
                          double& sign) const {
  const auto& t = tri[std::size_t(face)];
  const TriangleFrame& f = frames[std::size_t(face)];
  const std::array<Vec3<double>, 3> q = {p[t[0]], p[t[1]], p[t[2]]};
  const std::array<Vec3<double>, 3> nn =
      n.empty() ? std::array<Vec3<double>, 3>{f.normal, f.normal, f.normal}
                : std::array{n[t[0]], n[t[1]], n[t[2]]};
  const std::array<Vec2<double>, 3> w =
      uv.empty() ? std::array<Vec2<double>, 3>{} : std::array{uv[t[0]], uv[t[1]], uv[t[2]]};
  shading_tangents.setZero();
  sign = 0;
  if (!corner_tangents.empty()) {
    // MikkTSpace's pixel-shader rule: interpolate the tangent and the sign-carrying bitangent
    // w · n × t (a triangle's corners share w unless it straddles a UV mirror).
    const double b[3] = {1 - b1 - b2, b1, b2};
    double w_sum = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec4<double>& c = corner_tangents[3 * std::size_t(face) + k];
      const Vec3<double> tangent = c.head<3>();
      shading_tangents.row(0) += b[k] * tangent;
      shading_tangents.row(1) += b[k] * c(3) * nn[k].cross(tangent);
      w_sum += b[k] * c(3);
    }
    sign = w_sum < 0 ? -1 : 1;
  }
  return triangle_hit(f, q, nn, uv.empty() ? nullptr : &w, b1, b2);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

std::string EmbreeScene::build(const std::vector<MeshData>& meshes) {
  device_ = rtcNewDevice(nullptr);
  if (!device_)
    return "embree: cannot create a device (error " +
           std::to_string(int(rtcGetDeviceError(nullptr))) + ")";
  scene_ = rtcNewScene(device_);
  for (const MeshData& m : meshes) {
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.p.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.tri.size()));
    if (!vb || !ib) {
      rtcReleaseGeometry(g);
      return "embree: cannot allocate geometry buffers";
    }
    for (std::size_t v = 0; v < m.p.size(); ++v)
      for (int c = 0; c < 3; ++c)
        vb[3 * v + std::size_t(c)] = float(m.p[v](c));
    for (std::size_t f = 0; f < m.tri.size(); ++f)
      for (int c = 0; c < 3; ++c)
        ib[3 * f + std::size_t(c)] = unsigned(m.tri[f][std::size_t(c)]);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene_, g);  // ids 0, 1, … in order: the index into meshes
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(scene_);
  if (const RTCError e = rtcGetDeviceError(device_); e != RTC_ERROR_NONE)
    return "embree: error " + std::to_string(int(e)) + " while building the BVH";
  return {};
}

bool EmbreeScene::intersect(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                            double t_max, MeshRayHit& hit) const {
  if (!scene_) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray = embree_ray(origin, direction, t_min, t_max);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.mesh = int(rh.hit.geomID), hit.face = int(rh.hit.primID);
  hit.b1 = rh.hit.u, hit.b2 = rh.hit.v, hit.t = rh.ray.tfar;
  return true;
}

bool EmbreeScene::occluded(const Vec3<double>& origin, const Vec3<double>& direction, double t_min,
                           double t_max) const {
  if (!scene_) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray = embree_ray(origin, direction, t_min, t_max);
  rtcOccluded1(scene_, &context, &ray);
  return ray.tfar < 0;
}

}  // namespace dgtex::render::detail
