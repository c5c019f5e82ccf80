// camera/: cameras (§4), their ray differentials (§6) and projection of points.
#include <pybind11/stl.h>

#include <numbers>

#include "bindings.hpp"
#include "camera.hpp"
#include "dgtex/camera/camera.hpp"
#include "dgtex/camera/wavefront.hpp"

namespace dgtex::python {

PyCamera::PyCamera(const Camera<double>& c) : camera(c) {
  if (!c.valid()) throw py::value_error("camera: the screen-from-world matrix is singular");
  camera32.screen_from_world = c.screen_from_world.cast<float>();
  camera32.world_from_screen = c.world_from_screen.cast<float>();
  camera32.width = c.width, camera32.height = c.height;
  camera32.status = camera32.screen_from_world.allFinite() && camera32.world_from_screen.allFinite()
                        ? Status::ok
                        : Status::singular;
}

namespace {

Mat4<double> mat4(py::handle obj, const char* name) {
  const Array<double> a = input<double>(obj, name, {4}, 4);
  Mat4<double> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      m(r, c) = a.at(r, c);
  if (!m.allFinite()) throw py::value_error(std::string(name) + ": not finite");
  return m;
}

py::array to_array(const Mat4<double>& m) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      a.mutable_at(r, c) = m(r, c);
  return a;
}

int image_size(int n, const char* name) {
  if (n <= 0 || n > 1 << 20)
    throw py::value_error(std::string(name) + ": expected 1 … 1048576 pixels, got " +
                          std::to_string(n));
  return n;
}

void check_depths(double near, double far) {
  if (!(near > 0) || !(far > near) || !std::isfinite(far))
    throw py::value_error("near, far: expected 0 < near < far < inf");
}

template <class S>
Rays ray_differentials(const PyCamera& cam, py::handle ij) {
  const Camera<S>& camera = cam.in<S>();
  return map_rows<RayDifferentials, S, Vec2<S>>(
      ij, "ij", [&](const Vec2<S>& p) { return camera_ray_differentials(camera, p); });
}

template <class S>
ScreenPoints project_points(const PyCamera& cam, py::handle x) {
  const Camera<S>& camera = cam.in<S>();
  return map_rows<ScreenPoint, S, Vec3<S>>(x, "points",
                                           [&](const Vec3<S>& p) { return project(camera, p); });
}

}  // namespace

void bind_camera(py::module_& m) {
  BatchClass<RayDifferentials> rays(m, "RayDifferentials",
                                    "N rays and their screen derivatives (§6): origin o, unit "
                                    "direction d, X = ∂o/∂(i,j) and Dd = ∂d/∂(i,j)");
  rays.field(
          "origin", [](const auto& r) -> const auto& { return r.origin; }, "(N, 3)")
      .field(
          "direction", [](const auto& r) -> const auto& { return r.direction; }, "(N, 3) unit")
      .field(
          "dorigin_dij", [](const auto& r) -> const auto& { return r.dorigin_dij; },
          "(N, 2, 3) X: rows ∂o/∂i, ∂o/∂j")
      .field(
          "ddirection_dij", [](const auto& r) -> const auto& { return r.ddirection_dij; },
          "(N, 2, 3) Dd: rows ∂d/∂i, ∂d/∂j")
      .status([](const auto& r) { return r.status; });
  rays.done().def(
      py::init(
          [](py::handle origin, py::handle direction, py::handle dorigin, py::handle ddirection) {
            const auto build = [&]<class S>(S) {
              const py::ssize_t n = checked(origin, "origin", {3}).shape(0);
              const Array<S> o = input<S>(origin, "origin", {3}),
                             d = input<S>(direction, "direction", {3}, n);
              const Array<S> x = input<S>(dorigin, "dorigin_dij", {2, 3}, n);
              const Array<S> dd = input<S>(ddirection, "ddirection_dij", {2, 3}, n);
              Rays out = Rays::make<S>(std::size_t(n));
              auto& r = out.get<S>();
              for (py::ssize_t k = 0; k < n; ++k) {
                RayDifferentials<S>& ray = r[std::size_t(k)];
                for (int c = 0; c < 3; ++c) {
                  ray.origin(c) = o.at(k, c), ray.direction(c) = d.at(k, c);
                  for (int row = 0; row < 2; ++row) {
                    ray.dorigin_dij(row, c) = x.at(k, row, c);
                    ray.ddirection_dij(row, c) = dd.at(k, row, c);
                  }
                }
                const S len = ray.direction.norm();
                ray.status = ray.origin.allFinite() && ray.direction.allFinite() &&
                                     ray.dorigin_dij.allFinite() && ray.ddirection_dij.allFinite()
                                 ? (len > S(0) ? Status::ok : Status::non_finite_input)
                                 : Status::non_finite_input;
                if (ray.status == Status::ok)
                  ray.direction /= len;  // the stages take unit directions
                else
                  ray = failed<RayDifferentials<S>>(Status::non_finite_input);
              }
              return out;
            };
            return is_float32(origin) ? build(0.0f) : build(0.0);
          }),
      py::arg("origin"), py::arg("direction"), py::arg("dorigin_dij"), py::arg("ddirection_dij"),
      "Rays from your own arrays: origin, direction (N, 3; directions are normalised), "
      "dorigin_dij, ddirection_dij (N, 2, 3). A row with anything not finite, or a zero "
      "direction, is invalid (non-finite input).");

  BatchClass<ScreenPoint>(m, "ScreenPoints", "Projected points: screen (i, j), depth k, w")
      .field(
          "ij", [](const auto& r) -> const auto& { return r.ij; }, "(N, 2) pixel coordinates")
      .field(
          "k", [](const auto& r) -> const auto& { return r.k; }, "(N,) depth, 0 at near")
      .field(
          "w", [](const auto& r) -> const auto& { return r.w; }, "(N,) > 0 in front of the eye")
      .status([](const auto& r) { return r.status; })
      .done();

  py::class_<PyCamera>(m, "Camera",
                       "q = p·A, A = M·V·C·S (§4, row vectors): pixel (i, j) has its centre at "
                       "(i + ½, j + ½); j runs down the image")
      .def(py::init([](py::handle a, int width, int height) {
             return PyCamera(make_camera<double>(mat4(a, "screen_from_world"),
                                                 image_size(width, "width"),
                                                 image_size(height, "height")));
           }),
           py::arg("screen_from_world"), py::arg("width"), py::arg("height"),
           "A camera from any 4×4 A = M·V·C·S (row-vector convention)")
      .def_static(
          "look_at",
          [](py::handle eye, py::handle target, py::handle up, double fov_y_deg, int width,
             int height, double near, double far) {
            if (!(fov_y_deg > 0 && fov_y_deg < 180))
              throw py::value_error("fov_y_deg: expected 0 < fov < 180 degrees");
            check_depths(near, far);
            const auto c = look_at_perspective<double>(
                vec3(eye, "eye"), vec3(target, "target"), vec3(up, "up"),
                fov_y_deg * std::numbers::pi / 180, image_size(width, "width"),
                image_size(height, "height"), near, far);
            if (!c) throw py::value_error("look_at: eye equals target, or up is along the view");
            return PyCamera(*c);
          },
          py::arg("eye"), py::arg("target"), py::arg("up"), py::arg("fov_y_deg"), py::arg("width"),
          py::arg("height"), py::arg("near") = 0.01, py::arg("far") = 1e4,
          "A pinhole camera: what a scene file's perspective camera builds")
      .def_static(
          "orthographic",
          [](py::handle eye, py::handle target, py::handle up, double view_height, int width,
             int height, double near, double far) {
            if (!(view_height > 0) || !std::isfinite(view_height))
              throw py::value_error("view_height: expected a positive number");
            check_depths(near, far);
            const auto c = look_at_orthographic<double>(
                vec3(eye, "eye"), vec3(target, "target"), vec3(up, "up"), view_height,
                image_size(width, "width"), image_size(height, "height"), near, far);
            if (!c)
              throw py::value_error("orthographic: eye equals target, or up is along the view");
            return PyCamera(*c);
          },
          py::arg("eye"), py::arg("target"), py::arg("up"), py::arg("view_height"),
          py::arg("width"), py::arg("height"), py::arg("near") = 0.01, py::arg("far") = 1e4,
          "A parallel camera whose image is view_height world units tall")
      .def_property_readonly("width", [](const PyCamera& c) { return c.camera.width; })
      .def_property_readonly("height", [](const PyCamera& c) { return c.camera.height; })
      .def_property_readonly(
          "screen_from_world",
          [](const PyCamera& c) { return to_array(c.camera.screen_from_world); }, "A (4, 4)")
      .def_property_readonly(
          "world_from_screen",
          [](const PyCamera& c) { return to_array(c.camera.world_from_screen); }, "B = A⁻¹ (4, 4)")
      .def(
          "ray_differentials",
          [](const PyCamera& c, py::handle ij) {
            return is_float32(ij) ? ray_differentials<float>(c, ij)
                                  : ray_differentials<double>(c, ij);
          },
          py::arg("ij"),
          "The ray through every screen point ij (N, 2) and its differentials (§6); pixel "
          "centres are (i + 0.5, j + 0.5)")
      .def(
          "project",
          [](const PyCamera& c, py::handle x) {
            return is_float32(x) ? project_points<float>(c, x) : project_points<double>(c, x);
          },
          py::arg("points"), "Screen position, depth and w of world points (N, 3)");
}

}  // namespace dgtex::python
