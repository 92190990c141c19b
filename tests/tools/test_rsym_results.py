"""tools/rsym_results.py against rsym itself and against plain h5py reads, on a builtin:cube
detect result (every vertex a sample; faces, edges and corners give pairs and an SFE).

    /usr/bin/python3 tests/tools/test_rsym_results.py RSYM_BINARY WORK_DIR

Exits 0 when every check holds, 1 with the failed check otherwise.
"""

import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import rsym_results  # noqa: E402

rsym, work = sys.argv[1], sys.argv[2]


def run(*arguments):
    done = subprocess.run([rsym, *arguments], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"test_rsym_results: FAIL: rsym {' '.join(arguments)}: exit {done.returncode}\n{done.stderr}")
    return done.stdout


def read_ply(path):
    """A binary little-endian PLY: (vertex properties as a structured array, faces F x 3)."""
    types = {"uchar": "u1", "int": "<i4", "float": "<f4"}
    with open(path, "rb") as f:
        fields, counts, element = [], {}, None
        while True:
            line = f.readline().decode().strip()
            if line == "end_header":
                break
            words = line.split()
            if words[0] == "element":
                element = words[1]
                counts[element] = int(words[2])
            elif words[0] == "property" and element == "vertex":
                fields.append((words[2], types[words[1]]))
        vertex = np.frombuffer(f.read(counts["vertex"] * np.dtype(fields).itemsize), dtype=fields)
        faces = np.frombuffer(f.read(counts["face"] * 13), dtype=[("n", "u1"), ("i", "<i4", 3)])
        assert f.read() == b"", "trailing bytes after the faces"
    assert (faces["n"] == 3).all()
    return vertex, faces["i"]


def check(condition, what):
    if not condition:
        sys.exit(f"test_rsym_results: FAIL: {what}")


h5 = os.path.join(work, "cube.h5")
run("detect", "-q", "builtin:cube", "-o", h5, "--max-grown-samples", "20000")
csv_path, ply_path = os.path.join(work, "pairs.csv"), os.path.join(work, "cube.ply")
run("export", h5, "--format", "csv", "-o", csv_path)
from_input = 17
run("export", h5, "--from-input", str(from_input), "-o", ply_path)

r = rsym_results.open(h5)
with h5py.File(h5, "r") as f:
    vertices = f["mesh/vertices"][:]
    input_vertex = f["mesh/input_vertex"][:]
    nearest = f["mesh/nearest_processed_vertex"][:]
    sample_vertex = f["samples/vertex"][:]
    table = f["discrete/pairs"]
    for name, kind in (("sample", "i"), ("image", "i"), ("map", "i"), ("stretch", "f")):
        check(table[name].dtype.kind == kind and table[name].ndim == 1, f"/discrete/pairs/{name} is not a 1-D {kind} column")
    raw_pairs = np.column_stack([table[name][:] for name in ("sample", "image", "map")])
    embedding = f["sfe/embedding"][:]
    scale = f.attrs["area_scale"]
    check(np.array_equal(r.slippability, f["slippage/slippability"][:]), "slippability differs from h5py")
    check(np.array_equal(r.eigenvalues, f["slippage/eigenvalues"][:]), "eigenvalues differ from h5py")
    check(len(r.maps()) == len(f["discrete/maps/source_sample"]), "one record per map")
    check(np.array_equal(r.maps()["region_size"], f["discrete/maps/region_size"][:]), "map region sizes differ")

# The cube is not remeshed and nothing is dropped: the input's own ids, in input units.
check(r.on_input_ids, "the cube's processed mesh is its input's vertices")
check(np.allclose(r.vertices, vertices[nearest] / scale, rtol=0, atol=1e-15), "vertices are not input units")
check(np.array_equal(r.input_vertex, np.arange(len(nearest))), "row u is input vertex u")
check(np.array_equal(r.samples_input_vertex, input_vertex[sample_vertex]), "samples_input_vertex differs from h5py")

# pairs(): the distinct rows of `rsym export --format csv`, in the same order.
with open(csv_path) as f:
    check(f.readline().strip() == ",".join(rsym_results.PAIR_COLUMNS), "csv header")
csv = np.loadtxt(csv_path, delimiter=",", skiprows=1, dtype=np.int64).reshape(-1, 3)
pairs = r.pairs()
check(len(pairs) > 0, "the cube has pairs")
check(np.array_equal(pairs, csv), f"pairs() ({len(pairs)} rows) differs from the csv ({len(csv)} rows)")
check(len(np.unique(pairs, axis=0)) == len(pairs), "pairs() has repeated rows")
expected = {(int(input_vertex[sample_vertex[int(s)]]), int(input_vertex[sample_vertex[int(t)]]), int(m))
            for s, t, m in raw_pairs}
check(set(map(tuple, pairs.tolist())) == expected, "pairs() is not the set of /discrete/pairs on input ids")
check(len(pairs) < len(raw_pairs) or len(expected) == len(raw_pairs), "duplicates dropped")

# The PLY of `rsym export`: the same vertices, faces, and per-vertex fields.
ply, faces = read_ply(ply_path)
check(np.array_equal(np.column_stack([ply["x"], ply["y"], ply["z"]]), r.vertices.astype(np.float32)),
      "the PLY's vertices differ from the reader's")
check(np.array_equal(faces, r.faces), "the PLY's faces differ from the reader's")
vs = r.vertex_sample()
check((vs >= 0).all(), "every vertex has a sample")
check(np.array_equal(ply["slippability"], r.slippability[vs]), "PLY slippability")
check(np.array_equal(ply["mu1"], r.eigenvalues[vs, 0].astype(np.float32)), "PLY mu1")
check(np.array_equal(ply["mu3"], r.eigenvalues[vs, 2].astype(np.float32)), "PLY mu3")
check(np.array_equal(ply["image_count"], r.image_counts()[vs]), "PLY image_count")
check(ply["image_count"].max() > 0, "some vertex has an image")

# sfe_distance(): from the sample at input vertex 17, as the PLY's sfe_distance and h5py's rows.
distance = r.sfe_distance(from_input)
s = r.sample_of_input_vertex(from_input)
check(sample_vertex[s] == nearest[from_input], "the sample of an input vertex sits at its processed vertex")
check(np.array_equal(distance, np.linalg.norm(embedding - embedding[s], axis=1)), "sfe_distance differs from h5py")
check(distance[s] == 0 and distance.max() > 0, "distance 0 at the point, positive elsewhere")
check(np.array_equal(ply["sfe_distance"], distance[vs].astype(np.float32)), "PLY sfe_distance")
r.close()

# A processed mesh that is not the input's vertices (here: processed vertex 1 also maps to input
# vertex 0, as after a remeshing): the reader and the PLY keep the processed ids, in input units.
moved = os.path.join(work, "moved.h5")
shutil.copy(h5, moved)
with h5py.File(moved, "r+") as f:
    f["mesh/input_vertex"][1] = f["mesh/input_vertex"][0]
    processed_faces = f["mesh/faces"][:]
moved_ply = os.path.join(work, "moved.ply")
summary = run("export", moved, "-o", moved_ply)
check("processed mesh" in summary, "the export says it wrote the processed mesh")
m = rsym_results.open(moved)
check(not m.on_input_ids, "a non-bijective input_vertex is not on input ids")
check(np.array_equal(m.vertices, vertices / scale), "processed vertices in input units")
check(np.array_equal(m.faces, processed_faces), "processed faces")
moved_vertex, moved_faces = read_ply(moved_ply)
check(np.array_equal(moved_vertex["input_vertex"], m.input_vertex), "PLY input_vertex is the reader's")
check(m.input_vertex[1] == m.input_vertex[0], "the edited map shows")
check(np.array_equal(moved_faces, processed_faces), "PLY faces are the processed ones")
m.close()
print(f"test_rsym_results: {len(pairs)} distinct pairs of {len(raw_pairs)} rows, {len(vs)} vertices: "
      "reader, export and h5py agree")
