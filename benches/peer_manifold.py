#!/usr/bin/env python3
"""The peer of benches/peer.rs: the same bangle job hand-scripted on the C++ Manifold
library (manifold3d from PyPI). Reads a job written by the Rust bench — the band's radii,
width and faceting, and every motif outline laid on the unrolled sheet (mm, x around from
the seam, y across) grouped by its radial extent — extrudes each motif, refines it, warps
it onto the band, batch-unions each group and adds or cuts it. Prints one JSON line: the
geometry time (ms, median of the runs), triangles and volume.

usage: peer_manifold.py JOB.json [RUNS]
"""
import json
import statistics
import sys
import time

import manifold3d as m3d
import numpy as np

job = json.load(open(sys.argv[1]))
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
R, r, W = job["outer_radius"], job["inner_radius"], job["width"]


def wrap(v):
    v = np.array(v, dtype=np.float64, copy=True)
    angle = v[:, 0] / R
    radius = R + v[:, 2]
    out = np.empty_like(v)
    out[:, 0] = radius * np.cos(angle)
    out[:, 1] = radius * np.sin(angle)
    out[:, 2] = v[:, 1]
    return out


def build():
    band = m3d.Manifold.cylinder(W, R, R, job["segments"]).__sub__(
        m3d.Manifold.cylinder(W, r, r, job["segments"]).translate((0, 0, 0)))
    adds, cuts = [band], []
    for g in job["groups"]:
        lo, hi = g["low"], g["high"]
        pieces = []
        for poly in g["outlines"]:
            solid = (m3d.CrossSection([poly]).extrude(hi - lo).translate((0, 0, lo))
                     .refine_to_length(job["edge"]).warp_batch(wrap))
            pieces.append(solid)
        if pieces:
            body = m3d.Manifold.batch_boolean(pieces, m3d.OpType.Add)
            (cuts if g["cuts"] else adds).append(body)
    result = m3d.Manifold.batch_boolean(adds, m3d.OpType.Add)
    for c in cuts:
        result = result - c
    return result


times = []
for _ in range(runs):
    t = time.perf_counter()
    result = build()
    mesh = result.to_mesh()
    times.append((time.perf_counter() - t) * 1e3)
print(json.dumps({
    "ms": statistics.median(times),
    "min_ms": min(times),
    "triangles": int(len(mesh.tri_verts)),
    "volume_mm3": result.volume(),
}))
