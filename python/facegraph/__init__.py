"""facegraph from Python: load a preset, set its exposed parameters, feed a rig, an animation
and markers as numpy arrays, evaluate with progress and cancellation, read the outputs.

    import facegraph
    g = facegraph.Graph.load("samples/supplemental_retarget.json")
    g.set("strategy", "greedy")
    g.set_case(source_neutral=..., source_animation=..., target_rig=..., markers=...)
    result = g.retarget(progress=lambda fraction, node: print(fraction, node))
    result.weights["weights"]      # F×K float64, columns result.weights["shape_names"]

Arrays: V vertices, K shapes, F frames. Positions are float64 V×3 (anything numpy can convert).
Faces are either a sequence of vertex-index sequences or `face_sizes` (one corner count per
face) plus `face_vertices` (every face's corners, face after face), as Blender stores them.
"""

from dataclasses import dataclass
from typing import Callable, Optional, Sequence

import numpy as np

from . import _facegraph
from ._facegraph import CancelToken, InputError, read_markers, read_obj, read_rig, read_weights_csv

__all__ = [
    "Cancelled",
    "CancelToken",
    "EvaluationError",
    "Graph",
    "InputError",
    "Param",
    "Retarget",
    "markers_from_groups",
    "read_markers",
    "read_obj",
    "read_rig",
    "read_weights_csv",
]


class EvaluationError(RuntimeError):
    """A node failed. `node` is where the failure started, `cause` its own message, `output` the
    requested "Node.port"; str(error) is the engine's "Node.port: message"."""

    def __init__(self, message: str, node: str, cause: str, output: str):
        super().__init__(message)
        self.node = node
        self.cause = cause
        self.output = output


class Cancelled(RuntimeError):
    """The evaluation was cancelled (token, progress callback returning False, or Ctrl-C)."""


@dataclass
class Param:
    """An exposed parameter of a preset. kind: bool, int, double, string, path, enum, doubles."""

    name: str
    kind: str
    value: object
    default: object
    doc: str
    min: Optional[float]
    max: Optional[float]
    choices: list
    node: str
    param: str


@dataclass
class Retarget:
    """What a retargeting preset produces. weights / base_weights: {shape_names, frame_numbers,
    weights (F×K)}; rig: the target with the supplemental shapes appended {vertices, face_sizes,
    face_vertices, shape_names, deltas (K×V×3)}; report: the error report (report.json as a
    dict)."""

    weights: dict
    base_weights: Optional[dict]
    rig: dict
    report: dict

    def added_shapes(self) -> list:
        """Names of the supplemental shapes."""
        return [s["name"] for s in self.report.get("added_shapes", [])]


def _face_arrays(faces, face_sizes, face_vertices):
    if faces is not None:
        if face_sizes is not None or face_vertices is not None:
            raise ValueError("give either faces or face_sizes + face_vertices, not both")
        if isinstance(faces, np.ndarray) and faces.ndim == 2:
            return np.full(len(faces), faces.shape[1], np.int32), faces.reshape(-1)
        face_sizes = [len(f) for f in faces]
        face_vertices = [v for f in faces for v in f]
    if face_sizes is None or face_vertices is None:
        raise ValueError("faces are missing: give faces, or face_sizes and face_vertices")
    return np.asarray(face_sizes, np.int32), np.asarray(face_vertices, np.int32)


def markers_from_groups(upper: Sequence[int], lower: Sequence[int],
                        source_upper: Optional[Sequence[int]] = None,
                        source_lower: Optional[Sequence[int]] = None) -> list:
    """Markers from vertex index lists of the target's upper and lower face (e.g. Blender vertex
    groups). The source vertex of each is the same index, or, when the source has its own lists,
    the source index at the same position (both lists in increasing vertex order)."""
    markers = []
    for region, target, source in (("upper", upper, source_upper), ("lower", lower, source_lower)):
        target = sorted(int(v) for v in target)
        source = target if source is None else sorted(int(v) for v in source)
        if len(source) != len(target):
            raise ValueError(f"marker group '{region}': {len(target)} target vertices but "
                             f"{len(source)} source vertices")
        markers += [(f"{region}_{t}", s, t, region) for s, t in zip(source, target)]
    return markers


class Graph:
    """A preset ready to evaluate. Editing from another thread cancels a running evaluation;
    results of unchanged nodes stay cached between evaluations."""

    def __init__(self, native: "_facegraph.Graph"):
        self._g = native
        # Roles of the retargeting presets' Load nodes, found by type before set_case replaces
        # them by Input nodes.
        self._roles = {}
        for name, node_type in native.nodes():
            if node_type == "Load Animation":
                role = "truth" if native.param(name, "optional") else "source_animation"
            elif node_type == "Open Sequence":  # the presets' truth, read frame by frame
                role = "truth"
            else:
                role = {"Load Mesh": "source_neutral", "Load Rig": "target_rig",
                        "Load Markers": "markers"}.get(node_type)
            if role and role not in self._roles:
                self._roles[role] = name

    @classmethod
    def load(cls, preset_path: str, threads: int = 0) -> "Graph":
        """Loads a preset (threads: 0 uses every core). Raises InputError naming the file."""
        return cls(_facegraph.Graph(str(preset_path), threads))

    # --- parameters ---
    def exposed(self) -> list:
        return [Param(**p) for p in self._g.exposed()]

    def get(self, name: str):
        return self._g.get(name)

    def set(self, name: str, value) -> None:
        """Sets an exposed parameter: a value of its kind, or text as `facegraph run --set`."""
        self._g.set(name, value)

    def nodes(self) -> list:
        """[(name, type)] in preset order."""
        return self._g.nodes()

    def source(self, input_plug: str) -> Optional[str]:
        """The "Node.port" wired into `input_plug`, or None."""
        return self._g.source(input_plug)

    def node_for(self, role: str) -> str:
        """The node of a retargeting preset that reads `role` (source_neutral, source_animation,
        target_rig, markers, truth)."""
        if role not in self._roles:
            raise InputError(f"the preset has no node for {role} (nodes: {self.nodes()})")
        return self._roles[role]

    # --- values from memory, in place of the preset's files ---
    def set_mesh(self, node: str, vertices, faces=None, face_sizes=None, face_vertices=None):
        sizes, corners = _face_arrays(faces, face_sizes, face_vertices)
        self._g.set_mesh(node, vertices, sizes, corners)

    def set_rig(self, node: str, neutral, shape_names: Sequence[str], shapes=None, deltas=None,
                faces=None, face_sizes=None, face_vertices=None):
        """shapes: K×V×3 absolute positions, or deltas: K×V×3 offsets from the neutral."""
        if (shapes is None) == (deltas is None):
            raise ValueError("give exactly one of shapes (absolute) or deltas")
        sizes, corners = _face_arrays(faces, face_sizes, face_vertices)
        values = np.asarray(shapes if shapes is not None else deltas, np.float64)
        if values.ndim < 3:  # flat, as Blender's foreach_get gives them
            values = values.reshape(len(shape_names), -1, 3)
        self._g.set_rig(node, neutral, sizes, corners, list(shape_names), values,
                        shapes is not None)

    def set_animation(self, node: str, frames, frame_numbers: Optional[Sequence[int]] = None,
                      fps: float = 30.0, marker_names: Optional[Sequence[str]] = None):
        """frames: F×V×3 full meshes, or F×M×3 marker positions with marker_names (M)."""
        self._g.set_animation(node, frames, list(frame_numbers or []), float(fps),
                              list(marker_names or []))

    def set_markers(self, node: str, markers: Sequence, region_names: Sequence[str] = (),
                    vertex_region: Sequence[int] = ()):
        """markers: (name, source_vertex, target_vertex, region) tuples (a str source names a
        mocap marker); vertex_region: a region index per target vertex, or empty (each vertex
        then takes its nearest marker's region)."""
        self._g.set_markers(node, [tuple(m) for m in markers], list(region_names),
                            [int(r) for r in vertex_region])

    def set_case(self, *, target_rig: dict, source_animation: dict, markers: Sequence,
                 source_neutral: Optional[dict] = None, region_names: Sequence[str] = (),
                 vertex_region: Sequence[int] = (), truth: Optional[dict] = None):
        """Feeds a whole retargeting case to the preset's Load nodes.
        target_rig: {vertices, faces | face_sizes + face_vertices, shape_names, shapes | deltas};
        source_animation: {frames, frame_numbers?, fps?, marker_names?} (marker_names: a mocap
        capture, frames F×M×3); source_neutral: {vertices, faces...};
        truth: ground-truth target frames {frames, frame_numbers?} or None (none)."""
        def faces(d):
            return {k: d.get(k) for k in ("faces", "face_sizes", "face_vertices")}

        self.set_rig(self.node_for("target_rig"), target_rig["vertices"],
                     target_rig["shape_names"], shapes=target_rig.get("shapes"),
                     deltas=target_rig.get("deltas"), **faces(target_rig))
        self.set_animation(self.node_for("source_animation"), source_animation["frames"],
                           source_animation.get("frame_numbers"), source_animation.get("fps", 30.0),
                           source_animation.get("marker_names"))
        if source_neutral is not None:
            self.set_mesh(self.node_for("source_neutral"), source_neutral["vertices"],
                          **faces(source_neutral))
        self.set_markers(self.node_for("markers"), markers, region_names, vertex_region)
        truth_node = self._roles.get("truth")
        if truth_node and truth is not None:
            self.set_animation(truth_node, truth["frames"], truth.get("frame_numbers"),
                               truth.get("fps", 30.0))
        elif truth_node and dict(self.nodes())[truth_node] != "Input":
            self._g.set_param(truth_node, "path", "")  # the preset's file is another case's

    # --- evaluation ---
    def evaluate(self, outputs: Sequence[str],
                 progress: Optional[Callable[[float, str], Optional[bool]]] = None,
                 cancel: Optional[CancelToken] = None, interval: float = 0.05) -> dict:
        """Evaluates "Node.port" outputs; returns {output: value}. The GIL is released while
        nodes run; progress(fraction, node) is called on this thread every `interval` seconds
        and may return False to cancel. Raises EvaluationError naming the failing node, or
        Cancelled."""
        outputs = list(outputs)
        results = self._g.evaluate(outputs, progress, cancel or CancelToken(), interval)
        values = {}
        for output, r in zip(outputs, results):
            if r["cancelled"]:
                raise Cancelled(f"evaluation of {output} cancelled")
            if r["error"]:
                raise EvaluationError(r["error"], r["failed_node"], r["cause"], output)
            values[output] = r["value"]
        return values

    def retarget(self, progress=None, cancel: Optional[CancelToken] = None,
                 report_node: Optional[str] = None) -> Retarget:
        """Evaluates what the preset's Error Report node sees: final weights, the target rig with
        the supplemental shapes, base weights and the report. A preset with a Choose Retarget
        node (the mocap preset) gives the retarget it keeps."""
        if report_node is None:
            chosen = [n for n, t in self.nodes() if t == "Choose Retarget"]
            if chosen:
                ports = {"weights": "weights", "base_weights": "base_weights", "rig": "target",
                         "report": "report"}
                values = self.evaluate([f"{chosen[0]}.{p}" for p in ports.values()],
                                       progress=progress, cancel=cancel)
                return Retarget(**{k: values[f"{chosen[0]}.{p}"] for k, p in ports.items()})
            reports = [n for n, t in self.nodes() if t == "Error Report"]
            if not reports:
                raise InputError("the preset has no Error Report node")
            report_node = reports[0]
        plugs = {"weights": self.source(f"{report_node}.weights"),
                 "rig": self.source(f"{report_node}.target"),
                 "base_weights": self.source(f"{report_node}.base_weights"),
                 "report": f"{report_node}.report"}
        wanted = [p for p in plugs.values() if p]
        values = self.evaluate(wanted, progress=progress, cancel=cancel)
        return Retarget(**{k: values.get(p) for k, p in plugs.items()})

    def cancel(self) -> None:
        """Cancels running evaluations of this graph (from any thread)."""
        self._g.cancel()
