#!/usr/bin/env python3
"""Seeds the fuzz corpora: design files and sketches from designs/ (and the numbered
regressions from tests/regressions/), and small meshes
(a tetrahedron and a cube, closed and broken) in binary STL, ASCII STL, 3MF and OBJ.
Each mesh input starts with one byte that picks its reader (0 STL, 1 3MF, 2 OBJ)."""
import io, pathlib, struct, zipfile

here = pathlib.Path(__file__).resolve().parent
designs = here.parent / "designs"
corpus = here / "corpus"

def put(target, name, data):
    d = corpus / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())

for f in sorted(designs.glob("*.toml")):
    put("design", f.name, f.read_text())
    put("pipeline", f.name, f.read_text())
# The numbered regressions: each once broke the build.
for f in sorted((here.parent / "tests" / "regressions").glob("*.toml")):
    put("design", f.name, f.read_text())
    put("pipeline", f.name, f.read_text())
for f in sorted((designs / "sketches").glob("*.toml")):
    put("sketch", f.name, f.read_text())

tet_v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
tet_f = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
cube_v = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
cube_f = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
          (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
meshes = {"tet": (tet_v, tet_f), "cube": (cube_v, cube_f),
          "open": (tet_v, tet_f[:3]), "flipped": (tet_v, tet_f[:3] + [(0, 2, 3)])}

def stl_binary(v, f):
    out = bytearray(80) + struct.pack("<I", len(f))
    for t in f:
        out += struct.pack("<3f", 0, 0, 0)
        for i in t:
            out += struct.pack("<3f", *v[i])
        out += b"\0\0"
    return bytes(out)

def stl_ascii(v, f):
    s = "solid fuzz\n"
    for t in f:
        s += " facet normal 0 0 0\n  outer loop\n"
        s += "".join("   vertex %g %g %g\n" % v[i] for i in t)
        s += "  endloop\n endfacet\n"
    return s + "endsolid fuzz\n"

def obj(v, f):
    return "".join("v %g %g %g\n" % p for p in v) + "".join(
        "f %d %d %d\n" % tuple(i + 1 for i in t) for t in f)

def three_mf(v, f, unit="millimeter"):
    model = ('<?xml version="1.0" encoding="UTF-8"?>\n'
             '<model unit="%s" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
             '<resources><object id="1" type="model"><mesh><vertices>' % unit)
    model += "".join('<vertex x="%g" y="%g" z="%g"/>' % p for p in v)
    model += "</vertices><triangles>"
    model += "".join('<triangle v1="%d" v2="%d" v3="%d"/>' % t for t in f)
    model += ('</triangles></mesh></object></resources><build>'
              '<item objectid="1" transform="2 0 0 0 2 0 0 0 2 1 1 1"/></build></model>')
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("[Content_Types].xml",
                   '<?xml version="1.0" encoding="UTF-8"?><Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
                   '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
                   '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>')
        z.writestr("_rels/.rels",
                   '<?xml version="1.0" encoding="UTF-8"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
                   '<Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>')
        z.writestr("3D/3dmodel.model", model)
    return buf.getvalue()

for name, (v, f) in meshes.items():
    put("mesh", name + ".stl", b"\0" + stl_binary(v, f))
    put("mesh", name + "-ascii.stl", b"\0" + stl_ascii(v, f).encode())
    put("mesh", name + ".3mf", b"\1" + three_mf(v, f))
    put("mesh", name + ".obj", b"\2" + obj(v, f).encode())
put("mesh", "cube-inch.3mf", b"\1" + three_mf(cube_v, cube_f, "inch"))
print("seeded", *(f"{d.name}: {len(list(d.iterdir()))}" for d in sorted(corpus.iterdir())))
