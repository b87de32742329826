// The Python module `sherd._sherd` (issue 9): numpy arrays in, numpy arrays
// out, over the same library calls the CLI makes. Parameters are keywords
// named as the CLI flags and JSON keys (for_each_param, for_each_threshold);
// arrays go through the readers' own stage 0 (clean_mesh), so their problems
// raise ValueError with the words the CLI prints for such a file and a mesh
// far from 0 is re-centred as a file is; the GIL is released while the
// pipeline runs. Result arrays are views of the result's own vectors, kept
// alive by the result object.
#include "sherd/errors.h"
#include "sherd/eval/eval.h"
#include "sherd/io/read_mesh.h"
#include "sherd/pipeline.h"
#include "sherd/report/params_json.h"
#include "sherd/report/write_result.h"
#include "sherd/synth.h"
#include "sherd/version.h"

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace py = pybind11;

namespace sherd::python {
namespace {

using Scalar = Vec3::Scalar;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// ---------------------------------------------------------------- arrays in

/// `object` as a numpy array (a list becomes one), checked to be (n, 3).
py::array matrix(py::handle object, const char* name) {
  py::array a = py::array::ensure(object);
  if (!a) throw py::value_error(fmt::format("{} must be an (n, 3) array", name));
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += fmt::format("{}{}", d ? ", " : "", a.shape(d));
    throw py::value_error(fmt::format("{} must be an (n, 3) array, not of shape ({}{})", name, shape,
                                      a.ndim() == 1 ? "," : ""));
  }
  return a;
}

std::string dtype_name(const py::array& a) { return py::str(a.dtype()); }

template <class T>
bool has_dtype(const py::array& a) {
  return a.dtype().equal(py::dtype::of<T>());
}

/// Copies the rows of an (n, 3) array into `out` as they are (float or double).
template <class T, class Row>
void copy_rows(const py::array& a, std::vector<Row>& out) {
  const auto view = a.unchecked<T, 2>();
  out.resize(static_cast<std::size_t>(view.shape(0)));
  for (py::ssize_t v = 0; v < view.shape(0); ++v)
    out[static_cast<std::size_t>(v)] = Row(view(v, 0), view(v, 1), view(v, 2));
}

/// Copies the corners; one that cannot be a vertex index at all (negative,
/// beyond 32 bits) is refused here with stage 0's own error, the others are
/// checked by clean_mesh.
template <class T>
void copy_triangles(const py::array& a, std::size_t n, std::vector<Triangle>& out) {
  const auto view = a.unchecked<T, 2>();
  out.resize(static_cast<std::size_t>(view.shape(0)));
  for (py::ssize_t t = 0; t < view.shape(0); ++t)
    for (py::ssize_t c = 0; c < 3; ++c) {
      const T corner = view(t, c);
      bool outside = false;
      if constexpr (std::is_signed_v<T>) outside = corner < 0;
      outside = outside || static_cast<std::uint64_t>(corner) > std::numeric_limits<std::uint32_t>::max();
      if (outside) {
        using Wide = std::conditional_t<std::is_signed_v<T>, std::int64_t, std::uint64_t>;
        throw corner_out_of_range("F", static_cast<std::size_t>(t), static_cast<Wide>(corner), n);
      }
      out[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)] = static_cast<std::uint32_t>(corner);
    }
}

/// The mesh of V (n×3 float32 or float64) and F (m×3 integers), through
/// clean_mesh: refused and cleaned as the readers clean a file (stage 0),
/// with their messages, and re-centred as they re-centre one far from 0.
/// float64 positions are kept as the file readers keep double ones
/// (LoadedMesh::input_positions), and written back so.
/// \throw InvalidInput ("V: ..." / "F: ...") as the CLI reports a file.
LoadedMesh mesh_from_arrays(py::handle V, py::handle F) {
  const py::array positions = matrix(V, "V");
  const py::array triangles = matrix(F, "F");
  RawMesh raw;
  if (has_dtype<float>(positions))
    copy_rows<float>(positions, raw.positions);
  else if (has_dtype<double>(positions))
    copy_rows<double>(positions, raw.double_positions);
  else
    throw py::value_error(fmt::format("V must be float32 or float64, not {}", dtype_name(positions)));
  const std::size_t n = raw.vertex_count();

  const char kind = triangles.dtype().kind();
  const auto item = triangles.itemsize();
  if (kind == 'i' && item == 1) copy_triangles<std::int8_t>(triangles, n, raw.triangles);
  else if (kind == 'i' && item == 2) copy_triangles<std::int16_t>(triangles, n, raw.triangles);
  else if (kind == 'i' && item == 4) copy_triangles<std::int32_t>(triangles, n, raw.triangles);
  else if (kind == 'i' && item == 8) copy_triangles<std::int64_t>(triangles, n, raw.triangles);
  else if (kind == 'u' && item == 1) copy_triangles<std::uint8_t>(triangles, n, raw.triangles);
  else if (kind == 'u' && item == 2) copy_triangles<std::uint16_t>(triangles, n, raw.triangles);
  else if (kind == 'u' && item == 4) copy_triangles<std::uint32_t>(triangles, n, raw.triangles);
  else if (kind == 'u' && item == 8) copy_triangles<std::uint64_t>(triangles, n, raw.triangles);
  else throw py::value_error(fmt::format("F must be an integer array, not {}", dtype_name(triangles)));

  LoadedMesh loaded = clean_mesh(std::move(raw), "V", "F");
  loaded.cleaning.format = "numpy";
  return loaded;
}

/// A per-vertex label array of `n` values as T (integers or booleans).
template <class T>
std::vector<T> labels(py::handle object, std::size_t n, const char* name) {
  const py::array a = py::array::ensure(object);
  if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
    throw py::value_error(fmt::format("{} must be a 1-D array of {} values, one per vertex", name, n));
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'b')
    throw py::value_error(fmt::format("{} must be an integer or boolean array, not {}", name, dtype_name(a)));
  const auto converted = py::array_t<std::int64_t, py::array::forcecast>::ensure(a);
  const auto view = converted.template unchecked<1>();
  std::vector<T> out(n);
  for (std::size_t v = 0; v < n; ++v) {
    const std::int64_t value = view(static_cast<py::ssize_t>(v));
    if constexpr (std::is_same_v<T, std::uint8_t>) out[v] = value != 0;
    else out[v] = static_cast<T>(value);
  }
  return out;
}

// ------------------------------------------------------------ parameters

bool is_numpy(py::handle value, const char* type) {
  return py::isinstance(value, py::module_::import("numpy").attr(type));
}

/// An integer (Python's or numpy's) as long long.
long long as_index(py::handle value) {
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) throw py::error_already_set();
  const long long i = PyLong_AsLongLong(index.ptr());
  if (i == -1 && PyErr_Occurred()) throw py::error_already_set();
  return i;
}

/// One keyword value as the parameter's type; TypeError or ValueError naming it.
template <class T>
T param_value(const std::string& name, py::handle value) {
  PyObject* o = value.ptr();
  const bool is_bool = PyBool_Check(o) || is_numpy(value, "bool_");
  if constexpr (std::is_same_v<T, bool>) {
    if (is_bool) return value.cast<bool>() || PyObject_IsTrue(o) == 1;
    if (PyIndex_Check(o)) {
      const auto i = as_index(value);
      if (i == 0 || i == 1) return i == 1;
    }
    throw py::type_error(fmt::format("{} must be a bool (or 0/1), not {}", name, py::repr(value).cast<std::string>()));
  } else if constexpr (std::is_integral_v<T>) {
    if (is_bool || !PyIndex_Check(o))
      throw py::type_error(fmt::format("{} must be an integer, not {}", name, py::repr(value).cast<std::string>()));
    const auto i = as_index(value);
    if (i < static_cast<long long>(std::numeric_limits<T>::min()) ||
        static_cast<unsigned long long>(i) > static_cast<unsigned long long>(std::numeric_limits<T>::max()))
      throw py::value_error(fmt::format("{} = {} is out of range", name, i));
    return static_cast<T>(i);
  } else {
    if (is_bool || !(PyFloat_Check(o) || PyIndex_Check(o) || is_numpy(value, "floating")))
      throw py::type_error(fmt::format("{} must be a number, not {}", name, py::repr(value).cast<std::string>()));
    const double d = PyFloat_AsDouble(o);
    if (d == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    return static_cast<T>(d);
  }
}

/// Overrides the parameters named in `kwargs`.
/// \throw py::type_error on an unknown keyword or a value of the wrong type.
void apply_params(SegmentParams& params, const py::kwargs& kwargs, const char* function) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    bool found = false;
    for_each_param(params, [&](const char* flag, auto& field, const char*) {
      if (found || name != flag) return;
      found = true;
      field = param_value<std::decay_t<decltype(field)>>(name, value);
    });
    for_each_threshold(params, [&](const char* flag, RoughThresholdParams& t, const char*) {
      if (found || name != flag) return;
      found = true;
      if (value.is_none() || (py::isinstance<py::str>(value) && value.cast<std::string>() == "auto"))
        t.fixed.reset();
      else if (py::isinstance<py::str>(value))
        throw py::value_error(fmt::format("{} must be a number or 'auto', not {}", name,
                                          py::repr(value).cast<std::string>()));
      else
        t.fixed = param_value<double>(name, value);
    });
    if (!found) throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}'", function, name));
  }
}

/// Every parameter by name, thresholds as a number or "auto".
py::dict params_dict(const SegmentParams& params) {
  py::dict out;
  for_each_param(params, [&](const char* name, const auto& field, const char*) { out[name] = field; });
  for_each_threshold(params, [&](const char* name, const RoughThresholdParams& t, const char*) {
    if (t.fixed) out[name] = *t.fixed;
    else out[name] = "auto";
  });
  return out;
}

// ------------------------------------------------------------- arrays out

/// A read-only 1-D or 2-D view of `data`, kept alive by `owner`.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), {}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// `values` moved into a numpy array that owns them.
template <class T, class Item = T>
py::array owned(std::vector<Item>&& values, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<Item>(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<Item>*>(p); });
  return py::array(py::dtype::of<T>(), std::move(shape), {}, reinterpret_cast<const T*>(heap->data()), owner);
}

static_assert(sizeof(Vec3) == 3 * sizeof(Scalar) && sizeof(Triangle) == 3 * sizeof(std::uint32_t));
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));

/// (V, F) of a mesh, V where its vertices are (origin + positions): the
/// file's double positions as float64 when `double_positions` has them,
/// else float32, which for float input is the file's value exactly.
py::tuple mesh_arrays(Mesh&& mesh, std::vector<Eigen::Vector3d>&& double_positions = {}) {
  const auto n = static_cast<py::ssize_t>(mesh.vertex_count());
  const auto m = static_cast<py::ssize_t>(mesh.triangle_count());
  py::object V;
  if (!double_positions.empty()) {
    V = owned<double>(std::move(double_positions), {n, 3});
  } else {
    if (mesh.origin != Eigen::Vector3d::Zero())
      for (Vec3& p : mesh.positions) p = (mesh.origin + p.cast<double>()).cast<Scalar>();
    V = owned<Scalar>(std::move(mesh.positions), {n, 3});
  }
  return py::make_tuple(V, owned<std::uint32_t>(std::move(mesh.triangles), {m, 3}));
}

py::dict threshold_dict(const RoughThreshold& t) {
  py::dict out;
  out["value"] = t.value;
  out["automatic"] = t.automatic;
  out["otsu"] = t.otsu;
  out["separability"] = t.separability;
  out["weak"] = t.weak;
  return out;
}

/// nlohmann::json as Python objects, through the json module.
py::object to_python(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(
      json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

// ------------------------------------------------------------ the objects

/// One segmentation with what write_result needs to report it.
struct Result {
  SegmentResult result;
  ResultContext context;
  std::vector<std::uint8_t> fracture;  ///< per vertex, as the PLY's `fracture`

  Result(SegmentResult r, ResultContext c) : result(std::move(r)), context(std::move(c)) {
    fracture.resize(result.labels.face_of_vertex.size());
    for (std::size_t v = 0; v < fracture.size(); ++v) {
      const std::int32_t f = result.labels.face_of_vertex[v];
      fracture[v] = f >= 0 ? result.fracture[static_cast<std::size_t>(f)] : 0;
    }
  }
  [[nodiscard]] py::ssize_t vertices() const { return static_cast<py::ssize_t>(fracture.size()); }
};

/// A prepared scan and the parameters it was prepared with (the defaults
/// of its segment calls).
struct Prepared {
  PreparedScan scan;
  SegmentParams params;
  CleaningReport cleaning;
  std::size_t vertices = 0;
};

std::unique_ptr<Result> run_segment(const PreparedScan& scan, const SegmentParams& params,
                                    const CleaningReport& cleaning, Clock::time_point start, bool with_prepare) {
  SegmentResult result;
  {
    py::gil_scoped_release release;
    result = segment(scan, params);
  }
  if (with_prepare) result.timings.insert(result.timings.begin(), scan.timings.begin(), scan.timings.end());
  ResultContext context{"", {}, cleaning, params, scan.mean_edge, seconds_since(start)};
  return std::make_unique<Result>(std::move(result), std::move(context));
}

std::unique_ptr<Prepared> prepare_arrays(py::handle V, py::handle F, const py::kwargs& kwargs,
                                         const char* function) {
  auto prepared = std::make_unique<Prepared>();
  apply_params(prepared->params, kwargs, function);
  LoadedMesh loaded = mesh_from_arrays(V, F);
  prepared->cleaning = loaded.cleaning;
  prepared->vertices = loaded.mesh.vertex_count();
  py::gil_scoped_release release;
  prepared->scan = prepare(loaded.mesh, prepared->params);
  return prepared;
}

py::list faces_list(const SegmentResult& r) {
  py::list faces;
  for (const FaceDescriptor& f : r.faces) {
    py::dict face;
    face["id"] = f.id;
    face["type"] = f.fracture ? "fracture" : "original";
    face["vertices"] = f.vertex_count;
    face["area"] = f.area;
    face["normal"] = py::make_tuple(f.mean_normal.x(), f.mean_normal.y(), f.mean_normal.z());
    face["mean_roughness"] = f.mean_roughness;
    face["neighbours"] = f.neighbours;
    face["boundary_length"] = f.boundary_length;
    faces.append(std::move(face));
  }
  return faces;
}

py::list lines_list(const SegmentResult& r, py::handle owner) {
  py::list lines;
  for (const EdgeLine& line : r.lines) {
    py::dict entry;
    entry["faces"] = py::make_tuple(line.face_a, line.face_b);
    entry["kind"] = std::string(to_string(line.kind));
    entry["closed"] = line.closed;
    entry["length"] = line.length;
    entry["vertices"] = view(line.vertices.data(), {static_cast<py::ssize_t>(line.vertices.size())}, owner);
    lines.append(std::move(entry));
  }
  return lines;
}

SynthObject synth_object(const std::string& name) {
  if (const auto object = parse_synth_object(name)) return *object;
  std::string names;
  for (const SynthObject o : all_synth_objects()) names += fmt::format("{}{}", names.empty() ? "" : ", ", to_string(o));
  throw py::value_error(fmt::format("object must be one of {}, not '{}'", names, name));
}

}  // namespace
}  // namespace sherd::python

PYBIND11_MODULE(_sherd, m) {
  using namespace sherd;
  using namespace sherd::python;
  m.doc() = "sherd: segmentation of scanned relic fragments (numpy in, numpy out)";
  m.attr("__version__") = std::string(version);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const InvalidParams& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<Result>(m, "Result", "One segmentation: per-vertex arrays in input order, faces, lines, thresholds")
      .def_property_readonly("segment", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.result.labels.face_of_vertex.data(), {r.vertices()}, self);
      }, "int32 per vertex: face id, -1 for vertices no triangle uses")
      .def_property_readonly("fracture", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.fracture.data(), {r.vertices()}, self);
      }, "uint8 per vertex: 1 when its face is a fracture face")
      .def_property_readonly("edge", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.result.edge.data(), {r.vertices()}, self);
      }, "uint8 per vertex: 1 on an edge point")
      .def_property_readonly("roughness", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.result.roughness.data(), {r.vertices()}, self);
      }, "float32 per vertex: e_kr")
      .def_property_readonly("rough", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.result.rough.data(), {r.vertices()}, self);
      }, "uint8 per vertex: e_kr above the threshold")
      .def_property_readonly("fit_residual", [](py::object self) -> py::object {
        const Result& r = self.cast<const Result&>();
        if (r.result.fit_residual.empty()) return py::none();
        return view(r.result.fit_residual.data(), {r.vertices()}, self);
      }, "float32 per vertex when fit_residual is on, else None")
      .def_property_readonly("triangle_face", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.result.triangle_face.data(), {static_cast<py::ssize_t>(r.result.triangle_face.size())}, self);
      }, "int32 per (kept) triangle: majority face")
      .def_property_readonly("face_count", [](const Result& r) { return r.result.labels.count; })
      .def_property_readonly("face_fracture", [](py::object self) {
        const Result& r = self.cast<const Result&>();
        return view(r.result.fracture.data(), {static_cast<py::ssize_t>(r.result.fracture.size())}, self);
      }, "uint8 per face: 1 for a fracture face")
      .def_property_readonly("faces", [](const Result& r) { return faces_list(r.result); },
                             "per-face descriptors: id, type, vertices, area, normal, mean_roughness, neighbours, "
                             "boundary_length")
      .def_property_readonly("lines", [](py::object self) { return lines_list(self.cast<const Result&>().result, self); },
                             "edge lines: faces, kind, closed, length, vertices (uint32 array)")
      .def_property_readonly("thresholds", [](const Result& r) {
        py::dict out;
        out["roughness_threshold"] = threshold_dict(r.result.threshold);
        out["fit_threshold"] = r.result.fit_threshold ? py::object(threshold_dict(*r.result.fit_threshold)) : py::none();
        return out;
      }, "the thresholds used: value, automatic, otsu, separability, weak")
      .def_property_readonly("params", [](const Result& r) { return params_dict(r.context.params); })
      .def_property_readonly("warnings", [](const Result& r) { return r.result.warnings; })
      .def_property_readonly("timings", [](const Result& r) {
        py::dict out;
        for (const auto& [stage, seconds] : r.result.timings) out[py::str(stage)] = seconds;
        out["total"] = r.context.total_seconds;
        return out;
      }, "seconds per stage, in the order they ran, and the total")
      .def("report", [](const Result& r, py::handle V, py::handle F) {
        const LoadedMesh loaded = mesh_from_arrays(V, F);
        return to_python(result_report(loaded.mesh, r.result, r.context));
      }, py::arg("V"), py::arg("F"), "the JSON report `sherd segment` writes, as Python objects")
      .def("__repr__", [](const Result& r) {
        std::size_t fracture = 0;
        for (auto f : r.result.fracture) fracture += f;
        return fmt::format("<sherd.Result: {} vertices, {} faces ({} fracture), {} edge lines>", r.vertices(),
                           r.result.labels.count, fracture, r.result.lines.size());
      });

  py::class_<Prepared>(m, "Prepared", "A mesh prepared once (stages 0–3 and roughness) for many segment calls")
      .def("segment", [](const Prepared& p, const py::kwargs& kwargs) {
        const auto start = Clock::now();
        SegmentParams params = p.params;
        apply_params(params, kwargs, "segment");
        return run_segment(p.scan, params, p.cleaning, start, false);
      }, "Segments with the preparation's parameters overridden by keywords; a prepare-time parameter that "
         "differs raises ValueError")
      .def_property_readonly("params", [](const Prepared& p) { return params_dict(p.params); })
      .def_property_readonly("vertices", [](const Prepared& p) { return p.vertices; })
      .def_property_readonly("timings", [](const Prepared& p) {
        py::dict out;
        for (const auto& [stage, seconds] : p.scan.timings) out[py::str(stage)] = seconds;
        return out;
      })
      .def("__repr__", [](const Prepared& p) {
        return fmt::format("<sherd.Prepared: {} vertices, {} pieces>", p.vertices, p.scan.pieces.size());
      });

  m.def("segment", [](py::handle V, py::handle F, const py::kwargs& kwargs) {
    const auto start = Clock::now();
    const auto prepared = prepare_arrays(V, F, kwargs, "segment");
    return run_segment(prepared->scan, prepared->params, prepared->cleaning, start, true);
  }, py::arg("V"), py::arg("F"), "Segments the mesh (V, F); keywords as the CLI flags");

  m.def("prepare", [](py::handle V, py::handle F, const py::kwargs& kwargs) {
    return prepare_arrays(V, F, kwargs, "prepare");
  }, py::arg("V"), py::arg("F"), "Prepares the mesh (V, F) for many segment calls");

  m.def("defaults", [] { return params_dict(SegmentParams{}); }, "every parameter and its default");

  m.def("read", [](const std::filesystem::path& path, bool properties) -> py::object {
    LoadedMesh loaded;
    {
      py::gil_scoped_release release;
      loaded = read_mesh(path);
    }
    py::tuple mesh = mesh_arrays(std::move(loaded.mesh), std::move(loaded.input_positions));
    if (!properties) return mesh;
    py::dict props;
    for (auto& [name, values] : loaded.vertex_properties) {
      const auto n = static_cast<py::ssize_t>(values.size());
      props[py::str(name)] = owned<double>(std::move(values), {n});
    }
    return py::make_tuple(mesh[0], mesh[1], props);
  }, py::arg("path"), py::arg("properties") = false,
     "Reads a mesh file: (V, F), or (V, F, vertex properties) with properties=True; V is float64 when the file "
     "stores double positions (text formats, double or integer PLY), else float32");

  m.def("write_result", [](const std::filesystem::path& base, py::handle V, py::handle F, const Result& r,
                           const std::string& input) {
    const LoadedMesh loaded = mesh_from_arrays(V, F);
    if (static_cast<py::ssize_t>(loaded.mesh.vertex_count()) != r.vertices())
      throw py::value_error(fmt::format("V has {} vertices, the result {}", loaded.mesh.vertex_count(), r.vertices()));
    ResultContext context = r.context;
    context.input = input;
    context.input_positions = loaded.input_positions;
    py::gil_scoped_release release;
    const auto paths = write_result(base, loaded.mesh, r.result, context);
    return std::vector<std::string>{paths[0].string(), paths[1].string(), paths[2].string()};
  }, py::arg("base"), py::arg("V"), py::arg("F"), py::arg("result"), py::arg("input") = "",
     "Writes BASE.segmented.ply, BASE.edges.obj and BASE.json as `sherd segment` does; returns the paths");

  m.def("evaluate", [](py::handle V, py::handle F, py::handle gt_facet, py::handle gt_fracture, py::handle segment,
                       py::handle fracture, py::handle edge, double edge_tolerance, double edge_tolerance_length) {
    const LoadedMesh loaded = mesh_from_arrays(V, F);
    const std::size_t n = loaded.mesh.vertex_count();
    py::object seg = py::reinterpret_borrow<py::object>(segment), frac = py::reinterpret_borrow<py::object>(fracture),
               edg = py::reinterpret_borrow<py::object>(edge);
    if (py::isinstance<Result>(segment)) {
      if (frac.is_none()) frac = segment.attr("fracture");
      if (edg.is_none()) edg = segment.attr("edge");
      seg = segment.attr("segment");
    }
    const auto truth_facet = labels<std::int32_t>(gt_facet, n, "gt_facet");
    const auto truth_fracture = labels<std::uint8_t>(gt_fracture, n, "gt_fracture");
    const auto predicted = labels<std::int32_t>(seg, n, "segment");
    // Fracture flags and edge points are scored when given (eval.h).
    using Flags = std::optional<std::vector<std::uint8_t>>;
    const Flags predicted_fracture = frac.is_none() ? Flags() : labels<std::uint8_t>(frac, n, "fracture");
    const Flags predicted_edge = edg.is_none() ? Flags() : labels<std::uint8_t>(edg, n, "edge");
    using Span = std::optional<std::span<const std::uint8_t>>;
    EvalScores scores;
    {
      py::gil_scoped_release release;
      scores = evaluate(loaded.mesh, truth_facet, truth_fracture, predicted,
                        predicted_fracture ? Span(*predicted_fracture) : std::nullopt,
                        predicted_edge ? Span(*predicted_edge) : std::nullopt,
                        {.edge_tolerance = edge_tolerance, .edge_tolerance_length = edge_tolerance_length});
    }
    return to_python(to_json(scores));
  }, py::arg("V"), py::arg("F"), py::arg("gt_facet"), py::arg("gt_fracture"), py::arg("segment"),
     py::arg("fracture") = py::none(), py::arg("edge") = py::none(), py::arg("edge_tolerance") = 2.0,
     py::arg("edge_tolerance_length") = 0.0,
     "Scores a prediction (arrays, or a Result as `segment`) against ground truth, as `sherd eval`: a dict "
     "of scores; without fracture or edge, the scores of what is given and 'notes' saying what was left out; "
     "edge_tolerance in mean edge lengths, or edge_tolerance_length (> 0) in the mesh's units");

  m.def("synth", [](const std::string& object, std::size_t vertices, std::uint64_t seed, double abrasion,
                    double noise, bool irregular, int sites, std::size_t reference_vertices) {
    SynthParams params{.object = synth_object(object), .target_vertices = vertices, .seed = seed,
                       .reference_vertices = reference_vertices, .abrasion_radius = abrasion,
                       .noise_amplitude = noise, .irregular = irregular, .sites = sites};
    SynthFragment fragment;
    {
      py::gil_scoped_release release;
      fragment = make_fragment(params);
    }
    const auto n = static_cast<py::ssize_t>(fragment.gt_facet.size());
    py::tuple mesh = mesh_arrays(std::move(fragment.mesh));
    return py::make_tuple(mesh[0], mesh[1], owned<std::int32_t>(std::move(fragment.gt_facet), {n}),
                          owned<std::uint8_t>(std::move(fragment.gt_fracture), {n}));
  }, py::arg("object") = "brick", py::arg("vertices") = 20000, py::arg("seed") = 1, py::arg("abrasion") = 0.0,
     py::arg("noise") = 0.0, py::arg("irregular") = false, py::arg("sites") = 8,
     py::arg("reference_vertices") = 20000,
     "A synthetic labelled fragment: (V, F, gt_facet, gt_fracture); abrasion and noise in mean edge lengths");
}
