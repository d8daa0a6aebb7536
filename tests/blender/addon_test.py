"""The Blender add-on in real Blender, headless, on the procedural sample:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/addon_test.py -- \\
        --facegraph BUILD/cli/facegraph --zip BUILD/blender/facegraph_blender.zip --frames 12

installs and enables the zip, builds the scene (the target rig as shape keys with marker vertex
groups "upper" / "lower", the source as an object with one shape key per frame and an action),
runs the operator, and compares the shape keys, the action and vertex positions with what
`facegraph run samples/supplemental_retarget.json` writes for the same case. Then the threaded
path the modal operator uses: a second run replaces the shapes, and a cancelled run changes
nothing."""

import os
import subprocess
import sys
import tempfile
import time

import addon_utils
import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_from_sample import (add_shape_key, check, key_positions, new_mesh_object,  # noqa: E402
                               script_args)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PRESET = os.path.join(ROOT, "samples", "supplemental_retarget.json")


def reference_run(facegraph, sample, out):
    """`facegraph run` on the sample, with what the scene carries: markers, no regions file
    (regions then follow the nearest marker, as with vertex groups), no ground truth."""
    sets = {"source_neutral": "source/neutral.obj", "source_animation": "source/frames",
            "target_rig": "target", "markers": "markers.json"}
    args = [facegraph, "run", PRESET, "--out", out, "--quiet", "--set", "regions=",
            "--set", "truth="]
    for name, rel in sets.items():
        args += ["--set", f"{name}={os.path.join(sample, rel)}"]
    subprocess.run(args, check=True)


def build_scene(fg, sample, frames):
    scene = bpy.context.scene
    rig = fg.read_rig(os.path.join(sample, "target"))
    target = new_mesh_object("Target", rig["vertices"], rig["face_sizes"], rig["face_vertices"])
    target.shape_key_add(name="Basis", from_mix=False)
    for name, delta in zip(rig["shape_names"], rig["deltas"]):
        add_shape_key(target, name, rig["vertices"] + delta)
    markers = fg.read_markers(os.path.join(sample, "markers.json"))["markers"]
    for region in ("upper", "lower"):
        group = target.vertex_groups.new(name=region)
        group.add([t for _, _, t, r in markers if r == region], 1.0, "REPLACE")

    neutral = fg.read_obj(os.path.join(sample, "source", "neutral.obj"))
    source = new_mesh_object("Source", neutral["vertices"], neutral["face_sizes"],
                             neutral["face_vertices"])
    source.shape_key_add(name="Basis", from_mix=False)
    key_names = []
    for f in range(1, frames + 1):
        frame = fg.read_obj(os.path.join(sample, "source", "frames", f"frame_{f:04d}.obj"))
        key_names.append(add_shape_key(source, f"frame_{f:04d}", frame["vertices"]).name)
    # Shape key k is fully on at frame k and off elsewhere, so the evaluated mesh is frame k.
    action = bpy.data.actions.new("SourceAction")
    for k, name in enumerate(key_names):
        curve = action.fcurves.new(data_path=f'key_blocks["{name}"].value')
        curve.keyframe_points.add(frames)
        co = np.empty(2 * frames)
        co[0::2] = np.arange(1, frames + 1)
        co[1::2] = (np.arange(frames) == k).astype(np.float64)
        curve.keyframe_points.foreach_set("co", co)
        for point in curve.keyframe_points:
            point.interpolation = "CONSTANT"
    source.data.shape_keys.animation_data_create()
    source.data.shape_keys.animation_data.action = action
    scene.frame_start, scene.frame_end = 1, frames
    return source, target, rig["shape_names"]


def assert_matches_reference(target, base_names, out, frames):
    expected_weights = fg.read_weights_csv(os.path.join(out, "weights.csv"))
    names = expected_weights["shape_names"]
    added = names[len(base_names):]
    check(len(added) > 0, "the sample should need supplemental shapes")
    key = target.data.shape_keys
    got = [b.name for b in key.key_blocks]
    check(got == ["Basis"] + names, f"shape keys {got}, expected Basis + {names}")
    check(list(key["facegraph_added"]) == added, f"added {list(key['facegraph_added'])}")

    action = key.animation_data.action
    check(action is not None and action.name == "Target_facegraph", "no weights action")
    check(len(action.fcurves) == len(names), f"{len(action.fcurves)} fcurves for {len(names)}")
    worst = 0.0
    for k, name in enumerate(names):
        curve = action.fcurves.find(f'key_blocks["{name}"].value')
        check(curve is not None, f"no fcurve for {name}")
        check(len(curve.keyframe_points) == frames,
              f"{name}: {len(curve.keyframe_points)} keyframes, expected {frames}")
        for i, point in enumerate(curve.keyframe_points):
            check(point.co[0] == expected_weights["frame_numbers"][i], f"{name} keyframe {i}")
            worst = max(worst, abs(point.co[1] - expected_weights["weights"][i, k]))
    # Blender keeps float32 positions; the reference read float64 OBJs.
    check(worst < 1e-5, f"weights differ from facegraph run by {worst}")

    expected_rig = fg.read_rig(os.path.join(out, "rig"))
    worst_vertex = 0.0
    for name in added:
        k = expected_rig["shape_names"].index(name)
        want = expected_rig["vertices"] + expected_rig["deltas"][k]
        have = key_positions(key.key_blocks[name])
        worst_vertex = max(worst_vertex, float(np.abs(have - want).max()))
        v = 4321  # one vertex, printed for the log
        print(f"addon_test: {name} vertex {v}: blender {have[v]}, facegraph run {want[v]}")
    check(worst_vertex < 1e-5, f"supplemental shape positions differ by {worst_vertex}")
    print(f"addon_test: {len(added)} shapes added, max weight difference {worst:.2e}, "
          f"max vertex difference {worst_vertex:.2e}")
    return added


args = script_args("facegraph", "zip", "frames")
frames = int(args.frames)
tmp = tempfile.mkdtemp(prefix="facegraph_blender_")
start = time.time()
bpy.ops.preferences.addon_install(filepath=os.path.abspath(args.zip), overwrite=True)
bpy.ops.preferences.addon_enable(module="facegraph_blender")
check(addon_utils.check("facegraph_blender")[1], "the add-on did not enable")
import facegraph_blender  # noqa: E402  (installed just now)

check(facegraph_blender.__file__.startswith(bpy.utils.user_resource("SCRIPTS")),
      f"the add-on loaded from {facegraph_blender.__file__}, not the installed zip")
fg = facegraph_blender.engine.facegraph_module()
sample, out = os.path.join(tmp, "sample"), os.path.join(tmp, "reference")
subprocess.run([args.facegraph, "sample", "--out", sample, "--frames", str(frames)], check=True,
               stdout=subprocess.DEVNULL)
reference_run(args.facegraph, sample, out)

source, target, base_names = build_scene(fg, sample, frames)
settings = bpy.context.scene.facegraph
settings.source_mode = "OBJECT"
settings.source_object, settings.target_object = source, target
check(bpy.ops.facegraph.load_preset() == {"FINISHED"}, "loading the preset failed")
check({p.name for p in settings.params} >= {"strategy", "variance_kept", "max_new_shapes"},
      f"parameters {[p.name for p in settings.params]}")
check(bpy.ops.facegraph.run() == {"FINISHED"}, "the Run operator failed")
added = assert_matches_reference(target, base_names, out, frames)
check("marker RMS final" in settings.report, f"report: {settings.report!r}")

# The modal operator's path: the evaluation on a thread, polled. A second run replaces the
# shapes of the first instead of adding more.
job = facegraph_blender.engine.RetargetJob(bpy.context)
job.start()
while not job.done:
    time.sleep(0.02)
check(job.error is None, f"threaded run failed: {job.error}")
check(job.fraction == 1.0, f"progress ended at {job.fraction}")
job.apply(bpy.context)
assert_matches_reference(target, base_names, out, frames)

job = facegraph_blender.engine.RetargetJob(bpy.context)
job.start()
job.cancel()
while not job.done:
    time.sleep(0.02)
check(job.cancelled, f"cancelled run ended with {job.error!r}")
print(f"addon_test: passed in {time.time() - start:.1f} s")
