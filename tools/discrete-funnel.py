#!/usr/bin/env python3
# The loss funnel of the discrete stage on TOSCA results (docs/DISCRETE.md):
#   tools/discrete-funnel.py RESULTS [DATA_ROOT]
# RESULTS is an `rsym batch` output directory (RESULTS/tosca_isometric/*.h5), DATA_ROOT the
# datasets directory (default ../shared/datasets). Distances are Euclidean (a lower bound of
# the geodesic ones); only truth pairs farther apart than 2 r count. For each ground-truth
# source x with true image T(x), the share of sources for which each step holds, each
# independently: a candidate sample within r of x; a pruned candidate pair (s, t) with s
# within r of x and t within r of T(x); a grown seed like that (a row of /discrete/maps); any
# image of x's sample in /discrete/pairs; one within 0.1 sqrt(area) of T(x); the dense map's
# (symmetry map 0) image within 0.1 sqrt(area).
import sys, os, glob, h5py, numpy as np
data_root = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'shared', 'datasets')
root = os.path.join(data_root, 'tosca_isometric', 'vtx_5k', 'corres') + os.sep
tot = np.zeros(6); ntot = 0
for path in sorted(glob.glob(os.path.join(sys.argv[1], 'tosca_isometric', '*.h5'))):
    name = os.path.basename(path)[:-3]
    f = h5py.File(path, 'r')
    V = f['mesh/vertices'][:]; npv = f['mesh/nearest_processed_vertex'][:]; sv = f['samples/vertex'][:]
    r = 0.1 * np.sqrt(100 / np.pi)
    x = np.loadtxt(root + name + '.vts', dtype=int) - 1; t = np.loadtxt(root + name + '.sym.vts', dtype=int) - 1
    px, pt = V[npv[x]], V[npv[t]]
    keep = np.linalg.norm(px - pt, axis=1) > 2 * r
    x, t, px, pt = x[keep], t[keep], px[keep], pt[keep]
    d = f['discrete']; S = V[sv]
    cand = S[d['candidate_samples'][:]]
    cs, ct = S[d['candidates/source_sample'][:]], S[d['candidates/target_sample'][:]]
    ms, mt = S[d['maps/source_sample'][:]], S[d['maps/target_sample'][:]]
    images = {}
    for s_, i_ in zip(d['pairs/sample'][:], d['pairs/image'][:]): images.setdefault(int(s_), set()).add(int(i_))
    dense = d['symmetry_maps'][0] if 'symmetry_maps' in d and d['symmetry_maps'].shape[0] else None
    counts = np.zeros(6)
    for k in range(len(x)):
        near_x = lambda Y: np.linalg.norm(Y - px[k], axis=1) <= r
        near_t = lambda Y: np.linalg.norm(Y - pt[k], axis=1) <= r
        counts[0] += near_x(cand).any()
        counts[1] += (near_x(cs) & near_t(ct)).any()
        counts[2] += (near_x(ms) & near_t(mt)).any()
        src = np.argmin(((S - px[k]) ** 2).sum(1))
        im = images.get(src)
        counts[3] += bool(im)
        counts[4] += bool(im) and np.min(np.linalg.norm(S[list(im)] - pt[k], axis=1)) <= 1.0
        counts[5] += dense is not None and dense[x[k]] >= 0 and np.linalg.norm(V[npv[dense[x[k]]]] - pt[k]) <= 1.0
    tot += counts; ntot += len(x)
    print('%-10s %4d | ' % (name, len(x)) + ' '.join('%.3f' % c for c in counts / len(x)))
print('%-10s %4d | ' % ('POOLED', ntot) + ' '.join('%.3f' % c for c in tot / ntot))
print('columns (fractions of sources, each independent): candidate within r; kept pair near (x, T(x)); grown seed near it; any pair image; pair image within 0.1; dense image within 0.1')
