#include "arrays.hpp"

#include <atomic>

namespace dgtex::python {

namespace {
std::atomic<std::size_t> converted{0};

std::string shape_text(std::initializer_list<py::ssize_t> tail, py::ssize_t n) {
  std::string s = "(" + (n < 0 ? std::string("N") : std::to_string(n));
  for (py::ssize_t d : tail)
    s += ", " + std::to_string(d);
  return s + (tail.size() == 0 ? ",)" : ")");
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d)
    s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}
}  // namespace

std::size_t conversions() {
  return converted.load();
}
void count_conversion() {
  ++converted;
}

bool is_float32(py::handle obj) {
  return py::isinstance<py::array>(obj) &&
         py::reinterpret_borrow<py::array>(obj).dtype().is(py::dtype::of<float>());
}

py::array checked(py::handle obj, const char* name, std::initializer_list<py::ssize_t> tail,
                  py::ssize_t n) {
  const std::string expected = shape_text(tail, n);
  if (obj.is_none())
    throw py::value_error(std::string(name) + ": expected an array of shape " + expected +
                          ", got None");
  py::array a = py::array::ensure(obj);
  if (!a)
    throw py::value_error(std::string(name) + ": expected an array of shape " + expected +
                          ", got " + std::string(py::str(py::type::of(obj).attr("__name__"))));
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw py::value_error(std::string(name) + ": expected real numbers, got dtype " +
                          std::string(py::str(a.dtype())));
  bool ok = a.ndim() == py::ssize_t(1 + tail.size()) && (n < 0 || a.shape(0) == n);
  py::ssize_t axis = 1;
  for (py::ssize_t d : tail)
    ok = ok && a.shape(axis++) == d;
  if (!ok)
    throw py::value_error(std::string(name) + ": expected shape " + expected + ", got " +
                          shape_text(a));
  return a;
}

double in_range(double x, KnobRange r, const char* name) {
  if (r.contains(x)) return x;
  auto text = [](double v) {
    std::string t = std::to_string(v);  // trailing zeros off: "0.250000" → "0.25"
    t.erase(t.find_last_not_of('0') + 1);
    if (t.back() == '.') t.pop_back();
    return t;
  };
  throw py::value_error(std::string(name) + ": expected " + (r.open_below ? "above " : "") +
                        text(r.lo) + " … " + text(r.hi) + ", got " + text(x));
}

py::array image_view(const std::shared_ptr<const Image>& image, int first, int count) {
  if (image->empty()) return py::array_t<float>(std::vector<py::ssize_t>{0, 0, count});
  const auto s = py::ssize_t(sizeof(float));
  py::array a(py::dtype::of<float>(), std::vector<py::ssize_t>{image->height, image->width, count},
              std::vector<py::ssize_t>{image->width * image->channels * s, image->channels * s, s},
              image->texels.data() + first, detail::keep_alive(image));
  detail::make_read_only(a);
  return a;
}

namespace detail {
py::capsule keep_alive(std::shared_ptr<const void> owner) {
  return py::capsule(new std::shared_ptr<const void>(std::move(owner)),
                     [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
}

void make_read_only(py::array& a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}
}  // namespace detail

}  // namespace dgtex::python
