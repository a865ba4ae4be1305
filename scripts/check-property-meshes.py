#!/usr/bin/env python3
"""Compares `alankar check` of every solid the property tests made (PROPERTY_MESHES=DIR
cargo test --release --test properties) with trimesh, an independent reader: both must
call each one valid (trimesh: watertight, consistently wound, one body, positive
volume; alankar: "a valid solid"), and their volumes, and the build report's, agree
within 0.01%. Also runs prusa-slicer --info on each (manifold = yes, one part). Prints
a line per mesh and a summary; exits 1 on any disagreement or when there are none.

usage: check-property-meshes.py DIR
"""
import concurrent.futures
import glob
import json
import os
import subprocess
import sys

import trimesh

meshes = sorted(glob.glob(os.path.join(sys.argv[1], "case-*.stl")))
if not meshes:
    print("no meshes: run the property tests with PROPERTY_MESHES set")
    sys.exit(1)


def examine(stl):
    """(whether all agree, the volumes' worst relative difference, the line to print)."""
    name = os.path.basename(stl)
    built = json.load(open(stl[:-4] + ".json"))["volume_mm3"]
    out = stl[:-4] + ".check.json"
    said = subprocess.run(["./target/release/alankar", "check", stl, "--json", out],
                          capture_output=True, text=True)
    ours = json.load(open(out))
    our_valid = said.returncode == 0 and ours["valid"] and "a valid solid" in said.stdout
    our_volume = ours["checks"]["volume_mm3"]
    mesh = trimesh.load(stl, force="mesh")
    bodies = len(mesh.split(only_watertight=False))
    their_valid = mesh.is_watertight and mesh.is_winding_consistent and bodies == 1 and mesh.volume > 0
    info = subprocess.run(["prusa-slicer", "--info", stl], capture_output=True, text=True).stdout
    prusa_valid = "manifold = yes" in info and "number_of_parts =  1" in info
    rel = max(abs(our_volume - mesh.volume), abs(built - mesh.volume)) / mesh.volume
    ok = our_valid and their_valid and prusa_valid and rel < 1e-4
    return ok, rel, (f"{'ok  ' if ok else 'FAIL'} {name}: {len(mesh.faces)} faces; alankar valid {our_valid}, "
                     f"volume {our_volume:.4f}; trimesh watertight {mesh.is_watertight}, wound "
                     f"{mesh.is_winding_consistent}, bodies {bodies}, volume {mesh.volume:.4f}; prusa-slicer "
                     f"manifold {prusa_valid}; built {built:.4f} ({rel:.1e} off)")


# Each mesh on its own process, as many at once as the machine has cores, printed in order.
bad = 0
worst = 0.0
with concurrent.futures.ProcessPoolExecutor(max_workers=os.cpu_count()) as pool:
    for ok, rel, line in pool.map(examine, meshes):
        bad += not ok
        worst = max(worst, rel)
        print(line)
print(f"{len(meshes)} meshes, {bad} disagreements, volumes within {worst:.1e} of trimesh's")
sys.exit(1 if bad else 0)
