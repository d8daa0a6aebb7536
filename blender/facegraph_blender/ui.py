"""Properties, preferences, operators and the sidebar panel."""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       IntProperty, PointerProperty, StringProperty)

from . import engine

_enum_items = {}  # Blender keeps only references to dynamic enum items: hold them here


def _choices(item, _context):
    if item.choices not in _enum_items:
        _enum_items[item.choices] = [(c, c, "") for c in item.choices.split("\n") if c]
    return _enum_items[item.choices]


class FacegraphParam(bpy.types.PropertyGroup):
    """One exposed parameter of the preset (its value in the field of its kind)."""

    kind: StringProperty()
    doc: StringProperty()
    choices: StringProperty()
    bool_value: BoolProperty()
    int_value: IntProperty()
    float_value: FloatProperty(precision=6)
    string_value: StringProperty()
    enum_value: EnumProperty(items=_choices)
    exact: StringProperty()  # the preset's double: FloatProperty keeps only single precision

    def value(self):
        if self.kind == "double":
            exact = float(self.exact)
            unchanged = abs(self.float_value - exact) <= 1e-6 * max(1.0, abs(exact))
            return exact if unchanged else self.float_value
        return getattr(self, self.field())

    def field(self):
        return {"bool": "bool_value", "int": "int_value", "double": "float_value",
                "enum": "enum_value"}.get(self.kind, "string_value")


def _is_mesh(_settings, obj):
    return obj.type == "MESH"


class FacegraphSettings(bpy.types.PropertyGroup):
    source_mode: EnumProperty(
        name="Source", items=[("OBJECT", "Shape keys + action", "an animated mesh object"),
                              ("SEQUENCE", "Mesh sequence", "a collection, one mesh per frame")])
    source_object: PointerProperty(name="Source", type=bpy.types.Object, poll=_is_mesh)
    source_collection: PointerProperty(name="Frames", type=bpy.types.Collection)
    source_neutral: PointerProperty(name="Neutral", type=bpy.types.Object, poll=_is_mesh,
                                    description="rest pose of the sequence (default: first frame)")
    target_object: PointerProperty(name="Target", type=bpy.types.Object, poll=_is_mesh,
                                   description="the rig: a mesh with shape keys")
    upper_group: StringProperty(name="Upper markers", default="upper",
                                description="target vertex group of the upper-face markers")
    lower_group: StringProperty(name="Lower markers", default="lower",
                                description="target vertex group of the lower-face markers")
    preset: StringProperty(name="Preset", subtype="FILE_PATH", default="",
                           description="graph preset (empty: the supplemental retarget preset)")
    loaded_preset: StringProperty()
    params: CollectionProperty(type=FacegraphParam)
    report: StringProperty()


class FacegraphPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    module_path: StringProperty(
        name="Module folder", subtype="DIR_PATH",
        description="folder holding the facegraph/ package (e.g. BUILD/python); empty uses the "
                    "copy inside the add-on")

    def draw(self, _context):
        self.layout.prop(self, "module_path")


def load_preset_params(context):
    """Fills the panel's parameters from the preset's exposed ones (not its file paths: the
    scene gives those inputs)."""
    settings = context.scene.facegraph
    path = engine.bpy_path(settings.preset or engine.DEFAULT_PRESET)
    graph = engine.module_for(context).Graph.load(path)
    settings.params.clear()
    for p in graph.exposed():
        if p.kind == "path":
            continue
        item = settings.params.add()
        item.name, item.kind, item.doc = p.name, p.kind, p.doc
        if p.kind == "enum":
            item.choices = "\n".join(p.choices)
        if p.kind in ("bool", "int", "double", "enum"):
            setattr(item, item.field(), p.value)
            item.exact = repr(p.value)
        else:
            item.string_value = str(p.value)
    settings.loaded_preset = settings.preset


class FACEGRAPH_OT_load_preset(bpy.types.Operator):
    """Read the preset's exposed parameters into the panel"""

    bl_idname = "facegraph.load_preset"
    bl_label = "Load Preset Parameters"

    def execute(self, context):
        try:
            load_preset_params(context)
        except Exception as e:
            self.report({"ERROR"}, f"facegraph: {e}")
            return {"CANCELLED"}
        return {"FINISHED"}


class FACEGRAPH_OT_run(bpy.types.Operator):
    """Retarget the source onto the target: add the supplemental shape keys and bake the weights
    into an action (one undo step; Esc cancels)"""

    bl_idname = "facegraph.run"
    bl_label = "Run"
    bl_options = {"REGISTER", "UNDO"}

    def _prepare(self, context):
        settings = context.scene.facegraph
        if settings.loaded_preset != settings.preset or not settings.params:
            load_preset_params(context)
        return engine.RetargetJob(context)

    def _finish(self, context, job):
        if job.error is not None:
            self.report({"WARNING"} if job.cancelled else {"ERROR"}, f"facegraph: {job.error}")
            return {"CANCELLED"}
        job.apply(context)
        self.report({"INFO"}, f"facegraph: added {len(job.result.added_shapes())} shapes, "
                              f"action {job.action_name}")
        return {"FINISHED"}

    def execute(self, context):
        """Blocking run (scripts, background mode)."""
        try:
            job = self._prepare(context)
        except Exception as e:
            self.report({"ERROR"}, f"facegraph: {e}")
            return {"CANCELLED"}
        job.run()
        return self._finish(context, job)

    def invoke(self, context, _event):
        try:
            self._job = self._prepare(context)
        except Exception as e:
            self.report({"ERROR"}, f"facegraph: {e}")
            return {"CANCELLED"}
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        self._job.start()
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC" and event.value == "PRESS":
            job.cancel()
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        percent = int(100 * job.fraction)
        context.window_manager.progress_update(percent)
        context.workspace.status_text_set(
            f"facegraph: {percent}% {job.node}   (Esc cancels)")
        if not job.done:
            return {"RUNNING_MODAL"}
        context.window_manager.event_timer_remove(self._timer)
        context.window_manager.progress_end()
        context.workspace.status_text_set(None)
        return self._finish(context, job)


class FACEGRAPH_PT_panel(bpy.types.Panel):
    bl_label = "Facegraph"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Facegraph"

    def draw(self, context):
        settings = context.scene.facegraph
        layout = self.layout
        layout.prop(settings, "source_mode")
        if settings.source_mode == "OBJECT":
            layout.prop(settings, "source_object")
        else:
            layout.prop(settings, "source_collection")
            layout.prop(settings, "source_neutral")
        layout.prop(settings, "target_object")
        for group in ("upper_group", "lower_group"):
            if settings.target_object:  # pick from the target's vertex groups
                layout.prop_search(settings, group, settings.target_object, "vertex_groups")
            else:
                layout.prop(settings, group)
        row = layout.row(align=True)
        row.prop(settings, "preset")
        row.operator("facegraph.load_preset", text="", icon="FILE_REFRESH")
        box = layout.box()
        for item in settings.params:
            box.prop(item, item.field(), text=item.name)
        layout.operator("facegraph.run", icon="PLAY")
        if settings.report:
            box = layout.box()
            for line in settings.report.split("\n"):
                box.label(text=line)


classes = (FacegraphParam, FacegraphSettings, FacegraphPreferences, FACEGRAPH_OT_load_preset,
           FACEGRAPH_OT_run, FACEGRAPH_PT_panel)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.facegraph = PointerProperty(type=FacegraphSettings)


def unregister():
    del bpy.types.Scene.facegraph
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
