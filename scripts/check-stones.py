#!/usr/bin/env python3
"""Reads a design's metal and its stones (`alankar build --stones`) with trimesh and
manifold3d (independent of Alankar) and checks what the report says of them: as many
stones as reported, each a watertight, consistently wound body of the reported volume
(0.01%); none inside the metal or inside another (their intersections' volumes under a
millionth of the stone's). Prints one line; exits 1 on any disagreement.

usage: check-stones.py REPORT.json METAL.stl STONES.stl
"""
import json
import sys

import manifold3d
import numpy as np
import trimesh

report = json.load(open(sys.argv[1]))["stones"]
metal = trimesh.load(sys.argv[2], force="mesh")
stones = trimesh.load(sys.argv[3], force="mesh").split(only_watertight=False)


def solid(m):
    return manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.asarray(m.vertices, dtype=np.float32),
            tri_verts=np.asarray(m.faces, dtype=np.uint32),
        )
    )


ok = len(stones) == report["count"]
worst_volume, worst_metal, worst_pair = 0.0, 0.0, 0.0
metal_solid = solid(metal)
wanted = sorted(s["volume_mm3"] for s in report["stones"])
got = sorted(s.volume for s in stones)
for w, g in zip(wanted, got):
    worst_volume = max(worst_volume, abs(g - w) / w)
solids = [solid(s) for s in stones]
for k, (s, m) in enumerate(zip(stones, solids)):
    ok &= s.is_watertight and s.is_winding_consistent and s.volume > 0
    worst_metal = max(worst_metal, (m ^ metal_solid).volume() / s.volume)
    for other in solids[k + 1 :]:
        worst_pair = max(worst_pair, (m ^ other).volume() / s.volume)
ok &= worst_volume < 1e-4 and worst_metal < 1e-6 and worst_pair < 1e-6
print(
    f"trimesh {len(stones)} stones (report {report['count']}), each watertight and wound alike: "
    f"{all(s.is_watertight and s.is_winding_consistent for s in stones)}, volumes within "
    f"{worst_volume:.1e} of the report; manifold3d: inside the metal {worst_metal:.1e}, "
    f"inside another stone {worst_pair:.1e} of a stone's volume"
)
sys.exit(0 if ok else 1)
