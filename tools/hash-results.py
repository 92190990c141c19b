#!/usr/bin/env python3
"""Hashes every dataset of rsym result files, to check that two runs wrote the same results.

  tools/hash-results.py OUT.h5                 one line per dataset: sha256, dtype, shape, path
  tools/hash-results.py --attributes OUT.h5    the same, then one line per attribute
  tools/hash-results.py --compare A.h5 B.h5    exit 0 when every dataset of A and B is bitwise
                                               identical (same paths, dtypes, shapes, bytes);
                                               exit 1 naming each dataset that differs
  tools/hash-results.py --scale K ...          the same for scale K of a file of several
                                               (docs/FORMAT.md): its group's datasets as paths
                                               from that group, /mesh included, so scale K of a
                                               three-scale file compares with a one-scale file

A dataset's hash covers its dtype, its shape and its raw bytes in C order. Attributes are not
compared: they hold the run's wall times, its command line and its creation time, which differ
between any two runs. Needs h5py and numpy (Debian: python3-h5py, python3-numpy).
"""
import hashlib
import sys

import h5py
import numpy as np


def dataset_hashes(path, scale=None):
    """{dataset path: (sha256 hex, dtype string, shape)} for every dataset of the file, or of
    scale `scale` only (paths from its group, the linked /mesh included)."""
    hashes = {}

    def visit(name, obj, prefix=""):
        name = prefix + name
        if scale is not None and (name == "scales" or name.startswith("scales/")):
            return
        if isinstance(obj, h5py.Dataset):
            data = np.ascontiguousarray(obj[()])
            digest = hashlib.sha256()
            digest.update(str(data.dtype.descr).encode())
            digest.update(str(data.shape).encode())
            digest.update(data.tobytes())
            hashes["/" + name] = (digest.hexdigest(), str(data.dtype), data.shape)

    with h5py.File(path, "r") as f:
        group = f if not scale else f[f"scales/{scale}"]
        group.visititems(visit)
        if scale:  # the group's mesh is a soft link to /mesh, which visititems does not follow
            f["mesh"].visititems(lambda name, obj: visit(name, obj, "mesh/"))
    return hashes


def attribute_lines(path):
    lines = []

    def visit(name, obj):
        for key, value in obj.attrs.items():
            lines.append(f"attr /{name}@{key} = {value!r}")

    with h5py.File(path, "r") as f:
        for key, value in f.attrs.items():
            lines.append(f"attr /@{key} = {value!r}")
        f.visititems(visit)
    return lines


def main(argv):
    scale = None
    if len(argv) >= 2 and argv[0] == "--scale" and argv[1].isdigit():
        scale, argv = int(argv[1]), argv[2:]
    if len(argv) == 3 and argv[0] == "--compare":
        a, b = dataset_hashes(argv[1], scale), dataset_hashes(argv[2], 0 if scale is not None else None)
        differ = sorted(p for p in set(a) | set(b) if a.get(p) != b.get(p))
        for p in differ:
            where = "only in " + argv[1] if p not in b else "only in " + argv[2] if p not in a else "differs"
            print(f"hash-results: {p}: {where}")
        print(f"hash-results: {len(set(a) | set(b)) - len(differ)} datasets identical, {len(differ)} differ")
        return 1 if differ else 0
    attributes = bool(argv) and argv[0] == "--attributes"
    paths = argv[1:] if attributes else argv
    if not paths or any(p.startswith("-") for p in paths):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for path in paths:
        for name, (digest, dtype, shape) in sorted(dataset_hashes(path, scale).items()):
            print(f"{digest}  {dtype:10s} {str(shape):16s} {name}")
        if attributes:
            print("\n".join(attribute_lines(path)))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except OSError as e:
        print(f"hash-results: {e}", file=sys.stderr)
        sys.exit(2)
