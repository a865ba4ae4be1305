"""Reads a DXF with ezdxf (an independent reader) and prints its audit and its loops.

Usage: check-dxf.py FILE.dxf LOOPS
Exits 1 unless ezdxf's audit finds no errors, every entity is a closed POLYLINE, and the
motif loops (all layers but SHEET) number LOOPS.
"""
import sys
from collections import Counter

from ezdxf import recover

path, want = sys.argv[1], int(sys.argv[2])
doc, auditor = recover.readfile(path)
layers = Counter()
open_ = 0
for e in doc.modelspace():
    if e.dxftype() != "POLYLINE" or not e.is_closed or len(list(e.vertices)) < 3:
        open_ += 1
    layers[e.dxf.layer] += 1
loops = sum(n for layer, n in layers.items() if layer != "SHEET")
print(f"ezdxf {doc.dxfversion}: audit errors {len(auditor.errors)}, "
      f"not closed polylines {open_}, loops {dict(layers)}")
sys.exit(0 if not auditor.errors and open_ == 0 and loops == want and layers["SHEET"] == 1 else 1)
