"""Shared by the Blender test scripts: arguments after Blender's `--`, failing loudly, installing
the add-on zip, the sample and its `facegraph run` reference, the scene built from the sample, and
the comparison of the add-on's result with the reference."""

import argparse
import os
import subprocess
import sys

import addon_utils
import bpy
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PRESET = os.path.join(ROOT, "samples", "supplemental_retarget.json")


def script_args(*names):
    """The --NAME VALUE options after Blender's own `--`."""
    parser = argparse.ArgumentParser()
    for name in names:
        parser.add_argument(f"--{name}", required=True)
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return parser.parse_args(argv)


def check(condition, message):
    """An assertion that survives python -O and says what differed."""
    if not condition:
        raise AssertionError(message)


def new_mesh_object(name, vertices, face_sizes, face_vertices):
    """A mesh object linked to the scene, vertices V×3, faces as facegraph gives them."""
    mesh = bpy.data.meshes.new(name)
    vertices = np.asarray(vertices, np.float32).reshape(-1, 3)
    face_sizes = np.asarray(face_sizes, np.int32)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.ravel())
    mesh.loops.add(len(face_vertices))
    mesh.loops.foreach_set("vertex_index", np.asarray(face_vertices, np.int32))
    mesh.polygons.add(len(face_sizes))
    mesh.polygons.foreach_set("loop_start", np.concatenate([[0], np.cumsum(face_sizes)[:-1]]))
    mesh.polygons.foreach_set("loop_total", face_sizes)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_shape_key(obj, name, positions):
    block = obj.shape_key_add(name=name, from_mix=False)
    block.data.foreach_set("co", np.asarray(positions, np.float32).ravel())
    return block


def key_positions(block):
    flat = np.empty(len(block.data) * 3, np.float32)
    block.data.foreach_get("co", flat)
    return flat.reshape(-1, 3).astype(np.float64)


def install_addon(zip_path):
    """Installs and enables the zip (into BLENDER_USER_SCRIPTS); returns the add-on module."""
    bpy.ops.preferences.addon_install(filepath=os.path.abspath(zip_path), overwrite=True)
    bpy.ops.preferences.addon_enable(module="facegraph_blender")
    check(addon_utils.check("facegraph_blender")[1], "the add-on did not enable")
    import facegraph_blender

    check(facegraph_blender.__file__.startswith(bpy.utils.user_resource("SCRIPTS")),
          f"the add-on loaded from {facegraph_blender.__file__}, not the installed zip")
    return facegraph_blender


def reference_run(facegraph, frames, tmp):
    """A sample of `frames` frames in tmp/sample and `facegraph run` of it in tmp/reference,
    with what the scene carries: markers, no regions file (regions then follow the nearest
    marker, as with vertex groups), no ground truth. Returns both folders."""
    sample, out = os.path.join(tmp, "sample"), os.path.join(tmp, "reference")
    subprocess.run([facegraph, "sample", "--out", sample, "--frames", str(frames)], check=True,
                   stdout=subprocess.DEVNULL)
    sets = {"source_neutral": "source/neutral.obj", "source_animation": "source/frames",
            "target_rig": "target", "markers": "markers.json"}
    args = [facegraph, "run", PRESET, "--out", out, "--quiet", "--set", "regions=",
            "--set", "truth="]
    for name, rel in sets.items():
        args += ["--set", f"{name}={os.path.join(sample, rel)}"]
    subprocess.run(args, check=True)
    return sample, out


def build_scene(fg, sample, frames):
    """Target (rig as shape keys, marker vertex groups) and Source (a shape key per frame, keyed
    by an action) from the sample; the scene's frame range 1..frames."""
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


def assert_matches_reference(fg, target, base_names, out, frames):
    """The target's shape keys and weights action against what reference_run wrote."""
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


