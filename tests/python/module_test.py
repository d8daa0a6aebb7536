"""The facegraph Python module under Debian's python3: the procedural sample fed from memory gives
what `facegraph run` writes for the same preset; progress, cancellation and errors.

    /usr/bin/python3 tests/python/module_test.py --facegraph BUILD/cli/facegraph
    (with PYTHONPATH=BUILD/python)
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np

import facegraph

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PRESET = os.path.join(ROOT, "samples", "supplemental_retarget.json")
MOCAP_PRESET = os.path.join(ROOT, "samples", "mocap_retarget.json")
FRAMES = 12
FACEGRAPH = None  # set from the command line


def make_sample(folder):
    subprocess.run([FACEGRAPH, "sample", "--out", folder, "--frames", str(FRAMES)], check=True,
                   stdout=subprocess.DEVNULL)


def run_cli(sample, out):
    """`facegraph run` of the preset on `sample`, without ground truth (the module run has none)."""
    sets = {"source_neutral": "source/neutral.obj", "source_animation": "source/frames",
            "target_rig": "target", "markers": "markers.json", "regions": "regions.json"}
    args = [FACEGRAPH, "run", PRESET, "--out", out, "--quiet", "--set", "truth="]
    for name, rel in sets.items():
        args += ["--set", f"{name}={os.path.join(sample, rel)}"]
    subprocess.run(args, check=True)


def case_from_files(sample):
    """The sample case as in-memory arrays (what a DCC would hand over)."""
    frames_dir = os.path.join(sample, "source", "frames")
    names = sorted(os.listdir(frames_dir))
    frames = np.stack([facegraph.read_obj(os.path.join(frames_dir, n))["vertices"] for n in names])
    rig = facegraph.read_rig(os.path.join(sample, "target"))
    markers = facegraph.read_markers(os.path.join(sample, "markers.json"),
                                     os.path.join(sample, "regions.json"))
    return dict(
        target_rig=rig,
        source_neutral=facegraph.read_obj(os.path.join(sample, "source", "neutral.obj")),
        source_animation={"frames": frames,
                          "frame_numbers": [int(n[6:10]) for n in names], "fps": 30.0},
        markers=markers["markers"], region_names=markers["region_names"],
        vertex_region=markers["vertex_region"])


class ModuleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="facegraph_python_")
        cls.sample = os.path.join(cls.tmp.name, "sample")
        make_sample(cls.sample)
        cls.case = case_from_files(cls.sample)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def loaded(self):
        g = facegraph.Graph.load(PRESET)
        g.set_case(**self.case)
        return g

    def test_exposed_parameters_and_errors_name_the_parameter(self):
        g = facegraph.Graph.load(PRESET)
        params = {p.name: p for p in g.exposed()}
        self.assertEqual(params["strategy"].kind, "enum")
        self.assertIn("greedy", params["strategy"].choices)
        self.assertEqual(params["max_new_shapes"].kind, "int")
        g.set("max_new_shapes", 3)
        self.assertEqual(g.get("max_new_shapes"), 3)
        g.set("tps_lambda", "0.25")  # text as --set takes it
        self.assertEqual(g.get("tps_lambda"), 0.25)
        with self.assertRaisesRegex(facegraph.InputError, "strategy"):
            g.set("strategy", "sideways")
        with self.assertRaisesRegex(facegraph.InputError, "no_such"):
            g.set("no_such", 1)
        with self.assertRaisesRegex(facegraph.InputError, "missing.json"):
            facegraph.Graph.load(os.path.join(self.tmp.name, "missing.json"))

    def test_in_memory_case_equals_facegraph_run(self):
        out = os.path.join(self.tmp.name, "cli")
        run_cli(self.sample, out)
        result = self.loaded().retarget()
        expected_weights = facegraph.read_weights_csv(os.path.join(out, "weights.csv"))
        self.assertEqual(result.weights["shape_names"], expected_weights["shape_names"])
        self.assertGreater(len(result.added_shapes()), 0, "the sample needs supplemental shapes")
        np.testing.assert_allclose(result.weights["weights"], expected_weights["weights"],
                                   atol=1e-6)  # the CSV keeps about 9 digits
        expected_rig = facegraph.read_rig(os.path.join(out, "rig"))
        self.assertEqual(result.rig["shape_names"], expected_rig["shape_names"])
        np.testing.assert_allclose(result.rig["deltas"], expected_rig["deltas"], atol=1e-6)
        self.assertEqual(result.report["summary"]["frames"], FRAMES)
        self.assertEqual(result.report["summary"]["shapes_added"], len(result.added_shapes()))

    def test_mocap_preset_keeps_the_better_head_stabilisation(self):
        """The sample seen by a mocap system (its markers only, the head turning): the mocap preset
        retargets it with rigid and with expression-aware head stabilisation and gives the one
        whose held-out markers fit better."""
        case = dict(self.case)
        del case["source_neutral"]
        markers = case["markers"]
        at_markers = case["source_animation"]["frames"][:, [m[1] for m in markers], :]
        angles = 0.2 * np.sin(0.3 * np.arange(len(at_markers)))
        turned = np.empty_like(at_markers)
        for f, a in enumerate(angles):  # about the vertical axis, then a drift
            c, s = np.cos(a), np.sin(a)
            turned[f] = at_markers[f] @ np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]]) + 0.01 * f
        case["source_animation"] = {"frames": turned, "fps": 30.0,
                                    "frame_numbers": case["source_animation"]["frame_numbers"],
                                    "marker_names": [m[0] for m in markers]}
        case["markers"] = [(name, name, target, region) for name, _, target, region in markers]
        g = facegraph.Graph.load(MOCAP_PRESET)
        g.set_case(**case)
        g.set("stable_markers", "nose_bridge,eye_corner_inner_L,eye_corner_inner_R,temple_L,temple_R")
        result = g.retarget()
        choice = result.report["choice"]
        held_out = {c["name"]: c["held_out_marker_rms_final"] for c in choice["candidates"]}
        self.assertEqual(list(held_out), ["rigid", "expression"])
        self.assertEqual(choice["chosen"], min(held_out, key=held_out.get))
        self.assertEqual(result.report["summary"]["held_out_marker_rms_final"]["mean"],
                         held_out[choice["chosen"]])
        self.assertEqual(result.weights["weights"].shape[0], FRAMES)

    def test_in_memory_truth_gives_the_surface_errors(self):
        """The presets' truth is read frame by frame from files (Open Sequence); frames from
        memory take the report's resident input instead, with the same figures."""
        out = os.path.join(self.tmp.name, "cli_truth")
        subprocess.run([FACEGRAPH, "retarget", self.sample, "--out", out, "--quiet"], check=True)
        truth_dir = os.path.join(self.sample, "truth")
        names = sorted(n for n in os.listdir(truth_dir) if n.endswith(".obj"))
        truth = {"frames": np.stack([facegraph.read_obj(os.path.join(truth_dir, n))["vertices"]
                                     for n in names]),
                 "frame_numbers": [int(n[6:10]) for n in names]}
        g = facegraph.Graph.load(PRESET)
        g.set_case(**self.case, truth=truth)
        summary = g.retarget().report["summary"]
        with open(os.path.join(out, "report.json")) as f:
            expected = json.load(f)["summary"]
        self.assertIn("surface_rms_final", summary)
        for key in ("surface_rms_base", "surface_rms_final"):
            for stat in expected[key]:
                if isinstance(expected[key][stat], float):
                    self.assertAlmostEqual(summary[key][stat], expected[key][stat], places=9)

    def test_progress_reaches_one_and_a_callback_can_cancel(self):
        g = self.loaded()
        seen = []
        g.retarget(progress=lambda fraction, node: seen.append(fraction), )
        self.assertEqual(seen[-1], 1.0)
        self.assertEqual(seen, sorted(seen))
        g.set("variance_kept", 0.9)  # dirties the analysis: the next run computes again
        with self.assertRaises(facegraph.Cancelled):
            g.retarget(progress=lambda fraction, node: False)

    def test_cancel_token_from_another_thread(self):
        g = self.loaded()
        token = facegraph.CancelToken()
        timer = threading.Timer(0.05, token.cancel)
        timer.start()
        with self.assertRaises(facegraph.Cancelled):
            g.retarget(cancel=token)
        timer.join()
        self.assertTrue(token.cancelled)

    def test_failing_node_raises_with_its_name(self):
        g = facegraph.Graph.load(PRESET)
        case = dict(self.case)
        case["markers"] = [(n, s, t + 100000, r) for n, s, t, r in case["markers"]]
        g.set_case(**case)
        with self.assertRaises(facegraph.EvaluationError) as caught:
            g.retarget()
        self.assertEqual(caught.exception.node, "Match")
        self.assertIn("Match", str(caught.exception))

    def test_bad_arrays_name_the_node(self):
        g = facegraph.Graph.load(PRESET)
        with self.assertRaisesRegex(facegraph.InputError, "SourceAnimation.*\\(F, V, 3\\)"):
            g.set_animation("SourceAnimation", np.zeros((4, 5)))
        with self.assertRaisesRegex(facegraph.InputError, "Match.*Rig"):
            rig = self.case["target_rig"]
            g.set_rig("Match", rig["vertices"], [], deltas=np.zeros((0, 0, 3)),
                      face_sizes=rig["face_sizes"], face_vertices=rig["face_vertices"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--facegraph", required=True, help="the facegraph executable")
    args, rest = parser.parse_known_args()
    FACEGRAPH = args.facegraph
    unittest.main(argv=[sys.argv[0]] + rest)
