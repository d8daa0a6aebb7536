"""Finding the compiled facegraph module, and one retargeting run: inputs gathered from the scene
on the main thread, the evaluation on a worker thread (the module releases the GIL), the result
applied on the main thread again."""

import importlib
import os
import sys
import threading

from . import scene_io

ADDON_DIR = os.path.dirname(os.path.abspath(__file__))
PRESET_DIR = os.path.join(ADDON_DIR, "presets")
DEFAULT_PRESET = os.path.join(PRESET_DIR, "supplemental_retarget.json")


def facegraph_module(module_path: str = ""):
    """The `facegraph` package: from `module_path` (a folder holding facegraph/, e.g.
    BUILD/python) when given, else the copy bundled in the add-on zip, else sys.path."""
    if module_path:
        folder = os.path.abspath(bpy_path(module_path))
        if not os.path.isdir(os.path.join(folder, "facegraph")):
            raise ImportError(f"facegraph module path '{folder}' holds no facegraph/ package")
        if folder not in sys.path:
            sys.path.insert(0, folder)
        return importlib.import_module("facegraph")
    if os.path.isdir(os.path.join(ADDON_DIR, "facegraph")):
        return importlib.import_module(__package__ + ".facegraph")
    return importlib.import_module("facegraph")


def bpy_path(path: str) -> str:
    """Blender's '//' relative paths made absolute."""
    import bpy

    return bpy.path.abspath(path)


def preferences(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon else None


def module_for(context):
    prefs = preferences(context)
    return facegraph_module(prefs.module_path if prefs else "")


class RetargetJob:
    """One Run. start() (or run()) after construction; construction reads the scene."""

    def __init__(self, context):
        settings = context.scene.facegraph
        self.fg = module_for(context)
        self.target = settings.target_object
        if self.target is None:
            raise ValueError("choose a target object (with shape keys)")
        self.action_name = f"{self.target.name}_facegraph"
        self.graph = self.fg.Graph.load(bpy_path(settings.preset or DEFAULT_PRESET))
        for item in settings.params:
            self.graph.set(item.name, item.value())
        self.graph.set_case(**self._case(context, settings))
        self.token = self.fg.CancelToken()
        self.fraction, self.node = 0.0, ""
        self.result, self.error = None, None
        self._thread = None

    def _case(self, context, settings):
        scene = context.scene
        if settings.source_mode == "OBJECT":
            source = settings.source_object
            if source is None or source.type != "MESH":
                raise ValueError("choose a source mesh object (shape keys and an action)")
            frame_numbers = list(range(scene.frame_start, scene.frame_end + 1))
            frames = scene_io.object_animation(context, source, frame_numbers)
            neutral = scene_io.source_neutral(source)
        else:
            if settings.source_collection is None:
                raise ValueError("choose the collection holding the source mesh sequence")
            frames = scene_io.sequence_animation(settings.source_collection)
            frame_numbers = list(range(scene.frame_start, scene.frame_start + len(frames)))
            source = settings.source_neutral or \
                scene_io.sequence_objects(settings.source_collection)[0]
            neutral = scene_io.source_neutral(source)
        fps = scene.render.fps / scene.render.fps_base
        return dict(
            target_rig=scene_io.target_rig(self.target),
            source_neutral=neutral,
            source_animation={"frames": frames, "frame_numbers": frame_numbers, "fps": fps},
            markers=scene_io.markers(self.target, source, settings.upper_group,
                                     settings.lower_group, self.fg.markers_from_groups))

    def _progress(self, fraction, node):
        self.fraction, self.node = fraction, node

    def run(self):
        """The evaluation on the calling thread; exceptions land in self.error."""
        try:
            self.result = self.graph.retarget(progress=self._progress, cancel=self.token)
        except Exception as e:  # reported by the operator
            self.error = e

    def start(self):
        self._thread = threading.Thread(target=self.run, name="facegraph", daemon=True)
        self._thread.start()

    @property
    def done(self) -> bool:
        return self._thread is None or not self._thread.is_alive()

    def cancel(self):
        self.token.cancel()

    @property
    def cancelled(self) -> bool:
        return isinstance(self.error, self.fg.Cancelled)

    def apply(self, context):
        """Adds the shapes and the action; stores the report for the panel."""
        scene_io.apply_result(self.target, self.result, self.action_name)
        context.scene.facegraph.report = report_text(self.result)


def report_text(result) -> str:
    """The panel's error report: a few lines of the summary."""
    s = result.report["summary"]
    lines = [f"frames: {s['frames']}, problematic: {len(s['problematic_frames'])}",
             f"marker RMS base: mean {s['marker_rms_base']['mean']:.4g}, "
             f"worst {s['marker_rms_base']['worst']:.4g} @f{s['marker_rms_base']['worst_frame']}",
             f"marker RMS final: mean {s['marker_rms_final']['mean']:.4g}, "
             f"worst {s['marker_rms_final']['worst']:.4g} @f{s['marker_rms_final']['worst_frame']}",
             f"shapes: {s['shapes_base']} + {s['shapes_added']} added"]
    lines += [f"  {name}" for name in result.added_shapes()]
    return "\n".join(lines)
