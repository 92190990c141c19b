#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets into tests/fuzz/corpus/<target>/: a few tiny
valid inputs per target (a tetrahedron and a square pyramid in every mesh format, small
manifests and truth files, and minimal results files). Deterministic: run it again after
changing a format and commit the result.
    /usr/bin/python3 tests/fuzz/make_corpus.py
"""
import os
import struct

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")

TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
PYRAMID_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 0.5, 1)]
PYRAMID_F = [(0, 3, 2, 1), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]


def write(target, name, data):
    os.makedirs(os.path.join(CORPUS, target), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(CORPUS, target, name), "wb") as f:
        f.write(data)


def off(v, f, keyword="OFF", newline="\n"):
    lines = [keyword, f"{len(v)} {len(f)} 0"]
    lines += [" ".join(repr(float(c)) for c in p) for p in v]
    lines += [f"{len(x)} " + " ".join(map(str, x)) for x in f]
    return newline.join(lines) + newline


def obj(v, f, negative=False):
    lines = ["# seed", "o shape"] + ["v " + " ".join(repr(float(c)) for c in p) for p in v]
    for x in f:
        ids = [str(i - len(v)) if negative else str(i + 1) for i in x]
        lines.append("f " + " ".join(ids))
    return "\n".join(lines) + "\n"


def ply_header(fmt, v, f):
    return (f"ply\nformat {fmt} 1.0\ncomment seed\nelement vertex {len(v)}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n")


def ply_ascii(v, f):
    body = "".join(" ".join(repr(float(c)) for c in p) + "\n" for p in v)
    body += "".join(f"{len(x)} " + " ".join(map(str, x)) + "\n" for x in f)
    return ply_header("ascii", v, f) + body


def ply_binary(v, f, order):
    fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
    out = ply_header(fmt, v, f).encode()
    for p in v:
        out += struct.pack(order + "3f", *p)
    for x in f:
        out += struct.pack(order + "B" + f"{len(x)}i", len(x), *x)
    return out


def triangles(v, f):
    for x in f:
        for k in range(1, len(x) - 1):
            yield [v[x[0]], v[x[k]], v[x[k + 1]]]


def stl_ascii(v, f):
    lines = ["solid seed"]
    for t in triangles(v, f):
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += ["      vertex " + " ".join(repr(float(c)) for c in p) for p in t]
        lines += ["    endloop", "  endfacet"]
    return "\n".join(lines + ["endsolid seed"]) + "\n"


def stl_binary(v, f, header=b"seed"):
    tris = list(triangles(v, f))
    out = header.ljust(80, b" ") + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0)
        for p in t:
            out += struct.pack("<3f", *p)
        out += b"\0\0"
    return out


def meshes():
    write("fuzz_off", "tetra.off", off(TETRA_V, TETRA_F))
    write("fuzz_off", "pyramid-crlf.off", off(PYRAMID_V, PYRAMID_F, newline="\r\n"))
    write("fuzz_off", "tetra-comment.off", "# comment\n" + off(TETRA_V, TETRA_F))
    write("fuzz_obj", "tetra.obj", obj(TETRA_V, TETRA_F))
    write("fuzz_obj", "pyramid-negative.obj", obj(PYRAMID_V, PYRAMID_F, negative=True))
    write("fuzz_obj", "slashes.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3//1\n")
    write("fuzz_ply", "tetra-ascii.ply", ply_ascii(TETRA_V, TETRA_F))
    write("fuzz_ply", "pyramid-le.ply", ply_binary(PYRAMID_V, PYRAMID_F, "<"))
    write("fuzz_ply", "tetra-be.ply", ply_binary(TETRA_V, TETRA_F, ">"))
    write("fuzz_stl_ascii", "tetra.stl", stl_ascii(TETRA_V, TETRA_F))
    write("fuzz_stl_ascii", "pyramid.stl", stl_ascii(PYRAMID_V, PYRAMID_F))
    write("fuzz_stl_binary", "tetra.stl", stl_binary(TETRA_V, TETRA_F))
    write("fuzz_stl_binary", "pyramid-solid-header.stl", stl_binary(PYRAMID_V, PYRAMID_F, b"solid seed"))


def manifests():
    write("fuzz_manifest", "two.txt",
          "# set shape mesh truth_format truth_files [key=value ...]\n"
          "tosca cat0 tosca/cat0.off tosca-sym tosca/cat0.vts,tosca/cat0.sym.vts\n"
          "tosca cat1 tosca/cat1.off - -  radius_fraction=0.05\n")
    write("fuzz_manifest", "overrides.txt",
          "shrec s.1 /abs/s1.ply involution sym.txt seed=3 max_candidates=0 spacing_fraction=0.2\n")


def truths():
    # First byte: format (byte % 3) and vertex count (1 + byte // 3); files separated by "\n----\n".
    def seed(fmt, vertices, files):
        return bytes([3 * (vertices - 1) + fmt]) + "\n----\n".join(files).encode()
    write("fuzz_symmetry_truth", "tosca-sym", seed(0, 6, ["1\n2\n3\n", "2\n1\n3\n"]))
    write("fuzz_symmetry_truth", "landmark-orbits",
          seed(1, 10, ["0 0.1 0.2 0.3\n4 1 2 3\n7 0 0 0\n", "\n0 1\n2\n\n2\n"]))
    write("fuzz_symmetry_truth", "involution", seed(2, 4, ["2 1 3.0000000e+00 4\n"]))


def results():
    # Minimal results files of docs/FORMAT.md: a tetrahedron with its 4 vertices as samples.
    # Named .hdf5, not .h5: the repository ignores *.h5 (results).
    def make(name, discrete, embedding):
        path = os.path.join(CORPUS, "fuzz_result_reader", name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        s = np.bytes_
        with h5py.File(path, "w", libver="earliest") as f:
            f.attrs.update({"format_version": np.int64(2), "rsym_version": s(b"0.1.0"),
                            "created_utc": s(b"2026-01-01T00:00:00Z"), "input_path": s(b"t.off"),
                            "input_sha256": s(b"0" * 64), "parameters": s(b'{"seed": 1}'),
                            "command_line": s(b"rsym detect t.off"), "R": 1.0, "r": 0.1,
                            "area_scale": 1.0, "sample_spacing": 0.01})
            f["mesh/vertices"] = np.array(TETRA_V, dtype="f8")
            f["mesh/faces"] = np.array(TETRA_F, dtype="i4")
            f["mesh/input_vertex"] = np.arange(4, dtype="i4")
            f["mesh/nearest_processed_vertex"] = np.arange(4, dtype="i4")
            f["samples/vertex"] = np.arange(4, dtype="i4")
            f["samples/tangent_frame"] = np.tile(np.array([1, 0, 0, 0, 1, 0], "f8"), (4, 1))
            f["samples/boundary_distance"] = np.full(4, np.inf, "f4")
            g = f.create_group("geodesics")
            g.attrs["max_distance"] = 2.0
            g["offsets"] = np.array([0, 1, 2, 3, 4], "i8")
            g["neighbor"] = np.array([1, 0, 3, 2], "i4")
            g["distance"] = np.ones(4, "f4")
            g["direction"] = np.tile(np.array([1, 0], "f4"), (4, 1))
            sl = f.create_group("slippage")
            sl["eigenvalues"] = np.ones((4, 6), "f8")
            sl["slippability"] = np.array([0, 1, 2, 3], "u1")
            sl["disk_size"] = np.full(4, 4, "i4")
            sl["mean_eigenvalue"] = np.ones(4, "f8")
            sl.attrs.update({"threshold": 1e-5, "threshold_rule": s(b"rule"), "normalization": s(b"mu"),
                             "radius": 0.1, "disk_size_min": np.int64(4), "disk_size_max": np.int64(4),
                             "disk_size_mean": 4.0})
            t = f.create_group("timing")
            t.attrs.update({"read_seconds": 0.5, "slippage_seconds": 1.0})
            if discrete:
                d = f.create_group("discrete")
                d.attrs.update({"epsilon": 0.25, "pairs": np.int64(2)})
                d["candidate_samples"] = np.array([0, 1], "i4")
                columns = {"candidates": {"source_sample": ([0], "i4"), "target_sample": ([1], "i4"),
                                          "wks_distance": ([0.5], "f8"), "context_distance": ([0.1], "f8")},
                           "maps": {"source_sample": ([0], "i4"), "target_sample": ([1], "i4"),
                                    "angle": ([0.0], "f8"), "orientation": ([1], "i4"),
                                    "region_size": ([1], "i4"), "max_stretch": ([0.0], "f8")},
                           "pairs": {"sample": ([0, 1], "i4"), "image": ([1, 0], "i4"),
                                     "map": ([0, 0], "i4"), "stretch": ([0.01, 0.01], "f8")}}
                for table, named in columns.items():
                    for name, (values, dtype) in named.items():
                        d[table + "/" + name] = np.array(values, dtype)
            if embedding:
                e = f.create_group("sfe")
                e.attrs["sigma"] = 0.5
                e["embedding"] = np.ones((4, 2), "f8")
                e["eigenvalues"] = np.array([1.0, 0.5], "f8")
    make("tetra-slippage.hdf5", discrete=False, embedding=False)
    make("tetra-full.hdf5", discrete=True, embedding=True)


if __name__ == "__main__":
    meshes()
    manifests()
    truths()
    results()
