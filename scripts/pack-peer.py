#!/usr/bin/env python3
"""The peer for `cargo bench --bench pack`: gmsh's Frontal-Delaunay (Mesh.Algorithm = 6)
on the same test surfaces and sizes as `alankar pack`. Writes the surface triangles as
OBJ and prints one JSON line: the wall time of gmsh's 2D meshing alone.

usage: pack-peer.py SURFACE SPACING OUT.obj [--graded]
"""
import json
import sys
import time

import gmsh


def main():
    surface, h, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
    graded = "--graded" in sys.argv[4:]
    gmsh.initialize(["-noenv"])
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    gmsh.model.add(surface)
    occ = gmsh.model.occ
    if surface == "disk":
        occ.addDisk(0, 0, 0, 1, 1)
    elif surface == "square":
        occ.addRectangle(0, 0, 0, 1, 1)
    elif surface == "cylinder":
        occ.addCylinder(0, 0, 0, 0, 0, 2, 0.5)
    elif surface == "sphere":
        occ.addSphere(0, 0, 0, 1)
    elif surface == "torus":
        occ.addTorus(0, 0, 0, 1, 0.3)
    else:
        raise SystemExit(f"unknown surface {surface}")
    occ.synchronize()
    # The faces to mesh: the cylinder's side only (it is open); every face otherwise.
    faces = [t for (d, t) in gmsh.model.getEntities(2)]
    if surface == "cylinder":
        def spans_height(t):
            box = gmsh.model.getBoundingBox(2, t)
            return box[5] - box[2] > 1.0
        faces = [t for t in faces if spans_height(t)]
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    if graded:
        gmsh.model.mesh.setSizeCallback(lambda dim, tag, x, y, z, lc: h * (0.2 + abs(x)))
        gmsh.option.setNumber("Mesh.MeshSizeMin", 0.2 * h)
        gmsh.option.setNumber("Mesh.MeshSizeMax", 1.2 * h)
    else:
        gmsh.option.setNumber("Mesh.MeshSizeMin", h)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
    t0 = time.perf_counter()
    gmsh.model.mesh.generate(2)
    wall = time.perf_counter() - t0
    tags, coords, _ = gmsh.model.mesh.getNodes()
    index = {int(t): i for i, t in enumerate(tags)}
    tris = []
    for f in faces:
        types, _, nodes = gmsh.model.mesh.getElements(2, f)
        for ty, ns in zip(types, nodes):
            if ty == 2:
                ns = [int(n) for n in ns]
                tris.extend(ns[k:k + 3] for k in range(0, len(ns), 3))
    used = sorted({n for t in tris for n in t})
    local = {n: i + 1 for i, n in enumerate(used)}
    with open(out, "w") as fh:
        for n in used:
            i = index[n]
            fh.write(f"v {coords[3 * i]} {coords[3 * i + 1]} {coords[3 * i + 2]}\n")
        for t in tris:
            fh.write(f"f {local[t[0]]} {local[t[1]]} {local[t[2]]}\n")
    gmsh.finalize()
    print(json.dumps({"wall_ms": wall * 1e3, "nodes": len(used), "triangles": len(tris)}))


if __name__ == "__main__":
    main()
