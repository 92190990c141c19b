"""Read an rsym results file (docs/FORMAT.md) on the input mesh's own vertex ids.

One module on h5py and numpy (Debian's python3-h5py and python3-numpy). Copy it next to your
script, or put tools/ on sys.path::

    import sys; sys.path.insert(0, "tools")
    import rsym_results

    r = rsym_results.open("example.h5")
    print(r.pairs()[:5])              # distinct [input_vertex, image_input_vertex, map] rows
    print(r.sfe_distance(0)[:5])      # SFE distance from input vertex 0's sample to every sample

It gives the same mesh, ids and pairs as ``rsym export`` (engine/export_command.h): the mesh in
the input file's units (the processed coordinates divided by the ``area_scale`` attribute), on
the input's vertex ids when the processed mesh is the input's vertices (not remeshed, no vertex
dropped or split); otherwise the processed mesh, with ``input_vertex`` naming each vertex's
nearest input vertex.
"""

import heapq

import h5py
import numpy as np

__all__ = ["open", "scale_count", "Results", "PAIR_COLUMNS", "MAP_FIELDS"]

# The format_version this module is written for, and every one it reads (docs/FORMAT.md; 2 is
# 3 with a single scale).
FORMAT_VERSION = 3
READABLE_FORMAT_VERSIONS = (2, 3)
# The columns of Results.pairs() and of `rsym export --format csv`.
PAIR_COLUMNS = ("input_vertex", "image_input_vertex", "map")
# The fields of Results.maps(): the columns of /discrete/maps, then the seed's input vertices.
_MAP_COLUMNS = ("source_sample", "target_sample", "angle", "orientation", "region_size", "max_stretch")
MAP_FIELDS = ("source_sample", "target_sample", "angle", "orientation", "region_size", "max_stretch",
              "source_input_vertex", "target_input_vertex")


def open(path, scale=0):
    """Open scale ``scale`` of the rsym results file at ``path`` read-only (0 is the first
    radius fraction of ``rsym detect --radius-fraction 0.1,0.2,0.3``, 1 the second, ...; a file
    of one scale has only 0); returns a Results (a context manager)."""
    return Results(path, scale)


def scale_count(path):
    """The number of scales in the rsym results file at ``path``."""
    with h5py.File(path, "r") as f:
        return int(f.attrs.get("scale_count", 1))


class Results:
    """An rsym results file, read on the input mesh's vertex ids.

    Attributes (numpy arrays, read when the file is opened):

    - ``vertices``: V x 3 float64, the mesh in input units. Row u is input vertex u when
      ``on_input_ids``; otherwise row v is processed vertex v.
    - ``faces``: F x 3 int, on the same vertex ids as ``vertices``.
    - ``on_input_ids``: bool, True when the processed mesh is the input's vertices.
    - ``input_vertex``: per row of ``vertices``, its input vertex (nearest one when remeshed).
    - ``samples_input_vertex``: S int, the input vertex of each sample.
    - ``slippability``: S uint8, each sample's class 0..3 (paper Section 3).
    - ``eigenvalues``: S x k float64, the k smallest normalized eigenvalues of Eq. 9.
    - ``area_scale``: the factor preparation applied to the input coordinates.
    """

    def __init__(self, path, scale=0):
        self.path = path
        self.file = h5py.File(path, "r")
        if int(self.file.attrs["format_version"]) not in READABLE_FORMAT_VERSIONS:
            raise ValueError(f"{path}: format version {self.file.attrs['format_version']}, this reader knows "
                             f"{', '.join(map(str, READABLE_FORMAT_VERSIONS))}")
        count = int(self.file.attrs.get("scale_count", 1))
        if not 0 <= scale < count:
            raise ValueError(f"{path}: has {count} scale(s), not scale {scale}")
        self.scale = scale
        # Scale k > 0 is the group /scales/<k>, laid out as the root (its mesh a soft link).
        self.group = self.file if scale == 0 else self.file[f"scales/{scale}"]
        f = self.group
        self.area_scale = float(f.attrs["area_scale"])
        processed_vertices = f["mesh/vertices"][:]
        processed_faces = f["mesh/faces"][:].astype(np.int64)
        self._processed_input_vertex = f["mesh/input_vertex"][:].astype(np.int64)
        self._nearest_processed_vertex = f["mesh/nearest_processed_vertex"][:].astype(np.int64)
        num_v, num_input = len(processed_vertices), len(self._nearest_processed_vertex)
        iv = self._processed_input_vertex
        self.on_input_ids = bool(num_input == num_v and len(np.unique(iv)) == num_v)
        if self.on_input_ids:
            self._processed_vertex = np.empty(num_v, dtype=np.int64)
            self._processed_vertex[iv] = np.arange(num_v)
            self.faces = iv[processed_faces]
        else:
            self._processed_vertex = np.arange(num_v)
            self.faces = processed_faces
        self.vertices = processed_vertices[self._processed_vertex] / self.area_scale
        self.input_vertex = iv[self._processed_vertex]
        self._processed_faces = processed_faces
        self._processed_vertices = processed_vertices
        self.sample_vertex = f["samples/vertex"][:].astype(np.int64)
        self.samples_input_vertex = iv[self.sample_vertex]
        self.slippability = f["slippage/slippability"][:]
        self.eigenvalues = f["slippage/eigenvalues"][:]
        self._vertex_sample = None

    def close(self):
        """Close the HDF5 file."""
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _raw_pairs(self):
        """(sample, image, map) of /discrete/pairs as a P x 3 int64 array."""
        if "discrete/pairs" not in self.group:
            return np.zeros((0, 3), dtype=np.int64)
        g = self.group["discrete/pairs"]
        return np.column_stack([g[name][:].astype(np.int64) for name in ("sample", "image", "map")])

    def pairs(self):
        """The distinct detected pairs on input vertex ids: an int64 array P x 3 of rows
        [input_vertex, image_input_vertex, map], sorted (as ``rsym export --format csv``).
        A sample's several images (several maps) are several rows; repeats are dropped."""
        raw = self._raw_pairs()
        rows = np.column_stack([self.samples_input_vertex[raw[:, 0]],
                                self.samples_input_vertex[raw[:, 1]],
                                raw[:, 2]])
        if len(rows) == 0:
            return rows.reshape(0, 3)
        return np.unique(rows, axis=0)

    def image_counts(self):
        """Per sample, the number of distinct image samples it has over /discrete/pairs (S int)."""
        raw = self._raw_pairs()[:, :2]
        counts = np.zeros(len(self.sample_vertex), dtype=np.int64)
        if len(raw):
            distinct = np.unique(raw, axis=0)
            np.add.at(counts, distinct[:, 0], 1)
        return counts

    def maps(self):
        """The kept maps (/discrete/maps), one record per map id, as a numpy structured array
        with the fields MAP_FIELDS (the seed's samples also on input vertex ids)."""
        dtype = [(name, np.float64 if name in ("angle", "max_stretch") else np.int64) for name in MAP_FIELDS]
        if "discrete/maps" not in self.group:
            return np.zeros(0, dtype=dtype)
        table = self.group["discrete/maps"]
        out = np.zeros(len(table["source_sample"]), dtype=dtype)
        for name in _MAP_COLUMNS:
            out[name] = table[name][:]
        out["source_input_vertex"] = self.samples_input_vertex[out["source_sample"]]
        out["target_input_vertex"] = self.samples_input_vertex[out["target_sample"]]
        return out

    def symmetry_maps(self):
        """The global symmetry maps (/discrete/symmetry_maps) on input vertex ids: an int32 array
        G x V_input, row g the image input vertex of each input vertex under map g (-1 outside
        its domain), least distorted first (row 0, the dense map, is ``rsym export --field map``).
        G = 0 when the file has no maps (no /discrete, or written before the maps existed)."""
        if "discrete/symmetry_maps" not in self.group:
            return np.zeros((0, len(self.group["mesh/nearest_processed_vertex"])), dtype=np.int32)
        return self.group["discrete/symmetry_maps"][:]

    def symmetry_map_distortion(self):
        """Per symmetry map, the median whole-surface distortion |d(l, y) - d(f(l), f(y))| in the
        file's mesh units (/discrete/symmetry_map_distortion; compare it with the root attribute
        ``r``). NaN for files written before it existed."""
        g = self.symmetry_maps().shape[0]
        if "discrete/symmetry_map_distortion" not in self.group:
            return np.full(g, np.nan)
        return self.group["discrete/symmetry_map_distortion"][:].reshape(-1)

    def has_sfe(self):
        """True when the file has the symmetry-factored embedding (/sfe, only when pairs were found)."""
        return "sfe/embedding" in self.group

    def vertex_sample(self):
        """Per row of ``vertices``, the sample whose values it shows (the sample nearest along
        mesh edges, ties to the lower sample index, as kernels/nearest_sample.h); -1 in a
        component without samples."""
        if self._vertex_sample is None:
            self._vertex_sample = self._nearest_sample_of_processed_vertex()[self._processed_vertex]
        return self._vertex_sample

    def sample_of_input_vertex(self, input_vertex):
        """The sample owning input vertex ``input_vertex`` (through /mesh/nearest_processed_vertex),
        the point ``rsym export --from-input`` and ``rsym render --from-input`` measure from."""
        if not 0 <= input_vertex < len(self._nearest_processed_vertex):
            raise IndexError(f"{self.path}: input vertex {input_vertex} is outside the input mesh's "
                             f"{len(self._nearest_processed_vertex)} vertices")
        processed = self._nearest_processed_vertex[input_vertex]
        is_sample = np.flatnonzero(self.sample_vertex == processed)
        if len(is_sample):
            return int(is_sample[0])
        sample = self._nearest_sample_of_processed_vertex()[processed]
        if sample < 0:
            raise ValueError(f"{self.path}: input vertex {input_vertex} lies in a component without samples")
        return int(sample)

    def sfe_distance(self, from_input_vertex):
        """The SFE distance (paper Section 4.2) from the sample owning input vertex
        ``from_input_vertex`` to every sample: S float64 (the Euclidean distance of /sfe/embedding
        rows). Index it with ``vertex_sample()`` for a value per vertex. Raises LookupError when
        the file has no /sfe (no pairs were found)."""
        if not self.has_sfe():
            raise LookupError(f"{self.path}: no /sfe/embedding (no symmetric pairs were found)")
        embedding = self.group["sfe/embedding"][:]
        s = self.sample_of_input_vertex(from_input_vertex)
        return np.linalg.norm(embedding - embedding[s], axis=1)

    def _nearest_sample_of_processed_vertex(self):
        # Multi-source Dijkstra along the processed mesh's edges, heap entries (distance, sample,
        # vertex): the same order as kernels/nearest_sample.cpp.
        num_v = len(self._processed_vertices)
        f = self._processed_faces
        edges = np.unique(np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1), axis=0)
        lengths = np.sqrt(((self._processed_vertices[edges[:, 0]] - self._processed_vertices[edges[:, 1]]) ** 2)
                          .sum(axis=1))
        neighbours = [[] for _ in range(num_v)]
        for (a, b), d in zip(edges.tolist(), lengths.tolist()):
            neighbours[a].append((b, d))
            neighbours[b].append((a, d))
        distance = [float("inf")] * num_v
        owner = [-1] * num_v
        heap = [(0.0, s, v) for s, v in enumerate(self.sample_vertex.tolist())]
        heapq.heapify(heap)
        while heap:
            d, sample, v = heapq.heappop(heap)
            if owner[v] >= 0:
                continue
            owner[v] = sample
            distance[v] = d
            for w, length in neighbours[v]:
                dw = d + length
                if owner[w] < 0 and dw < distance[w]:
                    distance[w] = dw
                    heapq.heappush(heap, (dw, sample, w))
        return np.array(owner, dtype=np.int64)
