// numpy ↔ the library's value types, for every binding: checked inputs, and results that are
// views into the library's own records.
//
// Inputs: an (N, k…) array of float32 runs the float instantiation, anything else the double
// one (docs/python.md); an array already C-contiguous, aligned and of that dtype is read in
// place (zero copy), anything else is converted once, and conversions() counts it. Shape and
// dtype errors are ValueError naming the argument and the expected shape.
//
// Results: a batched stage writes its records (Neighborhood<S>, RayDifferentials<S>, …) into a
// std::vector that a Batch owns; each field is a read-only numpy view into that vector (strided
// by the record's size), so nothing is copied on the way out either, and a later stage that takes
// the batch (dgtex.reflect(rays, hits)) reads the records themselves. Status is the one field
// that is copied: into uint8 codes, with a `valid` bool array beside it.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "dgtex/math/conventions.hpp"
#include "dgtex/math/enum_names.hpp"
#include "dgtex/math/status.hpp"
#include "dgtex/texture/filter_options.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::python {

namespace py = pybind11;

/// Input arrays converted (another dtype, layout or alignment) since the module was loaded: the
/// test hook for "no copies of contiguous native-dtype input".
std::size_t conversions();
void count_conversion();

/// Whether `obj` is a float32 array: the float path. Everything else takes the double path.
bool is_float32(py::handle obj);

template <class S>
using Array = py::array_t<S, py::array::c_style | py::array::forcecast |
                                 py::detail::npy_api::NPY_ARRAY_ALIGNED_>;

/// Checks that `obj` is a real numeric array of shape (n, tail…) (n < 0: any N), else
/// ValueError("name: expected shape (N, 3), got (4, 2)"). Returns it as an array.
py::array checked(py::handle obj, const char* name, std::initializer_list<py::ssize_t> tail,
                  py::ssize_t n = -1);

/// `obj` checked, then as C-contiguous S (converted once if need be, and counted).
template <class S>
Array<S> input(py::handle obj, const char* name, std::initializer_list<py::ssize_t> tail,
               py::ssize_t n = -1) {
  py::array a = checked(obj, name, tail, n);
  Array<S> c = Array<S>::ensure(a);
  if (!c) throw py::error_already_set();
  if (c.ptr() != obj.ptr()) count_conversion();  // not the caller's own array
  return c;
}

/// The rows of a C-contiguous (N, k…) array as the library's fixed-size Eigen type T (Vec3<S>,
/// Mat2<S>, …): in place when the data are aligned as T needs, else copied into `storage`
/// (and counted). The array must hold exactly N · sizeof(T) bytes.
template <class T, class S>
std::span<const T> rows(const Array<S>& a, std::vector<T>& storage) {
  static_assert(sizeof(T) % sizeof(S) == 0);
  const std::size_t n = a.ndim() == 0 ? 0 : std::size_t(a.shape(0));
  const auto address = reinterpret_cast<std::uintptr_t>(a.data());
  if (address % alignof(T) == 0) return {reinterpret_cast<const T*>(a.data()), n};
  count_conversion();
  storage.resize(n);
  std::memcpy(static_cast<void*>(storage.data()), a.data(), n * sizeof(T));
  return storage;
}

/// The value a name table spells `name`, else ValueError("what: expected one of a, b, …, got
/// 'name'"): the library's own tables (kFilterNames, kWrapNames, …), so the Python names are the
/// CLI's.
template <class E, std::size_t N>
E parse_choice(const std::array<NamedValue<E>, N>& table, const std::string& name,
               const char* what) {
  if (const auto v = parse_name(table, name)) return *v;
  std::string names;
  for (const std::string& n : all_names(table))
    names += (names.empty() ? "" : ", ") + n;
  throw py::value_error(std::string(what) + ": expected one of " + names + ", got '" + name + "'");
}

/// x itself when it lies in the documented range r (NaN never does), else
/// ValueError("name: expected lo … hi, got x").
double in_range(double x, KnobRange r, const char* name);

/// Channels [first, first + count) of an image as a read-only (H, W, count) float32 view that
/// keeps the image alive.
py::array image_view(const std::shared_ptr<const Image>& image, int first, int count);

/// A batch of one record type in one precision, owned jointly by every view made of it.
template <template <class> class Rec>
struct Batch {
  template <class S>
  using Records = std::vector<Rec<S>>;
  std::variant<std::shared_ptr<Records<float>>, std::shared_ptr<Records<double>>> records;

  template <class S>
  static Batch make(std::size_t n) {
    return Batch{std::make_shared<Records<S>>(n)};
  }
  template <class S>
  Records<S>& get() {
    return *std::get<std::shared_ptr<Records<S>>>(records);
  }
  template <class S>
  const Records<S>& get() const {
    return *std::get<std::shared_ptr<Records<S>>>(records);
  }
  std::size_t size() const {
    return std::visit([](const auto& p) { return p->size(); }, records);
  }
  bool float32() const { return records.index() == 0; }
};

namespace detail {

/// Shape and element strides of a field after the leading N: scalars (), Eigen row or column
/// vectors (k), matrices (R, C) in Eigen's storage order.
template <class T>
struct FieldLayout {
  using Scalar = T;
  static std::vector<py::ssize_t> shape() { return {}; }
  static std::vector<py::ssize_t> strides() { return {}; }
};
template <class S, int R, int C, int O, int MR, int MC>
struct FieldLayout<Eigen::Matrix<S, R, C, O, MR, MC>> {
  using Scalar = S;
  static constexpr bool vector = R == 1 || C == 1;
  static std::vector<py::ssize_t> shape() {
    if (vector) return {R * C};
    return {R, C};
  }
  static std::vector<py::ssize_t> strides() {
    const auto s = py::ssize_t(sizeof(S));
    if (vector) return {s};
    if (O & Eigen::RowMajor) return {C * s, s};
    return {s, R * s};
  }
};
template <class S, int R, int C, int O, int MR, int MC>
struct FieldLayout<Eigen::Array<S, R, C, O, MR, MC>>
    : FieldLayout<Eigen::Matrix<S, R, C, O, MR, MC>> {};

/// The capsule that keeps a batch's records alive for as long as any view of them.
py::capsule keep_alive(std::shared_ptr<const void> owner);

void make_read_only(py::array& a);

}  // namespace detail

/// A read-only view of one field of every record: `get(record)` returns a reference to the field
/// (any Eigen fixed-size matrix or arithmetic scalar). Shape (N, field shape…).
template <class Rec, class Get>
py::array field_view(const std::shared_ptr<std::vector<Rec>>& owner, Get get) {
  using Field = std::remove_cvref_t<decltype(get(std::declval<const Rec&>()))>;
  using L = detail::FieldLayout<Field>;
  using Scalar = typename L::Scalar;
  std::vector<py::ssize_t> shape{py::ssize_t(owner->size())};
  std::vector<py::ssize_t> strides{py::ssize_t(sizeof(Rec))};
  for (py::ssize_t d : L::shape())
    shape.push_back(d);
  for (py::ssize_t s : L::strides())
    strides.push_back(s);
  if (owner->empty()) return py::array(py::dtype::of<Scalar>(), shape);
  const void* first = &get((*owner)[0]);
  py::array a(py::dtype::of<Scalar>(), shape, strides, first, detail::keep_alive(owner));
  detail::make_read_only(a);
  return a;
}

/// Rows (N, R, C) of a field that is an array of K Eigen row vectors (the Hessian's three
/// rows): shape (N, K, C).
template <class Rec, class Get>
py::array rows_view(const std::shared_ptr<std::vector<Rec>>& owner, Get get) {
  using RowsT = std::remove_cvref_t<decltype(get(std::declval<const Rec&>()))>;
  using Row = std::remove_cvref_t<decltype(std::declval<RowsT>()[0])>;
  using Scalar = typename Row::Scalar;
  constexpr py::ssize_t k = std::extent_v<RowsT>, c = Row::ColsAtCompileTime;
  const auto s = py::ssize_t(sizeof(Scalar));
  std::vector<py::ssize_t> shape{py::ssize_t(owner->size()), k, c};
  if (owner->empty()) return py::array(py::dtype::of<Scalar>(), shape);
  py::array a(py::dtype::of<Scalar>(), shape,
              std::vector<py::ssize_t>{py::ssize_t(sizeof(Rec)), py::ssize_t(sizeof(Row)), s},
              &get((*owner)[0])[0](0), detail::keep_alive(owner));
  detail::make_read_only(a);
  return a;
}

/// The status of every record as uint8 codes (dgtex.Status) and whether each is valid.
template <class Rec, class Get>
py::array status_codes(const std::vector<Rec>& records, Get get) {
  py::array_t<std::uint8_t> out(py::ssize_t(records.size()));
  auto* o = out.mutable_data();
  for (std::size_t k = 0; k < records.size(); ++k)
    o[k] = std::uint8_t(get(records[k]));
  return out;
}
template <class Rec, class Get>
py::array valid_flags(const std::vector<Rec>& records, Get get) {
  py::array_t<bool> out(py::ssize_t(records.size()));
  auto* o = out.mutable_data();
  for (std::size_t k = 0; k < records.size(); ++k)
    o[k] = get(records[k]) == Status::ok;
  return out;
}

/// Every row of `obj`, an (N, k) array read as the row type In (Vec2<S>, Vec3<S>), through the
/// one-element stage `f` into a new batch of Rec<S>, with the GIL released: the shape of every
/// per-element binding (camera rays, projections).
template <template <class> class Rec, class S, class In, class F>
Batch<Rec> map_rows(py::handle obj, const char* name, F&& f) {
  const Array<S> a = input<S>(obj, name, {In::ColsAtCompileTime});
  std::vector<In> storage;
  const std::span<const In> in = rows<In>(a, storage);
  Batch<Rec> out = Batch<Rec>::template make<S>(in.size());
  auto& o = out.template get<S>();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < in.size(); ++k)
      o[k] = f(in[k]);
  }
  return out;
}

/// The same into an (N, m) array of S when the stage returns a row vector Out (Vec3<S>, …).
template <class S, class In, class Out, class F>
py::array map_rows_to_array(py::handle obj, const char* name, F&& f) {
  const Array<S> a = input<S>(obj, name, {In::ColsAtCompileTime});
  std::vector<In> storage;
  const std::span<const In> in = rows<In>(a, storage);
  py::array_t<S> out(std::vector<py::ssize_t>{py::ssize_t(in.size()), Out::ColsAtCompileTime});
  S* o = out.mutable_data();
  {
    py::gil_scoped_release unlocked;
    for (std::size_t k = 0; k < in.size(); ++k)
      Eigen::Map<Out>(o + k * Out::ColsAtCompileTime) = f(in[k]);
  }
  return out;
}

/// Binds a Batch<Rec> as a Python class: __len__, dtype, as_dict(), and one read-only
/// property per field added by the helpers below; `fields` lists them for as_dict().
template <template <class> class Rec>
class BatchClass {
 public:
  using B = Batch<Rec>;
  BatchClass(py::module_& m, const char* name, const char* doc) : cls_(m, name, doc) {
    cls_.def("__len__", &B::size);
    cls_.def_property_readonly(
        "dtype",
        [](const B& b) { return b.float32() ? py::dtype::of<float>() : py::dtype::of<double>(); },
        "float32 or float64: the precision the stage ran in");
  }
  /// A field that is an Eigen matrix or scalar of the record.
  template <class Get>
  BatchClass& field(const char* name, Get get, const char* doc) {
    fields_.push_back(name);
    cls_.def_property_readonly(
        name,
        [get](const B& b) {
          return std::visit([&](const auto& p) { return field_view(p, get); }, b.records);
        },
        doc);
    return *this;
  }
  /// A field that is an array of row vectors (N, K, C).
  template <class Get>
  BatchClass& rows(const char* name, Get get, const char* doc) {
    fields_.push_back(name);
    cls_.def_property_readonly(
        name,
        [get](const B& b) {
          return std::visit([&](const auto& p) { return rows_view(p, get); }, b.records);
        },
        doc);
    return *this;
  }
  /// `status` (uint8 codes) and `valid` (bool) from the record's Status.
  template <class Get>
  BatchClass& status(Get get) {
    fields_.push_back("status");
    fields_.push_back("valid");
    cls_.def_property_readonly(
        "status",
        [get](const B& b) {
          return std::visit([&](const auto& p) { return status_codes(*p, get); }, b.records);
        },
        "uint8 dgtex.Status code of each element (0 = ok)");
    cls_.def_property_readonly(
        "valid",
        [get](const B& b) {
          return std::visit([&](const auto& p) { return valid_flags(*p, get); }, b.records);
        },
        "bool: status == ok (every other field of an invalid element is zero)");
    return *this;
  }
  py::class_<B>& done() {
    py::tuple names(fields_.size());
    for (std::size_t k = 0; k < fields_.size(); ++k)
      names[k] = py::str(fields_[k]);
    cls_.attr("fields") = names;
    cls_.def(
        "as_dict",
        [](py::object self) {
          py::dict d;
          for (py::handle n : self.attr("fields"))
            d[n] = self.attr(n);
          return d;
        },
        "Every field as a dict of arrays");
    cls_.def("__repr__", [name = std::string(py::str(cls_.attr("__name__")))](const B& b) {
      return "<dgtex." + name + " of " + std::to_string(b.size()) + " (" +
             (b.float32() ? "float32" : "float64") + ")>";
    });
    return cls_;
  }

 private:
  py::class_<B> cls_;
  std::vector<std::string> fields_;
};

}  // namespace dgtex::python
