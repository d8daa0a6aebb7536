// numpy arrays and Python objects <-> the face values of core/ and nodes/ (one copy each way).
// Shapes in the comments: V vertices, K shapes, F frames, M markers, C face corners.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "core/animation.hpp"
#include "core/mesh.hpp"
#include "core/rig.hpp"
#include "core/weights.hpp"
#include "graph/value.hpp"
#include "nodes/face_values.hpp"

namespace fg::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

// positions: V×3. Throws InputError naming `what` on another shape or a non-finite value.
Positions positions_from_array(const DoubleArray& positions, const std::string& what);
// V×3 float64 copy.
DoubleArray positions_to_array(const Positions& positions);

// vertices: V×3; face_sizes: #faces corner counts; face_vertices: C corner vertex indices.
Mesh mesh_from_arrays(const DoubleArray& vertices, const IntArray& face_sizes,
                      const IntArray& face_vertices, const std::string& what);

// neutral, face_sizes, face_vertices as mesh_from_arrays; shapes: K×V×3, absolute positions
// when `absolute`, else deltas from the neutral; shape_names: K.
Rig rig_from_arrays(const DoubleArray& neutral, const IntArray& face_sizes,
                    const IntArray& face_vertices, const std::vector<std::string>& shape_names,
                    const DoubleArray& shapes, bool absolute, const std::string& what);

// frames: F×V×3 (full meshes), or F×M×3 marker positions when marker_names (M) is not empty;
// frame_numbers: F increasing (empty: 1..F).
Animation animation_from_arrays(const DoubleArray& frames, const std::vector<int>& frame_numbers,
                                double fps, const std::vector<std::string>& marker_names,
                                const std::string& what);

// markers: a sequence of (name, source_vertex, target_vertex, region) tuples;
// vertex_region: V region indices into region_names, or empty for none.
nodes::CaseMarkers markers_from_python(const py::sequence& markers,
                                       const std::vector<std::string>& region_names,
                                       const std::vector<int>& vertex_region,
                                       const std::string& what);

// Any value on a wire as Python: dicts of numpy arrays for meshes, rigs, animations and weights,
// the JSON report as a dict, strings as str. Throws TypeError for wire types without a Python
// form (Warp, ExpressionSpace).
py::object value_to_python(const graph::Value& value);

}  // namespace fg::python
