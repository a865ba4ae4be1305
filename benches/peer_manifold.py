#!/usr/bin/env python3
"""The peer of benches/peer.rs: the same bangle, ring or jhumka job hand-scripted on the C++
Manifold library (manifold3d from PyPI). Reads a job written by the Rust bench — the band's
radii, width and faceting (a ring's section of two arcs, revolved), and every motif outline
laid on the unrolled sheet (mm, x around from the seam, y across) grouped by its extent
along the face's normals — extrudes each motif, refines it, warps it onto the face,
batch-unions each group and adds or cuts it. Prints one JSON line: the
geometry time (ms, median of the runs), triangles and volume.

usage: peer_manifold.py JOB.json [RUNS]
"""
import json
import math
import statistics
import sys
import time

import manifold3d as m3d
import numpy as np

job = json.load(open(sys.argv[1]))
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
RING = job.get("kind") == "ring"
BELL = job.get("kind") == "bell"
if not RING and not BELL:
    R, r, W = job["outer_radius"], job["inner_radius"], job["width"]


def arc_points(arc, tol):
    """An arc of the ring's section, inscribed within tol: (r, z) from its start to end."""
    if arc is None:
        return None
    (cx, cz), rho, a, b = arc["centre"], arc["radius"], arc["from"], arc["to"]
    n = max(2, math.ceil(abs(b - a) / (2 * math.acos(max(-1.0, 1 - tol / rho)))))
    return [(cx + rho * math.cos(a + (b - a) * k / n), cz + rho * math.sin(a + (b - a) * k / n))
            for k in range(n + 1)]


def ring_band():
    """The ring's section (bore arc up, outer arc down) revolved within the tolerance."""
    tol, r, w = job["tolerance"], job["inner_radius"], job["width"]
    c, e = job["comfort"], job["edge"]
    bore = arc_points(job["bore_arc"], tol) or [(r + c, 0.0), (r, w / 2), (r + c, w)]
    outer = arc_points(job["outer_arc"], tol) or [(r + e, 0.0), (r + job["thickness"], w / 2), (r + e, w)]
    section = outer + bore[::-1]  # counter-clockwise in (r, z)
    rr = r + job["thickness"]
    segments = math.ceil(math.pi / math.acos(1 - tol / rr))
    return m3d.CrossSection([section]).revolve(segments), rr


def ring_wrap(v):
    """Sheet (x round, y across, h off the face) onto the ring's domed face."""
    v = np.array(v, dtype=np.float64, copy=True)
    u, t, h = v[:, 0] / job["mm_per_u"], v[:, 1] / job["mm_per_v"], v[:, 2]
    a = job["outer_arc"]
    if a is None:
        rad = job["inner_radius"] + job["thickness"] + h
        z = t * job["width"]
    else:
        phi = a["from"] + (a["to"] - a["from"]) * t
        rad = a["centre"][0] + (a["radius"] + h) * np.cos(phi)
        z = a["centre"][1] + (a["radius"] + h) * np.sin(phi)
    out = np.empty_like(v)
    out[:, 0] = rad * np.cos(2 * math.pi * u)
    out[:, 1] = rad * np.sin(2 * math.pi * u)
    out[:, 2] = z
    return out


def bell_parts():
    """The plain bell and its loop, imported from the meshes given, unioned."""
    parts = [m3d.Manifold(m3d.Mesh(vert_properties=np.array(p["vertices"], dtype=np.float32),
                                   tri_verts=np.array(p["triangles"], dtype=np.uint32)))
             for p in job["parts"]]
    return m3d.Manifold.batch_boolean(parts, m3d.OpType.Add)


def bell_wrap(v):
    """Sheet (x round, y up the bell, h off the face) onto the bell's face."""
    v = np.array(v, dtype=np.float64, copy=True)
    prof = PROFILE
    u = v[:, 0] / job["mm_per_u"]
    t = np.clip(v[:, 1] / job["mm_per_v"], 0.0, 1.0)
    h = v[:, 2]
    rad = np.interp(t, prof[:, 0], prof[:, 1]) + h * np.interp(t, prof[:, 0], prof[:, 3])
    z = np.interp(t, prof[:, 0], prof[:, 2]) + h * np.interp(t, prof[:, 0], prof[:, 4])
    out = np.empty_like(v)
    out[:, 0] = rad * np.cos(2 * math.pi * u)
    out[:, 1] = rad * np.sin(2 * math.pi * u)
    out[:, 2] = z
    return out


PROFILE = np.array(job["profile"]) if BELL else None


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
    if RING:
        band, rr = ring_band()
        edge, warp = math.sqrt(8 * rr * job["tolerance"]), ring_wrap
    elif BELL:
        band, edge, warp = bell_parts(), job["edge"], bell_wrap
    else:
        band = m3d.Manifold.cylinder(W, R, R, job["segments"]).__sub__(
            m3d.Manifold.cylinder(W, r, r, job["segments"]).translate((0, 0, 0)))
        edge, warp = job["edge"], wrap
    adds, cuts = [band], []
    for g in job["groups"]:
        lo, hi = g["low"], g["high"]
        pieces = []
        for poly in g["outlines"]:
            solid = (m3d.CrossSection([poly]).extrude(hi - lo).translate((0, 0, lo))
                     .refine_to_length(edge).warp_batch(warp))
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
