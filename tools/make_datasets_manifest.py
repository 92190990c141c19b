#!/usr/bin/env python3
"""Writes datasets.txt, the manifest of the benchmark under a data root (default: the one the
README's "Data" section names).

Usage: tools/make_datasets_manifest.py [DATA_ROOT] > datasets.txt
The meshes themselves are never copied into the project: the manifest names paths relative
to the data root that `rsym batch --data-root` points at.
"""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "shared", "datasets")

WATERTIGHT_CLASSES = {1: "human", 5: "ant", 7: "octopus", 10: "hand", 11: "plier", 13: "bird", 20: "fourleg"}


def natural(name):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


print("""# rsym benchmark manifest: one shape per line, paths relative to the data root
# (rsym batch --data-root DIR; default ../shared/datasets). Columns, whitespace-separated:
#   set  shape  mesh  truth_format  truth_files(comma-separated)  [key=value ...]
# truth formats (see ../shared/datasets/README.md):
#   tosca-sym      X.vts + X.sym.vts: line k of each is a 1-based vertex id; (vts[k], sym[k]) symmetric
#   landmark-orbits  <id>.vts or 1.pid: 0-based landmark vertex ids (first column); <class>.sym.info:
#                  one orbit of 0-based landmark indices (lines of the .vts) per line, then a blank line and axis landmarks
#   involution     sym.txt: entry i (1-based) is the vertex symmetric to vertex i
# Optional per-shape parameters override the defaults of rsym detect (e.g. radius_fraction=0.1).
# Regenerate with: tools/make_datasets_manifest.py DATA_ROOT > datasets.txt""")

tosca = os.path.join(root, "tosca_isometric", "vtx_5k")
for f in sorted((f for f in os.listdir(tosca) if f.endswith(".off")), key=natural):
    x = f[:-4]
    print(f"tosca_isometric {x} tosca_isometric/vtx_5k/{f} tosca-sym "
          f"tosca_isometric/vtx_5k/corres/{x}.vts,tosca_isometric/vtx_5k/corres/{x}.sym.vts")

wt = os.path.join(root, "watertight", "Meshes")
for f in sorted((f for f in os.listdir(wt) if f.endswith(".off")), key=natural):
    shape_id = int(f[:-4])
    klass = (shape_id - 1) // 20 + 1
    print(f"watertight {WATERTIGHT_CLASSES[klass]}{shape_id} watertight/Meshes/{f} landmark-orbits "
          f"watertight/Corrs/{shape_id}.vts,watertight/Corrs/{klass}.sym.info")

scape = os.path.join(root, "scape", "Meshes")
for f in sorted((f for f in os.listdir(scape) if f.endswith(".off")), key=natural):
    print(f"scape {f[:-4]} scape/Meshes/{f} landmark-orbits scape/Corrs/1.pid,scape/Corrs/1.sym.info")

kids = os.path.join(root, "kids")
for f in sorted((f for f in os.listdir(kids) if f.endswith(".off")), key=natural):
    print(f"kids kids{f.split('.')[0]} kids/{f} involution kids/sym.txt")
