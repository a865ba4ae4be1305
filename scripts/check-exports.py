#!/usr/bin/env python3
"""Reads a design's 3MF, OBJ and STL with trimesh (an independent reader) and compares
each with what Alankar reported: one watertight, consistently wound body whose volume
agrees with the report within 0.01%. Prints one line; exits 1 on any disagreement.

usage: check-exports.py REPORT.json FILE.3mf FILE.obj FILE.stl
"""
import json
import sys

import trimesh

report = json.load(open(sys.argv[1]))
want = report["volume_mm3"]
ok = True
parts = []
for path in sys.argv[2:]:
    mesh = trimesh.load(path, force="mesh")
    bodies = len(mesh.split(only_watertight=False))
    rel = abs(mesh.volume - want) / want
    good = mesh.is_watertight and mesh.is_winding_consistent and bodies == 1 and rel < 1e-4
    ok &= good
    parts.append(
        f"{path.rsplit('.', 1)[1]}: {len(mesh.faces)} faces, watertight {mesh.is_watertight}, "
        f"bodies {bodies}, volume {mesh.volume:.4f} ({rel:.1e} off)"
    )
print("trimesh " + "; ".join(parts))
sys.exit(0 if ok else 1)
