#!/usr/bin/env python3
"""Writes the small hand-made obstacle meshes in missions/meshes/.

Each mesh is a union of closed boxes with outward-facing triangles, in the obstacle's own
frame (z up, origin on the floor under its centre). Run from the repository root:
    python3 scripts/make_meshes.py
The outputs are committed; this script is kept so they can be regenerated or changed.
"""
import os
import struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "missions", "meshes")


def box(cx, cy, cz, sx, sy, sz):
    """Vertices and outward triangles of an axis-aligned box centred at (cx, cy, cz)."""
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    v = [(cx + dx * hx, cy + dy * hy, cz + dz * hz) for dz in (-1, 1) for dy in (-1, 1) for dx in (-1, 1)]
    # index = (dz>0)*4 + (dy>0)*2 + (dx>0)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, c, d in quads:
        tris += [(a, b, c), (a, c, d)]
    return v, tris


def union(*boxes):
    verts, tris = [], []
    for v, t in boxes:
        base = len(verts)
        verts += v
        tris += [(a + base, b + base, c + base) for a, b, c in t]
    return verts, tris


def table(width, depth, height, top=0.04, leg=0.05):
    parts = [box(0, 0, height - top / 2, width, depth, top)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            parts.append(box(sx * (width / 2 - leg / 2), sy * (depth / 2 - leg / 2), (height - top) / 2, leg, leg, height - top))
    return union(*parts)


def shelf(width, depth, height, boards=4, board=0.02, side=0.02):
    parts = [box(-width / 2 + side / 2, 0, height / 2, side, depth, height), box(width / 2 - side / 2, 0, height / 2, side, depth, height),
             box(0, depth / 2 - 0.005, height / 2, width, 0.01, height)]
    for i in range(boards):
        z = board / 2 + i * (height - board) / (boards - 1)
        parts.append(box(0, 0, z, width - 2 * side, depth, board))
    return union(*parts)


def normal(v, t):
    a, b, c = (v[i] for i in t)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    length = sum(x * x for x in n) ** 0.5 or 1.0
    return [x / length for x in n]


def write_stl_ascii(path, name, mesh):
    v, tris = mesh
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for t in tris:
            n = normal(v, t)
            f.write(f"  facet normal {n[0]:g} {n[1]:g} {n[2]:g}\n    outer loop\n")
            for i in t:
                f.write(f"      vertex {v[i][0]:g} {v[i][1]:g} {v[i][2]:g}\n")
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def write_stl_binary(path, mesh):
    v, tris = mesh
    with open(path, "wb") as f:
        f.write(b"cfplan binary STL".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(v, t)))
            for i in t:
                f.write(struct.pack("<3f", *v[i]))
            f.write(struct.pack("<H", 0))


def write_obj(path, mesh):
    v, tris = mesh
    with open(path, "w") as f:
        f.write("# cfplan hand-made mesh\n")
        for p in v:
            f.write(f"v {p[0]:g} {p[1]:g} {p[2]:g}\n")
        for t in tris:
            f.write(f"f {t[0] + 1} {t[1] + 1} {t[2] + 1}\n")


def write_off(path, mesh):
    v, tris = mesh
    with open(path, "w") as f:
        f.write(f"OFF\n{len(v)} {len(tris)} 0\n")
        for p in v:
            f.write(f"{p[0]:g} {p[1]:g} {p[2]:g}\n")
        for t in tris:
            f.write(f"3 {t[0]} {t[1]} {t[2]}\n")


def write_ply(path, mesh):
    v, tris = mesh
    with open(path, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n")
        f.write(f"element face {len(tris)}\nproperty list uchar int vertex_indices\nend_header\n")
        for p in v:
            f.write(f"{p[0]:g} {p[1]:g} {p[2]:g}\n")
        for t in tris:
            f.write(f"3 {t[0]} {t[1]} {t[2]}\n")


if __name__ == "__main__":
    os.makedirs(HERE, exist_ok=True)
    write_stl_ascii(os.path.join(HERE, "table.stl"), "table", table(1.2, 0.8, 0.75))
    write_obj(os.path.join(HERE, "table.obj"), table(1.6, 0.9, 0.75))
    write_off(os.path.join(HERE, "shelf.off"), shelf(2.0, 0.4, 1.8))
    write_stl_binary(os.path.join(HERE, "crate.stl"), box(0, 0, 0.25, 0.5, 0.5, 0.5))
    write_ply(os.path.join(HERE, "pillar.ply"), box(0, 0, 1.25, 0.3, 0.3, 2.5))
