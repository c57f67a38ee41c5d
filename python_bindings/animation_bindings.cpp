// Bindings of core/animation: configuration-space interpolation, temporal keys, skinning,
// keyed positions and opacity, smudge and expansion. Point arrays are (N, 3) float32 (as
// Blender's vertex coordinates), proxy vertices (V, 3) float64, weights float64.
#include "animation/configuration_interpolation.h"
#include "animation/keyed_points.h"
#include "animation/shaping_tools.h"
#include "animation/skinning.h"
#include "animation/temporal_keys.h"
#include "arrays.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>

namespace impasto::bindings {

namespace {

static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Vec3f must be three packed floats");

// The per-vertex rigid motions of one pose (SkinningProxy.pose), kept on the C++ side.
struct SkinPose {
  std::vector<Affine3> transforms;
};

std::vector<Vec3f> points_f(const Array<float>& a, const char* name) {
  const size_t n = rows_of(a, 3, name);
  std::vector<Vec3f> out(n);
  if (n) std::memcpy(out.data(), a.data(), n * sizeof(Vec3f));
  return out;
}

Array<float> to_array(const std::vector<Vec3f>& points) {
  Array<float> out({points.size(), size_t(3)});
  if (!points.empty()) std::memcpy(out.mutable_data(), points.data(), points.size() * sizeof(Vec3f));
  return out;
}

Eigen::VectorXd to_vector_xd(const Array<double>& a, const char* name) {
  const size_t n = rows_of(a, 0, name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), Eigen::Index(n));
}

Array<double> to_array(const Eigen::VectorXd& v) {
  Array<double> out(size_t(v.size()));
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

Eigen::MatrixXd to_matrix(const Array<double>& a, const char* name) {
  if (a.ndim() != 2) throw py::value_error(std::string(name) + " must be a 2-D (n, D) array");
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  for (py::ssize_t r = 0; r < a.shape(0); ++r)
    for (py::ssize_t c = 0; c < a.shape(1); ++c) m(r, c) = a.at(r, c);
  return m;
}

// A (K, N, 3) float32 array of value slots as K pointers into it (zero copy) and N.
std::pair<std::vector<const Vec3f*>, size_t> slot_pointers(const Array<float>& slots) {
  if (slots.ndim() != 3 || slots.shape(2) != 3)
    throw py::value_error("slots must have shape (K, N, 3): K value slots of N points");
  std::vector<const Vec3f*> pointers;
  const size_t n = size_t(slots.shape(1));
  for (py::ssize_t k = 0; k < slots.shape(0); ++k)
    pointers.push_back(reinterpret_cast<const Vec3f*>(slots.data()) + size_t(k) * n);
  return {pointers, n};
}

ToolPath tool_path(const Array<double>& path) {
  const size_t n = rows_of(path, 3, "path");
  std::vector<Vec3> points(n);
  for (size_t i = 0; i < n; ++i) points[i] = Vec3(path.at(i, 0), path.at(i, 1), path.at(i, 2));
  return ToolPath(points);
}

std::vector<Vec3> points_d(const Array<double>& a, const char* name) {
  const size_t n = rows_of(a, 3, name);
  std::vector<Vec3> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = Vec3(a.at(i, 0), a.at(i, 1), a.at(i, 2));
  return out;
}

}  // namespace

void bind_animation(py::module_& m) {
  m.def("smooth_step", py::vectorize([](double t, double gamma) { return smooth_step(t, gamma); }),
        py::arg("t"), py::arg("gamma") = 0.2, "S_gamma(t) of Eq. 4.3 (C1 reading, see the C++ header).");

  py::class_<ConfigurationInterpolator>(
      m, "ConfigurationInterpolator",
      "Configuration-space keyframe interpolation (thesis §4.4.3): one weight per key at a query.")
      .def(py::init([](const Array<double>& keys, std::optional<Array<double>> dimension_scale) {
             const Eigen::MatrixXd k = to_matrix(keys, "keys");
             const Eigen::VectorXd s = dimension_scale ? to_vector_xd(*dimension_scale, "dimension_scale")
                                                       : Eigen::VectorXd();
             py::gil_scoped_release release;
             return ConfigurationInterpolator(k, s);
           }),
           py::arg("keys"), py::arg("dimension_scale") = py::none(),
           "keys: (n, D) key positions; dimension_scale: optional (D,) factors per coordinate.")
      .def_property_readonly("key_count", &ConfigurationInterpolator::key_count)
      .def_property_readonly("dimension", &ConfigurationInterpolator::dimension)
      .def(
          "weights",
          [](const ConfigurationInterpolator& self, const Array<double>& x) -> py::array {
            if (x.ndim() == 1) return to_array(self.weights(to_vector_xd(x, "x")));
            const Eigen::MatrixXd queries = to_matrix(x, "x");
            Array<double> out({size_t(queries.rows()), size_t(self.key_count())});
            {
              py::gil_scoped_release release;
              for (Eigen::Index q = 0; q < queries.rows(); ++q) {
                const Eigen::VectorXd w = self.weights(queries.row(q).transpose());
                std::copy(w.data(), w.data() + w.size(), out.mutable_data() + q * self.key_count());
              }
            }
            return out;
          },
          py::arg("x"), "Weights w_k(x) (n,) for a (D,) query, or (m, n) for (m, D) queries.")
      .def(
          "bumps",
          [](const ConfigurationInterpolator& self, const Array<double>& x) {
            return to_array(self.bumps(to_vector_xd(x, "x")));
          },
          py::arg("x"), "The normalised bumps phi_i(x) (n,) of Eq. 4.4.");

  py::class_<TemporalTrack>(m, "TemporalTrack", "A layer's temporal keys with sentinels (§4.5).")
      .def(py::init([](const Array<double>& frames, const Array<int32_t>& value_index,
                       const Array<bool>& is_sentinel, int value_count) {
             const size_t n = rows_of(frames, 0, "frames");
             if (rows_of(value_index, 0, "value_index") != n || rows_of(is_sentinel, 0, "is_sentinel") != n)
               throw py::value_error("frames, value_index and is_sentinel must have the same length");
             std::vector<TemporalKey> keys(n);
             for (size_t i = 0; i < n; ++i)
               keys[i] = {frames.at(i), value_index.at(i), is_sentinel.at(i)};
             return TemporalTrack(std::move(keys), value_count);
           }),
           py::arg("frames"), py::arg("value_index"), py::arg("is_sentinel"), py::arg("value_count"),
           "Keys as parallel arrays; value_index names the layer's value slot (ignored for sentinels).")
      .def(
          "blend",
          [](const TemporalTrack& self, double frame, const Array<double>& configuration_weights) {
            return to_array(self.blend(frame, to_vector_xd(configuration_weights, "configuration_weights")));
          },
          py::arg("frame"), py::arg("configuration_weights"),
          "Final slot weights (value_count,) at frame from the configuration-space slot weights.")
      .def(
          "temporal_share", [](const TemporalTrack& self, double frame) { return self.evaluate(frame).temporal_share; },
          py::arg("frame"), "lambda in [0, 1]: 0 = configuration keys only, 1 = temporal keys only.");

  m.def(
      "slot_weights",
      [](const Array<double>& key_weights, const std::vector<int>& key_slot, int slot_count) {
        return to_array(slot_weights(to_vector_xd(key_weights, "key_weights"), key_slot, slot_count));
      },
      py::arg("key_weights"), py::arg("key_slot"), py::arg("slot_count"),
      "Per-slot weights from per-key weights (keys may share a slot).");

  py::class_<SkinBinding>(m, "SkinBinding", "Each stroke point's closest proxy triangle and weights (§4.3).")
      .def(py::init([](const Array<int32_t>& vertex, const Array<float>& weight, int vertex_count) {
             const size_t n = rows_of(vertex, 3, "vertex");
             if (rows_of(weight, 3, "weight") != n) throw py::value_error("vertex and weight must have the same length");
             SkinBinding b;
             b.vertex_count = vertex_count;
             b.vertex.resize(n);
             if (n) std::memcpy(b.vertex.data(), vertex.data(), n * 3 * sizeof(int32_t));
             b.weight = points_f(weight, "weight");
             validate_binding(b);
             return b;
           }),
           py::arg("vertex"), py::arg("weight"), py::arg("vertex_count"),
           "From stored attributes: (N,3) int32 corner vertices, (N,3) float32 weights.")
      .def_readonly("vertex_count", &SkinBinding::vertex_count)
      .def_property_readonly("point_count", &SkinBinding::point_count)
      .def_property_readonly("vertex",
                             [](const SkinBinding& b) {
                               Array<int32_t> out({b.point_count(), size_t(3)});
                               if (b.point_count())
                                 std::memcpy(out.mutable_data(), b.vertex.data(), b.point_count() * 3 * sizeof(int32_t));
                               return out;
                             })
      .def_property_readonly("weight", [](const SkinBinding& b) { return to_array(b.weight); });

  py::class_<SkinPose>(m, "SkinPose", "The per-vertex rigid motions M_i of one pose.")
      .def_property_readonly("vertex_count", [](const SkinPose& p) { return p.transforms.size(); })
      .def_property_readonly(
          "matrices",
          [](const SkinPose& p) {
            Array<double> out({p.transforms.size(), size_t(3), size_t(4)});
            double* o = out.mutable_data();
            for (const Affine3& t : p.transforms)
              for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c) *o++ = t[c][r];
            return out;
          },
          "(V, 3, 4): row-major [A | t], p_pose = A p_rest + t.");

  py::class_<SkinningProxy>(m, "SkinningProxy", "A proxy mesh in its rest pose, for stroke skinning (§4.3).")
      .def(py::init([](const Array<double>& rest_vertices, const Array<int32_t>& triangles) {
             std::vector<Vec3> v = points_d(rest_vertices, "rest_vertices");
             const size_t f = rows_of(triangles, 3, "triangles");
             std::vector<std::array<int32_t, 3>> t(f);
             if (f) std::memcpy(t.data(), triangles.data(), f * 3 * sizeof(int32_t));
             py::gil_scoped_release release;
             return SkinningProxy(std::move(v), std::move(t));
           }),
           py::arg("rest_vertices"), py::arg("triangles"), "(V,3) float64 rest vertices, (F,3) int32 triangles.")
      .def_property_readonly("vertex_count", &SkinningProxy::vertex_count)
      .def(
          "pose",
          [](const SkinningProxy& self, const Array<double>& posed_vertices) {
            const std::vector<Vec3> v = points_d(posed_vertices, "posed_vertices");
            py::gil_scoped_release release;
            return SkinPose{self.vertex_transforms(v)};
          },
          py::arg("posed_vertices"), "The rigid motions of every vertex's one-ring, rest -> posed (V,3).")
      .def(
          "bind",
          [](const SkinningProxy& self, const Array<float>& rest_points) {
            const std::vector<Vec3f> p = points_f(rest_points, "rest_points");
            py::gil_scoped_release release;
            return self.bind(p);
          },
          py::arg("rest_points"), "Binds (N,3) rest-pose points to their closest rest triangles.")
      .def(
          "bind_posed",
          [](const SkinningProxy& self, const Array<double>& posed_vertices, const Array<float>& posed_points) {
            const std::vector<Vec3> v = points_d(posed_vertices, "posed_vertices");
            const std::vector<Vec3f> p = points_f(posed_points, "posed_points");
            py::gil_scoped_release release;
            return self.bind_posed(v, p);
          },
          py::arg("posed_vertices"), py::arg("posed_points"),
          "Binds points painted in a pose to the posed mesh (then unskin_points brings them to rest).");

  m.def(
      "skin_points",
      [](const SkinBinding& binding, const SkinPose& pose, const Array<float>& rest_points) {
        const std::vector<Vec3f> p = points_f(rest_points, "rest_points");
        std::vector<Vec3f> out;
        {
          py::gil_scoped_release release;
          out = skin_points(binding, pose.transforms, p);
        }
        return to_array(out);
      },
      py::arg("binding"), py::arg("pose"), py::arg("rest_points"), "Eq. 4.1: (N,3) posed points.");
  m.def(
      "unskin_points",
      [](const SkinBinding& binding, const SkinPose& pose, const Array<float>& posed_points) {
        const std::vector<Vec3f> p = points_f(posed_points, "posed_points");
        std::vector<Vec3f> out;
        {
          py::gil_scoped_release release;
          out = unskin_points(binding, pose.transforms, p);
        }
        return to_array(out);
      },
      py::arg("binding"), py::arg("pose"), py::arg("posed_points"), "M^-1 p: (N,3) rest-pose points.");

  m.def(
      "blend_keyed_points",
      [](const Array<double>& weights, const Array<float>& slots) {
        const auto [pointers, n] = slot_pointers(slots);
        const Eigen::VectorXd w = to_vector_xd(weights, "weights");
        Array<float> out({n, size_t(3)});
        Vec3f* o = reinterpret_cast<Vec3f*>(out.mutable_data());
        {
          py::gil_scoped_release release;
          blend_keyed_points(w, pointers, n, o);
        }
        return out;
      },
      py::arg("weights"), py::arg("slots"), "Sum_k weights[k] slots[k]: (N,3) from (K,) and (K,N,3).");
  m.def(
      "pose_keyed_points",
      [](const Array<double>& weights, const Array<float>& slots, const SkinBinding& binding, const SkinPose& pose) {
        const auto [pointers, n] = slot_pointers(slots);
        if (n != binding.point_count()) throw py::value_error("slots and binding have different point counts");
        const Eigen::VectorXd w = to_vector_xd(weights, "weights");
        Array<float> out({n, size_t(3)});
        Vec3f* o = reinterpret_cast<Vec3f*>(out.mutable_data());
        {
          py::gil_scoped_release release;
          pose_keyed_points(w, pointers, binding, pose.transforms, o);
        }
        return out;
      },
      py::arg("weights"), py::arg("slots"), py::arg("binding"), py::arg("pose"),
      "The frame path: skin(Sum_k weights[k] slots[k]) as (N,3).");
  m.def(
      "keyed_opacity",
      [](const Array<double>& weights, const std::vector<double>& opacity) {
        return keyed_opacity(to_vector_xd(weights, "weights"), opacity);
      },
      py::arg("weights"), py::arg("opacity"), "Sum_k weights[k] opacity[k], clamped to [0, 1].");

  m.def("shaping_falloff", py::vectorize([](double r) { return shaping_falloff(r); }), py::arg("r"),
        "2r^3 - 3r^2 + 1 inside the radius (r < 1), 0 outside.");
  m.def(
      "smudge_points",
      [](const Array<float>& points, const Array<double>& path, double radius, double distance) {
        const std::vector<Vec3f> p = points_f(points, "points");
        const ToolPath tool = tool_path(path);
        std::vector<Vec3f> out;
        {
          py::gil_scoped_release release;
          out = smudge_points(p, tool, radius, distance);
        }
        return to_array(out);
      },
      py::arg("points"), py::arg("path"), py::arg("radius"), py::arg("distance"),
      "Smudge (§4.4.2): (N,3) points moved along the (M,3) tool path's direction.");
  m.def(
      "expand_points",
      [](const Array<float>& points, const Array<float>& normals, const Array<double>& path, double radius,
         double distance) {
        const std::vector<Vec3f> p = points_f(points, "points"), n = points_f(normals, "normals");
        const ToolPath tool = tool_path(path);
        std::vector<Vec3f> out;
        {
          py::gil_scoped_release release;
          out = expand_points(p, n, tool, radius, distance);
        }
        return to_array(out);
      },
      py::arg("points"), py::arg("normals"), py::arg("path"), py::arg("radius"), py::arg("distance"),
      "Expansion (§4.4.2): (N,3) points moved along their (N,3) canvas normals.");
}

}  // namespace impasto::bindings
