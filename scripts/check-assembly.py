#!/usr/bin/env python3
"""An assembly's files read by independent tools (issue 27).

  check-assembly.py REPORT.json ASSEMBLY.3mf ASSEMBLY.stl

- lib3mf, strict: no warning; as many mesh objects as the report's distinct parts, each
  manifold and oriented and of the bill's volume; as many build items as parts.
- trimesh: the 3MF as as many bodies as the report's parts, each watertight and of its
  part's volume; the STL of the same volume in all.
- trimesh: every two bodies whose boxes come within the clearance (and 0.1 mm): no vertex
  of one inside the other, and the least distance from a vertex of either to the other's
  surface at least the clearance (the report's least gap, independently).

Prints one line; exits 1 on any disagreement.
"""
import json
import sys

import lib3mf
import numpy as np
import trimesh
from trimesh.proximity import signed_distance


def main(report_path, mf_path, stl_path):
    report = json.load(open(report_path))
    bill = report["bill"]
    clearance = report["clearance_mm"]
    problems = []

    model = lib3mf.get_wrapper().CreateModel()
    reader = model.QueryReader("3mf")
    reader.SetStrictModeActive(True)
    reader.ReadFromFile(mf_path)
    warnings = reader.GetWarningCount()
    objects = []
    it = model.GetMeshObjects()
    while it.MoveNext():
        objects.append(it.GetCurrentMeshObject())
    items = model.GetBuildItems()
    n_items = 0
    while items.MoveNext():
        n_items += 1
    if warnings or len(objects) != len(bill) or n_items != report["parts"]:
        problems.append(f"lib3mf: {warnings} warnings, {len(objects)} objects, {n_items} items")
    for o, line in zip(objects, bill):
        v = o.GetVertices()
        vol = 0.0
        for t in o.GetTriangleIndices():
            a, b, c = (np.array(v[i].Coordinates, dtype=float) for i in t.Indices)
            vol += np.dot(a, np.cross(b, c)) / 6.0
        if not o.IsManifoldAndOriented() or abs(vol - line["volume_mm3"]) > 1e-5 * line["volume_mm3"]:
            problems.append(f"lib3mf: object {o.GetName()!r} volume {vol} against {line['volume_mm3']}")

    bodies = trimesh.load(mf_path).dump()
    each = sorted(line["volume_mm3"] for line in bill for _ in range(line["count"]))
    got = sorted(b.volume for b in bodies)
    if len(bodies) != report["parts"] or not all(b.is_watertight for b in bodies):
        problems.append(f"trimesh: {len(bodies)} bodies, watertight {all(b.is_watertight for b in bodies)}")
    elif max(abs(g - w) / w for g, w in zip(got, each)) > 1e-5:
        problems.append("trimesh: a body's volume is not its part's")
    stl = trimesh.load(stl_path)
    if abs(stl.volume - sum(each)) > 1e-4 * sum(each):
        problems.append(f"trimesh: the STL's volume {stl.volume} against {sum(each)}")

    boxes = [b.bounds for b in bodies]
    reach = clearance + 0.1
    order = sorted(range(len(bodies)), key=lambda i: boxes[i][0][0])
    least, pairs = np.inf, 0
    for k, i in enumerate(order):
        for j in order[k + 1:]:
            if boxes[j][0][0] > boxes[i][1][0] + reach:
                break
            gap = np.maximum(boxes[i][0] - boxes[j][1], boxes[j][0] - boxes[i][1]).max()
            if gap > reach:
                continue
            pairs += 1
            # signed_distance is positive inside: a vertex inside the other body is a clash.
            d = max(signed_distance(bodies[i], bodies[j].vertices).max(),
                    signed_distance(bodies[j], bodies[i].vertices).max())
            least = min(least, -d)
    if (report["least_gap_mm"] is None) != (pairs == 0):
        problems.append(f"the report's least gap {report['least_gap_mm']} with {pairs} near pairs")
    if least < clearance - 1e-6:
        problems.append(f"trimesh: two parts {least:.4f} mm apart, under the clearance {clearance}")
    line = (f"lib3mf strict {warnings} warnings, {len(objects)} objects, {n_items} items; trimesh "
            f"{len(bodies)} watertight bodies of the bill's volumes, STL {stl.volume:.3f} mm³; "
            f"{pairs} near pairs, least gap {least:.4f} mm (report {report['least_gap_mm']}, clearance {clearance})")
    if problems:
        print("; ".join(problems) + "; " + line)
        sys.exit(1)
    print(line)


if __name__ == "__main__":
    main(*sys.argv[1:4])
