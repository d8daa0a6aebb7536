"""The Blender add-on in real Blender, headless, on the procedural sample:

    blender -b --factory-startup --python-exit-code 1 --python tests/blender/addon_test.py -- \\
        --facegraph BUILD/cli/facegraph --zip BUILD/blender/facegraph_blender.zip --frames 12

installs and enables the zip, builds the scene (the target rig as shape keys with marker vertex
groups "upper" / "lower", the source as an object with one shape key per frame and an action),
runs the operator, and compares the shape keys, the action and vertex positions with what
`facegraph run samples/supplemental_retarget.json` writes for the same case. Then the threaded
path the modal operator uses (a second run replaces the shapes), the source as a mesh sequence,
and a cancelled run."""

import os
import shutil
import sys
import tempfile
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_from_sample import (assert_matches_reference, build_scene, check,  # noqa: E402
                               install_addon, new_mesh_object, reference_run,
                               script_args)

args = script_args("facegraph", "zip", "frames")
frames = int(args.frames)
tmp = tempfile.mkdtemp(prefix="facegraph_blender_")
start = time.time()
facegraph_blender = install_addon(args.zip)
fg = facegraph_blender.engine.facegraph_module()
sample, out = reference_run(args.facegraph, frames, tmp)

source, target, base_names = build_scene(fg, sample, frames)
settings = bpy.context.scene.facegraph
settings.source_mode = "OBJECT"
settings.source_object, settings.target_object = source, target
check(bpy.ops.facegraph.load_preset() == {"FINISHED"}, "loading the preset failed")
check({p.name for p in settings.params} >= {"strategy", "variance_kept", "max_new_shapes"},
      f"parameters {[p.name for p in settings.params]}")
check(bpy.ops.facegraph.run() == {"FINISHED"}, "the Run operator failed")
added = assert_matches_reference(fg, target, base_names, out, frames)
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
assert_matches_reference(fg, target, base_names, out, frames)

# The source as a mesh sequence (a collection, one mesh per frame) gives the same result.
frames_collection = bpy.data.collections.new("SourceFrames")
bpy.context.scene.collection.children.link(frames_collection)
for f in range(1, frames + 1):
    mesh = fg.read_obj(os.path.join(sample, "source", "frames", f"frame_{f:04d}.obj"))
    frames_collection.objects.link(new_mesh_object(f"frame_{f:04d}", mesh["vertices"],
                                                   mesh["face_sizes"], mesh["face_vertices"]))
settings.source_mode = "SEQUENCE"
settings.source_collection, settings.source_neutral = frames_collection, source
check(bpy.ops.facegraph.run() == {"FINISHED"}, "the Run operator failed on the mesh sequence")
assert_matches_reference(fg, target, base_names, out, frames)
settings.source_mode = "OBJECT"

job = facegraph_blender.engine.RetargetJob(bpy.context)
job.start()
job.cancel()
while not job.done:
    time.sleep(0.02)
check(job.cancelled, f"cancelled run ended with {job.error!r}")
shutil.rmtree(tmp)
print(f"addon_test: passed in {time.time() - start:.1f} s")
