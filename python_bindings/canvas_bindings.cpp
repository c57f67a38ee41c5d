// Bindings of core/canvas: proxy meshes, their signed distance, sculpted canvases.
#include "arrays.h"
#include "canvas/canvas_field.h"
#include "canvas/proxy_distance.h"
#include "canvas/proxy_mesh.h"
#include "canvas/sculpted_canvas.h"

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>

namespace impasto::bindings {

namespace {

std::vector<Vec3> points_of(const Array<double>& a, const char* name) { return to_vector<Vec3, 3>(a, name); }

Array<double> rows_array(const std::vector<Vec3>& v) {
  Array<double> out({v.size(), size_t(3)});
  double* o = out.mutable_data();
  for (size_t i = 0; i < v.size(); ++i) o[3 * i] = v[i].x, o[3 * i + 1] = v[i].y, o[3 * i + 2] = v[i].z;
  return out;
}

ProxyMesh make_proxy_mesh(const Array<double>& vertices, const Array<int32_t>& triangles) {
  std::vector<Vec3> v = points_of(vertices, "vertices");
  const size_t n = rows_of(triangles, 3, "triangles");
  std::vector<ProxyTriangle> t(n);
  const int32_t* p = triangles.data();
  for (size_t i = 0; i < n; ++i) t[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  py::gil_scoped_release release;
  return ProxyMesh(std::move(v), std::move(t));
}

// f and ∇f at (N,3) points: (values (N,), gradients (N,3)).
py::tuple sample_points(const CanvasField& field, const Array<double>& points) {
  const std::vector<Vec3> x = points_of(points, "points");
  std::vector<FieldSample> samples(x.size());
  {
    py::gil_scoped_release release;
    if (const auto* proxy = dynamic_cast<const ProxySignedDistance*>(&field)) {
      proxy->sample_many(x.data(), x.size(), samples.data());
    } else {
      for (size_t i = 0; i < x.size(); ++i) samples[i] = field.sample(x[i]);
    }
  }
  Array<double> values(x.size()), gradients({x.size(), size_t(3)});
  double* v = values.mutable_data();
  double* g = gradients.mutable_data();
  for (size_t i = 0; i < x.size(); ++i) {
    v[i] = samples[i].value;
    g[3 * i] = samples[i].gradient.x, g[3 * i + 1] = samples[i].gradient.y, g[3 * i + 2] = samples[i].gradient.z;
  }
  return py::make_tuple(values, gradients);
}

}  // namespace

void bind_canvas(py::module_& m) {
  py::class_<ProxyTopology>(m, "ProxyTopology", "What the topology analysis of a proxy mesh found.")
      .def_readonly("vertex_count", &ProxyTopology::vertex_count)
      .def_readonly("triangle_count", &ProxyTopology::triangle_count)
      .def_readonly("edge_count", &ProxyTopology::edge_count)
      .def_readonly("degenerate_triangles", &ProxyTopology::degenerate_triangles)
      .def_readonly("boundary_edges", &ProxyTopology::boundary_edges)
      .def_readonly("non_manifold_edges", &ProxyTopology::non_manifold_edges)
      .def_readonly("inconsistently_oriented_edges", &ProxyTopology::inconsistently_oriented_edges)
      .def_readonly("non_manifold_vertices", &ProxyTopology::non_manifold_vertices)
      .def_readonly("signed_volume", &ProxyTopology::signed_volume)
      .def_property_readonly("closed_manifold", &ProxyTopology::closed_manifold)
      .def("describe", &ProxyTopology::describe, "One line for the user.")
      .def("__repr__", [](const ProxyTopology& t) { return "<ProxyTopology: " + t.describe() + ">"; });

  py::class_<ProxyMesh>(m, "ProxyMesh", "A proxy triangle mesh (thesis §3.2.1), validated.")
      .def(py::init(&make_proxy_mesh), py::arg("vertices"), py::arg("triangles"),
           "vertices (V,3) float64, triangles (F,3) int32; ValueError for no faces, non-finite "
           "vertices or indices out of range.")
      .def_property_readonly("topology", &ProxyMesh::topology)
      .def_property_readonly("vertex_count", [](const ProxyMesh& p) { return p.vertices().size(); })
      .def_property_readonly("triangle_count", [](const ProxyMesh& p) { return p.triangles().size(); });

  py::class_<CanvasField, std::shared_ptr<CanvasField>>(m, "CanvasField",
                                                        "An implicit canvas f with its gradient.")
      .def("sample", &sample_points, py::arg("points"),
           "(values (N,), gradients (N,3)) of f and ∇f at (N,3) points.")
      .def_property_readonly("lipschitz_bound", &CanvasField::lipschitz_bound)
      .def(
          "sphere_trace",
          [](const CanvasField& field, const Array<double>& origins, const Array<double>& directions,
             double level, double t_min, double t_max, double tolerance, int max_steps) {
            const std::vector<Vec3> o = points_of(origins, "origins");
            const std::vector<Vec3> d = points_of(directions, "directions");
            if (o.size() != d.size()) throw py::value_error("origins and directions differ in length");
            Array<double> t(o.size());
            double* out = t.mutable_data();
            {
              py::gil_scoped_release release;
              for (size_t i = 0; i < o.size(); ++i) {
                const double length = glm::length(d[i]);
                const std::optional<double> hit =
                    length > 0.0 ? sphere_trace(field, o[i], d[i] / length, level, t_min, t_max, tolerance, max_steps)
                                 : std::nullopt;
                out[i] = hit ? *hit / length : std::numeric_limits<double>::quiet_NaN();
              }
            }
            return t;
          },
          py::arg("origins"), py::arg("directions"), py::arg("level") = 0.0, py::arg("t_min") = 0.0,
          py::arg("t_max") = 1e3, py::arg("tolerance") = 1e-6, py::arg("max_steps") = 256,
          "(N,) ray parameters t where origin + t * direction first reaches the level (NaN where "
          "it does not within [t_min, t_max]).");

  py::class_<ProxySignedDistance, CanvasField, std::shared_ptr<ProxySignedDistance>>(
      m, "ProxySignedDistance", "f_proxy: signed distance to a proxy mesh (§3.2.1, §3.3.4).")
      .def(py::init([](const ProxyMesh& mesh, const std::string& method) {
             if (method != "bvh" && method != "embree")
               throw py::value_error("method must be 'bvh' or 'embree', got '" + method + "'");
             py::gil_scoped_release release;
             return std::make_shared<ProxySignedDistance>(
                 mesh, method == "bvh" ? ClosestPointMethod::Bvh : ClosestPointMethod::EmbreePointQuery);
           }),
           py::arg("mesh"), py::arg("method") = "bvh")
      .def("signed_distance", &sample_points, py::arg("points"),
           "(values (N,), gradients (N,3)): f_proxy and ∇f_proxy at (N,3) points.")
      .def(
          "closest_points",
          [](const ProxySignedDistance& proxy, const Array<double>& points) {
            const std::vector<Vec3> x = points_of(points, "points");
            std::vector<ClosestPoint> c(x.size());
            {
              py::gil_scoped_release release;
              for (size_t i = 0; i < x.size(); ++i) c[i] = proxy.closest_point(x[i]);
            }
            std::vector<Vec3> at(x.size());
            Array<int32_t> triangle(x.size());
            for (size_t i = 0; i < x.size(); ++i) at[i] = c[i].point, triangle.mutable_at(i) = c[i].triangle;
            return py::make_tuple(rows_array(at), triangle);
          },
          py::arg("points"), "(closest points (N,3), triangle indices (N,)).")
      .def(
          "winding_number",
          [](const ProxySignedDistance& proxy, const Array<double>& points) {
            const std::vector<Vec3> x = points_of(points, "points");
            Array<double> w(x.size());
            double* out = w.mutable_data();
            py::gil_scoped_release release;
            for (size_t i = 0; i < x.size(); ++i) out[i] = proxy.winding_number(x[i]);
            return w;
          },
          py::arg("points"), "(N,) generalized winding numbers.")
      .def_property_readonly("topology", &ProxySignedDistance::topology)
      .def_property_readonly("sign_from_winding_number", &ProxySignedDistance::sign_from_winding_number)
      .def_property_readonly("vertex_normals",
                             [](const ProxySignedDistance& p) { return rows_array(p.vertex_normals()); });

  py::class_<SculptedCanvas, CanvasField, std::shared_ptr<SculptedCanvas>>(
      m, "SculptedCanvas", "f = f_proxy - Σ K_j C(r_j, R_j) (§3.4).")
      .def(py::init<std::shared_ptr<const ProxySignedDistance>>(), py::arg("proxy"))
      .def(
          "add_sculpt_stroke",
          [](SculptedCanvas& canvas, const Array<double>& points, double radius, double strength,
             bool outward) {
            SculptStroke s;
            s.points = points_of(points, "points");
            s.radius = radius;
            s.strength = strength;
            s.outward = outward;
            py::gil_scoped_release release;
            canvas.add_sculpt_stroke(s);
          },
          py::arg("points"), py::arg("radius"), py::arg("strength"), py::arg("outward") = true,
          "Adds a sculpt stroke through (N,3) points: radius R, strength d in [0, 1).")
      .def("clear", &SculptedCanvas::clear)
      .def_property_readonly("sculpt_stroke_count", &SculptedCanvas::sculpt_stroke_count)
      .def(
          "magnitudes",
          [](const SculptedCanvas& c, int j) {
            if (j < 0 || j >= c.sculpt_stroke_count()) throw py::index_error("no sculpt stroke " + std::to_string(j));
            const std::vector<double>& k = c.magnitudes(j);
            Array<double> out(k.size());
            std::copy(k.begin(), k.end(), out.mutable_data());
            return out;
          },
          py::arg("stroke"), "K_{j,i} of sculpt stroke j, one per point.")
      .def(
          "display_vertices",
          [](const SculptedCanvas& c, double tolerance) {
            std::vector<Vec3> v;
            {
              py::gil_scoped_release release;
              v = c.display_vertices(tolerance);
            }
            return rows_array(v);
          },
          py::arg("tolerance") = 1e-7,
          "(V,3) proxy vertices moved along their normals onto the sculpted zero level set.");
}

}  // namespace impasto::bindings
