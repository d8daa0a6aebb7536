#!/usr/bin/python3
"""Shaded preview of OBJ meshes, tiled side by side into one PNG (numpy + stdlib zlib only).

A tool for looking at the sample faces, e.g.
  /usr/bin/python3 samples/render_preview.py out.png case/source/neutral.obj case/target/neutral.obj
  /usr/bin/python3 samples/render_preview.py --view side out.png case/target/shapes/jawOpen.obj
Views: front, side (from the character's left), three-quarter. Back faces are drawn darker.
"""
import argparse
import struct
import sys
import zlib

import numpy as np


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                faces.append([int(p.split("/")[0]) - 1 for p in parts[1:]])
    triangles = [(f[0], f[k], f[k + 1]) for f in faces for k in range(1, len(f) - 1)]
    return np.array(vertices), np.array(triangles, dtype=np.int64)


def rotation(view):
    yaw = {"front": 0.0, "three-quarter": 35.0, "side": 90.0}[view]
    a = np.radians(yaw)
    # Turning the head to its right shows its left side (+x) to the camera on +z.
    return np.array([[np.cos(a), 0, -np.sin(a)], [0, 1, 0], [np.sin(a), 0, np.cos(a)]])


def render(V, T, size, view, frame):
    P = V @ rotation(view).T
    center, extent = frame
    scale = 0.92 * size / extent
    x = (P[:, 0] - center[0]) * scale + size / 2
    y = size / 2 - (P[:, 1] - center[1]) * scale
    z = P[:, 2]
    image = np.full((size, size), 0.12)
    depth = np.full((size, size), -np.inf)
    a, b, c = V[T[:, 0]], V[T[:, 1]], V[T[:, 2]]
    normals = np.cross(b - a, c - a) @ rotation(view).T
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-300
    light = np.array([0.35, 0.45, 0.82])
    light /= np.linalg.norm(light)
    # Smooth (Gouraud) shading from area-weighted vertex normals; back faces stay dark.
    vertex_normals = np.zeros_like(V)
    face_normals = np.cross(b - a, c - a) @ rotation(view).T
    for corner in range(3):
        np.add.at(vertex_normals, T[:, corner], face_normals)
    vertex_normals /= np.linalg.norm(vertex_normals, axis=1, keepdims=True) + 1e-300
    vertex_shade = 0.15 + 0.85 * np.clip(vertex_normals @ light, 0, 1)
    front = normals[:, 2] >= 0
    for t in range(len(T)):
        i, j, k = T[t]
        xs, ys = np.array([x[i], x[j], x[k]]), np.array([y[i], y[j], y[k]])
        x0, x1 = max(int(np.floor(xs.min())), 0), min(int(np.ceil(xs.max())), size - 1)
        y0, y1 = max(int(np.floor(ys.min())), 0), min(int(np.ceil(ys.max())), size - 1)
        if x0 > x1 or y0 > y1:
            continue
        gx, gy = np.meshgrid(np.arange(x0, x1 + 1) + 0.5, np.arange(y0, y1 + 1) + 0.5)
        d = (ys[1] - ys[2]) * (xs[0] - xs[2]) + (xs[2] - xs[1]) * (ys[0] - ys[2])
        if abs(d) < 1e-12:
            continue
        w0 = ((ys[1] - ys[2]) * (gx - xs[2]) + (xs[2] - xs[1]) * (gy - ys[2])) / d
        w1 = ((ys[2] - ys[0]) * (gx - xs[2]) + (xs[0] - xs[2]) * (gy - ys[2])) / d
        w2 = 1 - w0 - w1
        inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0)
        zz = w0 * z[i] + w1 * z[j] + w2 * z[k]
        region = depth[y0:y1 + 1, x0:x1 + 1]
        closer = inside & (zz > region)
        region[closer] = zz[closer]
        if front[t]:
            value = w0 * vertex_shade[i] + w1 * vertex_shade[j] + w2 * vertex_shade[k]
        else:
            value = np.full_like(w0, 0.08)
        image[y0:y1 + 1, x0:x1 + 1][closer] = value[closer]
    return image


def write_png(path, gray):
    rows = (np.clip(gray, 0, 1) * 255).astype(np.uint8)
    raw = b"".join(b"\x00" + row.tobytes() for row in rows)
    h, w = rows.shape

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="PNG to write")
    parser.add_argument("meshes", nargs="+", help="OBJ files, drawn left to right")
    parser.add_argument("--view", default="front", choices=["front", "side", "three-quarter"])
    parser.add_argument("--size", type=int, default=360, help="pixels per tile")
    parser.add_argument("--crop", type=float, default=1.0, help="zoom factor (2 = half the extent)")
    args = parser.parse_args()
    meshes = [read_obj(p) for p in args.meshes]
    # One frame for all tiles so sizes compare.
    rotated = np.vstack([V @ rotation(args.view).T for V, _ in meshes])
    lo, hi = rotated.min(axis=0), rotated.max(axis=0)
    frame = ((lo + hi) / 2, max(hi[0] - lo[0], hi[1] - lo[1]) / args.crop)
    tiles = [render(V, T, args.size, args.view, frame) for V, T in meshes]
    write_png(args.out, np.hstack(tiles))
    print(f"{args.out}: {len(tiles)} tile(s) of {args.size}px", file=sys.stderr)


if __name__ == "__main__":
    main()
