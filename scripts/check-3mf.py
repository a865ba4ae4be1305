#!/usr/bin/env python3
"""The 3MF Consortium's reference reader, lib3mf (PyPI), on our 3MF files (issue 30).

  check-3mf.py DIR      every DIR/NAME.3mf read in strict mode beside DIR/NAME.json (the
                        build report of the same design): no warning; each mesh object
                        manifold and oriented; the triangles and the volume the report
                        gives (volume within 1e-6 relative); metadata Title, Application,
                        CreationDate; a base material for the object; the package
                        thumbnail present and a PNG.
  check-3mf.py --foreign DIR ALANKAR
                        lib3mf writes a 3MF of two objects (a 10 mm cube, a 4 × 5 × 6 mm
                        box turned 90° about z and moved by a transform, the box a
                        component of its object) and `ALANKAR check --json` must find both,
                        with their volumes, valid and apart.

Prints a line per file; exits 1 on any disagreement.
"""
import ctypes
import json
import os
import subprocess
import sys

import lib3mf

W = lib3mf.get_wrapper()
failures = 0


def say(ok, line):
    global failures
    print(("ok   " if ok else "FAIL ") + line, flush=True)
    failures += 0 if ok else 1


def volume(obj):
    """The signed volume of a lib3mf mesh object, by the divergence theorem."""
    v = obj.GetVertices()
    total = 0.0
    for t in obj.GetTriangleIndices():
        a, b, c = (v[i].Coordinates for i in t.Indices)
        total += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                  + a[2] * (b[0] * c[1] - b[1] * c[0]))
    return total / 6.0


def read_strict(path):
    model = W.CreateModel()
    reader = model.QueryReader("3mf")
    reader.SetStrictModeActive(True)
    reader.ReadFromFile(path)
    warnings = [reader.GetWarning(i) for i in range(reader.GetWarningCount())]
    return model, warnings


def ours(folder):
    # An assembly's 3MF (assembly-NAME.3mf) is read by check-assembly.py.
    names = sorted(f[:-4] for f in os.listdir(folder) if f.endswith(".3mf") and not f.startswith("assembly-"))
    if not names:
        say(False, f"no 3MF files in {folder}")
    for name in names:
        path = os.path.join(folder, name + ".3mf")
        report = json.load(open(os.path.join(folder, name + ".json")))
        try:
            model, warnings = read_strict(path)
        except lib3mf.ELib3MFException as e:
            say(False, f"{name}: lib3mf strict refuses it: {e}")
            continue
        objects = []
        it = model.GetMeshObjects()
        while it.MoveNext():
            objects.append(it.GetCurrentMeshObject())
        meta = model.GetMetaDataGroup()
        keys = {meta.GetMetaData(i).GetName() for i in range(meta.GetMetaDataCount())}
        groups, materials = model.GetBaseMaterialGroups(), 0
        while groups.MoveNext():
            materials += 1
            bases = groups.GetCurrentBaseMaterialGroup().GetCount()
        thumb = model.HasPackageThumbnailAttachment()
        png = False
        if thumb:
            buf = model.GetPackageThumbnailAttachment().WriteToBuffer()
            png = bytes(buf[:8]) == b"\x89PNG\r\n\x1a\n"
        # The metal first, then each stone an object of its own, of its own material.
        stones = report.get("stones", {}).get("stones", [])
        scale = report.get("shrinkage_scale", 1.0) ** 3
        want = [(report["triangles"], report["volume_mm3"])] + [(None, s["volume_mm3"] * scale) for s in stones]
        n = len(want)
        good = not warnings and len(objects) == n and materials == 1 and bases == n and thumb and png
        good &= {"Title", "Application", "CreationDate", "Description"} <= keys
        parts = []
        for o, (want_tris, want_vol) in zip(objects, want):
            vol = volume(o)
            rel = abs(vol - want_vol) / want_vol
            mo = o.IsManifoldAndOriented()
            tris = o.GetTriangleCount()
            good &= mo and (want_tris is None or tris == want_tris) and rel < 1e-6
            if want_tris is None:
                continue
            parts.append(f"{o.GetName()!r}: {tris} triangles (report {report['triangles']}), manifold and oriented {mo}, "
                         f"volume {vol:.4f} mm³ ({rel:.1e} off the report's {report['volume_mm3']:.4f})")
        if stones:
            parts.append(f"{len(stones)} stones, each manifold, oriented and of the report's volume: {good}")
        say(good, f"{name}: lib3mf strict, {len(warnings)} warnings {warnings[:2]}; {len(objects)} objects: "
            + "; ".join(parts) + f"; {materials} material group; metadata {sorted(keys)}; thumbnail {'PNG' if png else thumb}")


def position(x, y, z):
    p = lib3mf.Position()
    p.Coordinates[0], p.Coordinates[1], p.Coordinates[2] = x, y, z
    return p


def triangle(a, b, c):
    t = lib3mf.Triangle()
    t.Indices[0], t.Indices[1], t.Indices[2] = a, b, c
    return t


def box(model, name, sx, sy, sz):
    """An outward-wound box of sx × sy × sz mm from the origin, as a lib3mf mesh object."""
    mesh = model.AddMeshObject()
    mesh.SetName(name)
    v = [position(x * sx, y * sy, z * sz) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    faces = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
             (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    mesh.SetGeometry(v, [triangle(*f) for f in faces])
    return mesh


def transform(rows):
    t = lib3mf.Transform()
    for i in range(4):
        for j in range(3):
            t.Fields[i][j] = rows[i][j]
    return t


def foreign(folder, binary):
    model = W.CreateModel()
    identity = transform([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]])
    cube = box(model, "cube", 10, 10, 10)
    model.AddBuildItem(cube, identity)
    inner = box(model, "block", 4, 5, 6)
    holder = model.AddComponentsObject()
    holder.SetName("block on a turn")
    # The block turned 90° about z inside its object, then the item moved by (30, 0, 0).
    holder.AddComponent(inner, transform([[0, 1, 0], [-1, 0, 0], [0, 0, 1], [0, 0, 0]]))
    model.AddBuildItem(holder, transform([[1, 0, 0], [0, 1, 0], [0, 0, 1], [30, 0, 0]]))
    path = os.path.join(folder, "lib3mf-two-objects.3mf")
    model.QueryWriter("3mf").WriteToFile(path)
    out = os.path.join(folder, "lib3mf-two-objects.json")
    said = subprocess.run([binary, "check", path, "--json", out], capture_output=True, text=True, encoding="utf-8")
    print(said.stdout.strip())
    doc = json.load(open(out)) if os.path.exists(out) else {}
    bodies = doc.get("bodies", [])
    vols = sorted(round(b["volume_mm3"], 6) for b in bodies)
    (lo, hi) = (None, None)
    size = doc.get("size_mm")
    # The block, turned, spans x from -5 to 0, moved to 25 to 30: the whole is 30 wide.
    good = said.returncode == 0 and len(bodies) == 2 and vols == [120.0, 1000.0] and doc.get("valid")
    good &= size is not None and abs(size[0] - 30) < 1e-9 and abs(size[1] - 10) < 1e-9
    say(good, f"a 3MF lib3mf wrote, two objects (one of components) and transforms: alankar check finds "
        f"{len(bodies)} bodies of {vols} mm³, size {size}, exit {said.returncode}")


if sys.argv[1] == "--foreign":
    foreign(sys.argv[2], sys.argv[3])
else:
    ours(sys.argv[1])
sys.exit(1 if failures else 0)
