"""Reads a DXF with ezdxf (an independent reader) and prints its audit and its loops.

Usage: check-dxf.py FILE.dxf LOOPS [BEADS [WIRES]]
Exits 1 unless ezdxf's audit finds no errors, every entity is a closed POLYLINE (or a bead's
CIRCLE on the BEADS layer, of a positive radius, or a wire's centre line on the WIRE layer,
open or closed, of two points or more), the motif loops (all layers but SHEET, BEADS and
WIRE) number LOOPS, the beads BEADS and the wires WIRES (0 unless given).
"""
import sys
from collections import Counter

from ezdxf import recover

path, want = sys.argv[1], int(sys.argv[2])
want_beads = int(sys.argv[3]) if len(sys.argv) > 3 and sys.argv[3] else 0
want_wires = int(sys.argv[4]) if len(sys.argv) > 4 and sys.argv[4] else 0
doc, auditor = recover.readfile(path)
layers = Counter()
open_ = 0
for e in doc.modelspace():
    if e.dxftype() == "CIRCLE":
        if e.dxf.layer != "BEADS" or not e.dxf.radius > 0:
            open_ += 1
    elif e.dxftype() == "POLYLINE" and e.dxf.layer == "WIRE":
        if len(list(e.vertices)) < 2:
            open_ += 1
    elif e.dxftype() != "POLYLINE" or not e.is_closed or len(list(e.vertices)) < 3:
        open_ += 1
    layers[e.dxf.layer] += 1
loops = sum(n for layer, n in layers.items() if layer not in ("SHEET", "BEADS", "WIRE"))
print(f"ezdxf {doc.dxfversion}: audit errors {len(auditor.errors)}, "
      f"not closed polylines {open_}, loops {dict(layers)}")
sys.exit(0 if not auditor.errors and open_ == 0 and loops == want and layers["BEADS"] == want_beads
         and layers["WIRE"] == want_wires
         and layers["SHEET"] == 1 else 1)
