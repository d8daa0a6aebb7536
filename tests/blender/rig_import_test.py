"""Blender's own importers read the rigs facegraph exports (issues 5 and 19), headless:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/rig_import_test.py \\
        -- --facegraph BUILD/cli/facegraph --frames 12

runs `facegraph run samples/supplemental_retarget.json` on a procedural sample once, then imports
rig.glb (glTF importer) and rig.fbx (FBX importer) into fresh scenes and checks for each: the
shape key names and count, the weights action (one keyframe per frame, the values of
weights.csv) and a supplemental shape's vertex positions against rig/shapes/NAME.obj.
"""

import os
import shutil
import subprocess
import sys
import tempfile

import numpy

numpy.bool = bool  # Blender 3.4's glTF importer still uses numpy.bool, gone in numpy 1.24

import bpy  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_from_sample import check, key_positions, script_args  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PRESET = os.path.join(ROOT, "samples", "supplemental_retarget.json")


def read_obj_vertices(path):
    """The `v x y z` rows of an OBJ as V×3."""
    with open(path) as f:
        return numpy.array([[float(x) for x in line.split()[1:4]] for line in f
                            if line.startswith("v ")])


def read_weights_csv(path):
    """(shape names, frame numbers, F×K weights) of facegraph's weights CSV."""
    with open(path) as f:
        rows = [line.strip().split(",") for line in f if line.strip()]
    values = numpy.array([[float(x) for x in row] for row in rows[1:]])
    return rows[0][1:], values[:, 0].astype(int), values[:, 1:]


def check_rig(label, names, frame_numbers, weights, shape, want):
    """The one mesh with shape keys in the scene: names, keyframes and `shape`'s vertices."""
    faces = [o for o in bpy.context.scene.objects if o.type == "MESH" and o.data.shape_keys]
    check(len(faces) == 1, f"{label}: expected one mesh with shape keys, got "
                           f"{[o.name for o in faces]}")
    key = faces[0].data.shape_keys
    got = [b.name for b in key.key_blocks]
    check(len(got) == len(names) + 1, f"{label}: {len(got)} shape keys, expected {len(names)} + "
                                      "Basis")
    check(got[1:] == names, f"{label}: shape keys {got[1:]}, expected {names}")
    action = key.animation_data.action if key.animation_data else None
    check(action is not None, f"{label}: the import made no weights action")
    check(len(action.fcurves) == len(names),
          f"{label}: {len(action.fcurves)} fcurves for {len(names)} shapes")
    for k, name in enumerate(names):
        curve = action.fcurves.find(f'key_blocks["{name}"].value')
        check(curve is not None, f"{label}: no weights fcurve for {name}")
        points = curve.keyframe_points
        check(len(points) == len(frame_numbers),
              f"{label} {name}: {len(points)} keyframes, expected {len(frame_numbers)}")
        for i, point in enumerate(points):
            check(abs(point.co[0] - frame_numbers[i]) < 1e-3,
                  f"{label} {name} keyframe {i} at frame {point.co[0]}, expected "
                  f"{frame_numbers[i]}")
            check(abs(point.co[1] - weights[i, k]) < 1e-6,  # both files hold float32 weights
                  f"{label} {name} frame {frame_numbers[i]}: weight {point.co[1]}, "
                  f"csv {weights[i, k]}")
    have = key_positions(key.key_blocks[shape])
    check(have.shape == want.shape,
          f"{label} {shape}: {have.shape[0]} vertices, expected {want.shape[0]}")
    difference = float(numpy.abs(have - want).max())
    check(difference < 1e-5,
          f"{label} {shape}: vertices differ from rig/shapes/{shape}.obj by {difference}")
    return difference


args = script_args("facegraph", "frames")
frames = int(args.frames)
tmp = tempfile.mkdtemp(prefix="facegraph_rig_import_")
sample, out = os.path.join(tmp, "sample"), os.path.join(tmp, "run")
subprocess.run([args.facegraph, "sample", "--out", sample, "--frames", str(frames)], check=True,
               stdout=subprocess.DEVNULL)
sets = {"source_neutral": "source/neutral.obj", "source_animation": "source/frames",
        "target_rig": "target", "markers": "markers.json", "regions": "regions.json",
        "truth": "truth"}
command = [args.facegraph, "run", PRESET, "--out", out, "--quiet"]
for name, rel in sets.items():
    command += ["--set", f"{name}={os.path.join(sample, rel)}"]
subprocess.run(command, check=True)

names, frame_numbers, weights = read_weights_csv(os.path.join(out, "weights.csv"))
check(len(frame_numbers) == frames, f"weights.csv has {len(frame_numbers)} frames, not {frames}")
base = sorted(os.path.splitext(n)[0] for n in os.listdir(os.path.join(sample, "target", "shapes")))
added = [n for n in names if n not in base]
check(added, f"the sample should add supplemental shapes (shapes: {names})")
shape = added[0]
obj = read_obj_vertices(os.path.join(out, "rig", "shapes", f"{shape}.obj"))

# glTF is Y-up, Blender Z-up: the importer maps (x, y, z) to (x, -z, y). Positions are float32.
scene = bpy.context.scene
scene.render.fps, scene.render.fps_base = 30, 1.0  # the sample's rate: keyframes on frame numbers
check(bpy.ops.import_scene.gltf(filepath=os.path.join(out, "rig.glb")) == {"FINISHED"},
      "the glTF import failed")
gltf = check_rig("rig.glb", names, frame_numbers, weights, shape,
                 numpy.stack([obj[:, 0], -obj[:, 2], obj[:, 1]], axis=1))

# FBX: the importer keeps mesh coordinates as they are (the Y-up axes go on the object) and sets
# the scene rate from the file; anim_offset 0 puts a key at time frame / fps on that frame.
bpy.ops.wm.read_factory_settings(use_empty=True)
check(bpy.ops.import_scene.fbx(filepath=os.path.join(out, "rig.fbx"), anim_offset=0.0)
      == {"FINISHED"}, "the FBX import failed")
check(bpy.context.scene.render.fps == 30, f"rig.fbx: scene rate {bpy.context.scene.render.fps}")
fbx = check_rig("rig.fbx", names, frame_numbers, weights, shape, obj)
shutil.rmtree(tmp)
print(f"rig_import_test: {len(names)} shape keys ({len(added)} supplemental), {frames} keyframes "
      f"each, {shape} within {gltf:.1e} (glTF) and {fbx:.1e} (FBX) of the OBJ")
