"""The Run operator as a user starts it, in Blender with a window (under Xvfb):

    xvfb-run -a blender --factory-startup --python tests/blender/modal_test.py -- \\
        --facegraph BUILD/cli/facegraph \\
        --zip BUILD/blender/facegraph_blender.zip --frames 12

invokes the modal operator (the evaluation on a thread, progress in the status bar), checks the
result against `facegraph run`, draws the panel with the report, and undoes the run in one
step. Blender's event loop drives the steps
through a timer; the exit code is the verdict (Blender's --python-exit-code does not cover
timers). Cancelling is tested through the same job in addon_test.py: a simulated Esc
(window.event_simulate) did not reach modal handlers under Xvfb in Blender 3.4."""

import os
import shutil
import sys
import tempfile
import time
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scene_from_sample import (assert_matches_reference, build_scene, check,  # noqa: E402
                               install_addon, reference_run, script_args)

TIMEOUT = 300  # seconds for the whole test; a hang fails instead of blocking CI

args = script_args("facegraph", "zip", "frames")
frames = int(args.frames)
tmp = tempfile.mkdtemp(prefix="facegraph_modal_")
start = time.time()


def window_context():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    return bpy.context.temp_override(window=window, area=area)


def draw_panel(panel):
    """Opens the sidebar on the panel's tab and redraws the window: the panel must draw without
    an exception (Blender would only print it)."""
    original, outcomes = panel.draw, []

    def draw(self, context):
        try:
            original(self, context)
            outcomes.append(None)
        except Exception:
            outcomes.append(traceback.format_exc())
            raise

    # Blender 3.4 cannot switch sidebar tabs from Python: the panel visits the tab shown first.
    category = panel.bl_category
    bpy.utils.unregister_class(panel)
    panel.draw, panel.bl_category = draw, "Item"
    bpy.utils.register_class(panel)
    with window_context():
        bpy.context.area.spaces.active.show_region_ui = True
        bpy.ops.wm.redraw_timer(type="DRAW_WIN_SWAP", iterations=1)
    bpy.utils.unregister_class(panel)
    panel.draw, panel.bl_category = original, category
    bpy.utils.register_class(panel)
    check(outcomes, "the sidebar did not draw the facegraph panel")
    check(all(o is None for o in outcomes), f"the panel failed to draw:\n{outcomes}")


def added_keys():
    key = bpy.data.objects["Target"].data.shape_keys
    return list(key.get("facegraph_added", []))


def steps():
    """A generator of the test's steps; each yield waits for the event loop (a timer tick)."""
    facegraph_blender = install_addon(args.zip)
    fg = facegraph_blender.engine.facegraph_module()
    sample, out = reference_run(args.facegraph, frames, tmp)
    source, target, base_names = build_scene(fg, sample, frames)
    settings = bpy.context.scene.facegraph
    settings.source_object, settings.target_object = source, target
    with window_context():
        bpy.ops.ed.undo_push(message="facegraph test scene")
        check(bpy.ops.facegraph.run("INVOKE_DEFAULT") == {"RUNNING_MODAL"}, "Run is not modal")
    while not added_keys():
        yield
    assert_matches_reference(fg, bpy.data.objects["Target"], base_names, out, frames)
    check("marker RMS final" in bpy.context.scene.facegraph.report, "no report in the panel")
    draw_panel(facegraph_blender.ui.FACEGRAPH_PT_panel)

    with window_context():
        bpy.ops.ed.undo()
    key = bpy.data.objects["Target"].data.shape_keys
    check(not added_keys() and len(key.key_blocks) == len(base_names) + 1,
          f"one undo left shape keys {[b.name for b in key.key_blocks]}")
    check(key.animation_data is None or key.animation_data.action is None,
          "one undo left the weights action")

    print(f"modal_test: passed in {time.time() - start:.1f} s", flush=True)


runner = steps()


def tick():
    try:
        if time.time() - start > TIMEOUT:
            raise AssertionError(f"modal_test: no result within {TIMEOUT} s")
        next(runner)
        return 0.1
    except StopIteration:
        shutil.rmtree(tmp)
        os._exit(0)
    except BaseException:
        traceback.print_exc()
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(1)


bpy.app.timers.register(tick, first_interval=0.5)
