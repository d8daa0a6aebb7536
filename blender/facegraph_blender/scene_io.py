"""Blender data <-> the arrays the facegraph module takes and returns. Everything here runs on
Blender's main thread (bpy is not thread-safe); only the evaluation itself runs elsewhere."""

import numpy as np

ADDED_KEYS_PROPERTY = "facegraph_added"  # on the target's Key: names of shapes a Run added


def vertex_positions(vertices_or_key_data) -> np.ndarray:
    """V×3 float64 from mesh.vertices or a shape key's data."""
    flat = np.empty(len(vertices_or_key_data) * 3, np.float32)
    vertices_or_key_data.foreach_get("co", flat)
    return flat.astype(np.float64).reshape(-1, 3)


def mesh_faces(mesh) -> dict:
    """{face_sizes, face_vertices} of a Blender mesh, faces in polygon order."""
    sizes = np.empty(len(mesh.polygons), np.int32)
    starts = np.empty(len(mesh.polygons), np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    mesh.polygons.foreach_get("loop_start", starts)
    loops = np.empty(len(mesh.loops), np.int32)
    mesh.loops.foreach_get("vertex_index", loops)
    if len(starts) and not np.all(np.diff(starts) > 0):  # loops not in polygon order
        loops = np.concatenate([loops[s:s + n] for s, n in zip(starts, sizes)])
    return {"face_sizes": sizes, "face_vertices": loops}


def addon_added_keys(key) -> set:
    return set(key.get(ADDED_KEYS_PROPERTY, [])) if key else set()


def target_rig(obj) -> dict:
    """The target as a rig: the basis shape key as neutral, every other key (except the ones a
    previous Run added) as an absolute shape."""
    key = obj.data.shape_keys
    if key is None or len(key.key_blocks) < 2:
        raise ValueError(f"target '{obj.name}' needs shape keys (a basis and at least one shape)")
    added = addon_added_keys(key)
    blocks = [b for b in key.key_blocks[1:] if b.name not in added]
    rig = {"vertices": vertex_positions(key.reference_key.data),
           "shape_names": [b.name for b in blocks],
           "shapes": np.stack([vertex_positions(b.data) for b in blocks])}
    rig.update(mesh_faces(obj.data))
    return rig


def group_vertices(obj, group_name: str):
    """Indices of the vertices in vertex group `group_name` (weight > 0), increasing; None when
    the object has no such group."""
    group = obj.vertex_groups.get(group_name)
    if group is None:
        return None
    index = group.index
    return [v.index for v in obj.data.vertices
            if any(g.group == index and g.weight > 0 for g in v.groups)]


def markers(target, source, upper: str, lower: str, markers_from_groups):
    """Markers from the target's vertex groups `upper` / `lower`; the source vertices are the
    source's groups of the same names when it has them, else the same indices."""
    groups = {}
    for name in (upper, lower):
        vertices = group_vertices(target, name)
        if not vertices:
            raise ValueError(f"target '{target.name}' has no vertex group '{name}' with vertices "
                             "(the markers of that face region)")
        groups[name] = vertices
    source_groups = {n: group_vertices(source, n) if source else None for n in (upper, lower)}
    if source is not None and None in source_groups.values():
        if len(source.data.vertices) != len(target.data.vertices):
            raise ValueError(f"source '{source.name}' has {len(source.data.vertices)} vertices, "
                             f"the target {len(target.data.vertices)}: give the source vertex "
                             f"groups '{upper}' and '{lower}' to pair the markers")
        source_groups = {upper: None, lower: None}
    return markers_from_groups(groups[upper], groups[lower], source_groups[upper],
                               source_groups[lower])


def object_animation(context, obj, frame_numbers) -> np.ndarray:
    """F×V×3: the evaluated mesh of `obj` (shape keys, action, drivers, modifiers) per frame."""
    scene = context.scene
    current = scene.frame_current
    frames = []
    try:
        for f in frame_numbers:
            scene.frame_set(f)
            evaluated = obj.evaluated_get(context.evaluated_depsgraph_get())
            mesh = evaluated.to_mesh()
            if len(mesh.vertices) != len(obj.data.vertices):
                raise ValueError(f"source '{obj.name}': its modifiers change the vertex count")
            frames.append(vertex_positions(mesh.vertices))
            evaluated.to_mesh_clear()
    finally:
        scene.frame_set(current)
    return np.stack(frames)


def sequence_objects(collection) -> list:
    """The frames of a mesh sequence: the collection's mesh objects in name order."""
    return sorted((o for o in collection.objects if o.type == "MESH"), key=lambda o: o.name)


def sequence_animation(collection) -> np.ndarray:
    """F×V×3 from a collection of meshes, one per frame in name order."""
    objects = sequence_objects(collection)
    if not objects:
        raise ValueError(f"collection '{collection.name}' holds no mesh objects")
    counts = {len(o.data.vertices) for o in objects}
    if len(counts) != 1:
        raise ValueError(f"collection '{collection.name}': the meshes differ in vertex count")
    return np.stack([vertex_positions(o.data.vertices) for o in objects])


def source_neutral(obj) -> dict:
    """The rest pose: the basis shape key, or the mesh itself."""
    key = obj.data.shape_keys
    vertices = vertex_positions(key.reference_key.data if key else obj.data.vertices)
    return dict(vertices=vertices, **mesh_faces(obj.data))


def apply_result(target, result, action_name: str):
    """Adds the supplemental shapes to `target` (replacing those of a previous Run) and bakes the
    weights into action `action_name` on its shape keys, one keyframe per frame."""
    import bpy

    key = target.data.shape_keys
    for name in addon_added_keys(key):
        block = key.key_blocks.get(name)
        if block is not None:
            target.shape_key_remove(block)
    rig = result.rig
    added = result.added_shapes()
    for name in added:
        k = rig["shape_names"].index(name)
        block = target.shape_key_add(name=name, from_mix=False)
        block.data.foreach_set("co", (rig["vertices"] + rig["deltas"][k]).astype(np.float32).ravel())
    key = target.data.shape_keys
    key[ADDED_KEYS_PROPERTY] = list(added)

    action = bpy.data.actions.get(action_name) or bpy.data.actions.new(action_name)
    action.fcurves.clear()
    weights = result.weights
    frames = np.asarray(weights["frame_numbers"], np.float64)
    for k, name in enumerate(weights["shape_names"]):
        curve = action.fcurves.new(data_path=f'key_blocks["{name}"].value', action_group="facegraph")
        curve.keyframe_points.add(len(frames))
        co = np.empty(2 * len(frames))
        co[0::2], co[1::2] = frames, weights["weights"][:, k]
        curve.keyframe_points.foreach_set("co", co)
        for point in curve.keyframe_points:
            point.interpolation = "LINEAR"
        curve.update()
    if key.animation_data is None:
        key.animation_data_create()
    key.animation_data.action = action
    return action
