#!/usr/bin/env python3
"""Reads a design's 3MF, OBJ and STL with trimesh (an independent reader) and compares
each with what Alankar reported: one watertight, consistently wound body whose volume
agrees with the report within 0.01%; and `alankar check` of the STL with trimesh's
volume of it, within 0.01%. Prints one line; exits 1 on any disagreement.

usage: check-exports.py REPORT.json FILE.3mf FILE.obj FILE.stl
"""
import json
import subprocess
import sys

import trimesh

report = json.load(open(sys.argv[1]))
want = report["volume_mm3"]
# A piece with stones: its 3MF and OBJ hold each stone as a body of its own beside the
# metal; its STL the metal alone.
stones = report.get("stones", {}).get("stones", [])
with_stones = want + sum(s["volume_mm3"] for s in stones)
ok = True
parts = []
# What `alankar check` says of the STL, against trimesh's volume of the same file.
said = subprocess.run(["./target/release/alankar", "check", sys.argv[4]], capture_output=True, text=True)
checked = float(next(l for l in said.stdout.splitlines() if l.strip().startswith("volume:")).split()[1])
stl_volume = trimesh.load(sys.argv[4], force="mesh").volume
check_rel = abs(checked - stl_volume) / stl_volume
ok &= said.returncode == 0 and "a valid solid" in said.stdout and check_rel < 1e-4
parts.append(f"alankar check volume {checked:.4f} ({check_rel:.1e} off trimesh)")
for path in sys.argv[2:]:
    mesh = trimesh.load(path, force="mesh")
    bodies = len(mesh.split(only_watertight=False))
    stl = path.lower().endswith(".stl")
    expected = want if stl else with_stones
    rel = abs(mesh.volume - expected) / expected
    good = mesh.is_watertight and mesh.is_winding_consistent and rel < 1e-4
    good &= bodies == (1 if stl else 1 + len(stones))
    ok &= good
    parts.append(
        f"{path.rsplit('.', 1)[1]}: {len(mesh.faces)} faces, watertight {mesh.is_watertight}, "
        f"bodies {bodies}, volume {mesh.volume:.4f} ({rel:.1e} off)"
    )
print("trimesh " + "; ".join(parts))
sys.exit(0 if ok else 1)
