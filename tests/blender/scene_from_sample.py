"""Shared by the Blender test scripts: arguments after Blender's `--`, failing loudly, and building
Blender meshes from facegraph's arrays."""

import argparse
import sys

import bpy
import numpy as np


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
