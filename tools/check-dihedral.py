#!/usr/bin/env python3
# Precision of a results file of a D5 builtin (builtin:polyhedron-dihedral, builtin:arms-dihedral)
# against its isometry group D5 (docs/DISCRETE.md):   tools/check-dihedral.py OUT.h5
# For every reported pair (s, f(s)) of /discrete/pairs: is f(s) within 2 sample spacings
# (epsilon / 2) of g(s) for some non-identity element g of D5 (Euclidean, the shape's own
# coordinates, centred on the origin)? For every symmetry map: the element it agrees with best.
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
V = f['mesh/vertices'][:]
sv = f['samples/vertex'][:]
npv = f['mesh/nearest_processed_vertex'][:]
d = f['discrete']
eps = d.attrs['epsilon']; spacing = eps / 2
def elements():
    out = []
    for k in range(5):
        a = 2 * np.pi * k / 5
        R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        out.append(('R%d' % k, R))
    for k in range(5):
        a = 2 * np.pi * k / 5  # mirror plane at azimuth pi k / 5: reflect angle phi -> 2 alpha - phi
        M = np.array([[np.cos(a), np.sin(a), 0], [np.sin(a), -np.cos(a), 0], [0, 0, 1]])
        out.append(('M%d' % k, M))
    return out
G = elements()
P = V[sv[d['pairs/sample'][:]]]; Q = V[sv[d['pairs/image'][:]]]
best = np.full(len(P), np.inf)
for name, g in G[1:]:
    best = np.minimum(best, np.linalg.norm(P @ g.T - Q, axis=1))
print('pairs %d, within 2 spacings of a non-identity element: %.4f (spacing %.4f)' % (len(P), np.mean(best <= 2 * spacing), spacing))
if 'symmetry_maps' in d:
    M = d['symmetry_maps'][:]; info = d['symmetry_map_info'][:]
    for gi in range(M.shape[0]):
        u = np.nonzero(M[gi] >= 0)[0]
        p = V[npv[u]]; q = V[npv[M[gi, u]]]
        fr = [(name, np.mean(np.linalg.norm(p @ g.T - q, axis=1) <= 2 * spacing)) for name, g in G]
        fr.sort(key=lambda t: -t[1])
        print('map %d: orientation %+d, members %d, domain %d samples / %d vertices of %d; best %s %.3f, next %s %.3f' %
              (gi, info[gi, 0], info[gi, 1], info[gi, 2], info[gi, 3], M.shape[1], fr[0][0], fr[0][1], fr[1][0], fr[1][1]))
