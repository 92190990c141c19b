#!/usr/bin/env python3
"""Writes small closed torus meshes (OFF) and a datasets manifest naming them, for the tests that
run `rsym batch` through Slurm or the emulated Docker image.

  write_torus_manifest.py DIR COUNT [--mesh-prefix PREFIX]

DIR/meshes/torus<i>.off for i < COUNT: a 48 x 16 quad grid on a torus with tube ratio
0.25 + 0.05 i, split into triangles (768 vertices). DIR/datasets.txt lists them as set
"tori", shape "torus<i>", no ground truth, default parameters (a fraction of a second each).
Mesh paths in the manifest are PREFIX/meshes/torus<i>.off (default: DIR, i.e. absolute), so
a manifest for a container can name the path the meshes have inside it.
"""
import argparse
import math
import os

parser = argparse.ArgumentParser()
parser.add_argument("dir")
parser.add_argument("count", type=int)
parser.add_argument("--mesh-prefix")
args = parser.parse_args()
prefix = args.mesh_prefix or os.path.abspath(args.dir)
os.makedirs(os.path.join(args.dir, "meshes"), exist_ok=True)
around, tube = 48, 16
lines = ["# set shape mesh truth_format truth_files [key=value ...]"]
for i in range(args.count):
    r = 0.25 + 0.05 * i
    vertices = []
    for a in range(around):
        u = 2 * math.pi * a / around
        for b in range(tube):
            v = 2 * math.pi * b / tube
            vertices.append(((1 + r * math.cos(v)) * math.cos(u), (1 + r * math.cos(v)) * math.sin(u), r * math.sin(v)))
    faces = []
    for a in range(around):
        for b in range(tube):
            p, q = a * tube + b, ((a + 1) % around) * tube + b
            p1, q1 = a * tube + (b + 1) % tube, ((a + 1) % around) * tube + (b + 1) % tube
            faces += [(p, q, q1), (p, q1, p1)]
    with open(os.path.join(args.dir, "meshes", f"torus{i}.off"), "w") as f:
        f.write(f"OFF\n{len(vertices)} {len(faces)} 0\n")
        f.writelines(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in vertices)
        f.writelines(f"3 {p} {q} {s}\n" for p, q, s in faces)
    lines.append(f"tori torus{i} {prefix}/meshes/torus{i}.off - -")
with open(os.path.join(args.dir, "datasets.txt"), "w") as f:
    f.write("\n".join(lines) + "\n")
