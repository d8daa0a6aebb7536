// The Graph setters that take numpy arrays, and file readers for scripts and tests.
#include <pybind11/stl.h>

#include "core/io/case_json.hpp"
#include "core/io/obj.hpp"
#include "core/io/rig.hpp"
#include "core/io/weights.hpp"
#include "python/convert.hpp"
#include "python/module_graph.hpp"

namespace fg::python {
namespace {

std::string context(const std::string& node) {
  return "node '" + node + "'";
}

}  // namespace

void bind_values(py::module_& m) {
  auto graph = py::reinterpret_borrow<py::class_<ModuleGraph>>(m.attr("Graph"));
  graph
      .def(
          "set_mesh",
          [](ModuleGraph& g, const std::string& node, const DoubleArray& vertices,
             const IntArray& face_sizes, const IntArray& face_vertices) {
            g.set_value(node, graph::make_value(mesh_from_arrays(vertices, face_sizes,
                                                                 face_vertices, context(node))));
          },
          py::arg("node"), py::arg("vertices"), py::arg("face_sizes"), py::arg("face_vertices"))
      .def(
          "set_rig",
          [](ModuleGraph& g, const std::string& node, const DoubleArray& neutral,
             const IntArray& face_sizes, const IntArray& face_vertices,
             const std::vector<std::string>& shape_names, const DoubleArray& shapes,
             bool absolute) {
            g.set_value(node, graph::make_value(rig_from_arrays(neutral, face_sizes, face_vertices,
                                                                shape_names, shapes, absolute,
                                                                context(node))));
          },
          py::arg("node"), py::arg("neutral"), py::arg("face_sizes"), py::arg("face_vertices"),
          py::arg("shape_names"), py::arg("shapes"), py::arg("absolute"))
      .def(
          "set_animation",
          [](ModuleGraph& g, const std::string& node, const DoubleArray& frames,
             const std::vector<int>& frame_numbers, double fps,
             const std::vector<std::string>& marker_names) {
            g.set_value(node, graph::make_value(animation_from_arrays(
                                  frames, frame_numbers, fps, marker_names, context(node))));
          },
          py::arg("node"), py::arg("frames"), py::arg("frame_numbers"), py::arg("fps"),
          py::arg("marker_names"))
      .def(
          "set_markers",
          [](ModuleGraph& g, const std::string& node, const py::sequence& markers,
             const std::vector<std::string>& region_names, const std::vector<int>& vertex_region) {
            g.set_value(node, graph::make_value(markers_from_python(markers, region_names,
                                                                    vertex_region, context(node))));
          },
          py::arg("node"), py::arg("markers"), py::arg("region_names"), py::arg("vertex_region"));

  m.def(
      "read_obj",
      [](const std::string& path) { return value_to_python(*graph::make_value(read_obj(path))); },
      py::arg("path"), "An OBJ mesh as {vertices, face_sizes, face_vertices}.");
  m.def(
      "read_rig",
      [](const std::string& path) { return value_to_python(*graph::make_value(read_rig(path))); },
      py::arg("path"),
      "A rig (folder of OBJs, glTF, FBX) as {vertices, face_sizes, face_vertices, shape_names, "
      "deltas}.");
  m.def(
      "read_weights_csv",
      [](const std::string& path) {
        return value_to_python(*graph::make_value(read_weights_csv(path)));
      },
      py::arg("path"), "A weights CSV as {shape_names, frame_numbers, weights}.");
  m.def(
      "read_markers",
      [](const std::string& markers, const std::string& regions) {
        nodes::CaseMarkers m;
        m.markers = read_markers_json(markers);
        if (!regions.empty()) m.regions = read_regions_json(regions);
        return value_to_python(*graph::make_value(std::move(m)));
      },
      py::arg("markers"), py::arg("regions") = "",
      "markers.json (and regions.json) as {markers: [(name, source, target, region)], "
      "region_names, vertex_region}.");
}

}  // namespace fg::python
