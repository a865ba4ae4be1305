#!/usr/bin/env bash
# Builds every design in designs/ (and lays each flat, the DXF read back by ezdxf), and every unit of the library embossed and pierced,
# with the release binary and checks each STL with two independent tools, reading their output (their exit codes say nothing about a mesh):
#   prusa-slicer --info : "manifold = yes" and "number_of_parts =  1"
#   admesh --exact      : "Total disconnected facets : 0" and no degenerate facets
# and each 3MF with lib3mf in strict mode (scripts/check-3mf.py).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT_DIR:-target/designs}
mkdir -p "$out"
cargo build --release --quiet
# check_stl FILE: prints one line; returns 0 when both tools call FILE one closed,
# manifold part.
check_stl() {
  local stl=$1 info ad manifold parts open disconnected degenerate volume
  info=$(prusa-slicer --info "$stl" 2>/dev/null || true)
  ad=$(admesh --exact "$stl" 2>&1 || true)
  manifold=$(grep -c '^manifold = yes' <<<"$info" || true)
  parts=$(sed -n 's/^number_of_parts = *//p' <<<"$info")
  open=$(grep -ci 'open_edges' <<<"$info" || true)
  disconnected=$(sed -n 's/^Total disconnected facets *: *\([0-9]*\).*/\1/p' <<<"$ad")
  degenerate=$(sed -n 's/^Degenerate facets *: *\([0-9]*\).*/\1/p' <<<"$ad")
  volume=$(sed -n 's/^volume = //p' <<<"$info")
  if [[ $manifold == 1 && $parts == 1 && $open == 0 && $disconnected == 0 && $degenerate == 0 ]]; then
    echo "prusa-slicer manifold = yes, parts = $parts, volume = $volume; admesh disconnected facets = $disconnected, degenerate = $degenerate"
  else
    echo "prusa-slicer manifold lines = $manifold, parts = '$parts', open_edges lines = $open; admesh disconnected = '$disconnected', degenerate = '$degenerate'"
    return 1
  fi
}

# one_design DESIGN: builds and checks one bundled design, printing its lines; returns 1
# when a check fails.
one_design() {
  local design=$1 name stl line info said loops fail=0
  name=$(basename "$design" .toml)
  stl="$out/$name.stl"
  ./target/release/alankar build "$design" -o "$stl" --report "$out/$name.json" \
    || { echo "FAIL $name: alankar build failed"; return 1; }
  if line=$(check_stl "$stl"); then
    echo "ok   $name: $line"
  else
    echo "FAIL $name: $line"
    fail=1
  fi
  # Stones, each a closed body apart: read back by trimesh, none inside the metal or
  # another stone (manifold3d), prusa-slicer finding as many parts as the report stones.
  if grep -q '"stones"' "$out/$name.json"; then
    local count sinfo
    ./target/release/alankar build "$design" -o "$out/$name.metal.stl" --stones "$out/$name.stones.stl" \
      --stone-map "$out/$name.map.svg" >/dev/null \
      || { echo "FAIL $name: alankar build --stones failed"; return 1; }
    # The setter's map: well-formed SVG (lxml), a numbered girdle for every stone.
    local drawn
    drawn=$(python3 -c "
import sys, lxml.etree as E
t = E.parse(sys.argv[1])
ns = {'s': 'http://www.w3.org/2000/svg'}
print(len(t.findall('.//s:path[@class=\"stone\"]', ns)), len(t.findall('.//s:text[@class=\"number\"]', ns)))
" "$out/$name.map.svg") || drawn="unreadable"
    count=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['stones']['count'])" "$out/$name.json")
    sinfo=$(prusa-slicer --info "$out/$name.stones.stl" 2>/dev/null || true)
    if line=$(python3 scripts/check-stones.py "$out/$name.json" "$out/$name.metal.stl" "$out/$name.stones.stl") \
      && grep -q '^manifold = yes' <<<"$sinfo" && grep -q "^number_of_parts = *$count$" <<<"$sinfo" \
      && [ "$drawn" = "$count $count" ]; then
      echo "ok   $name stones: $line; prusa-slicer manifold = yes, parts = $count; map: $count stones numbered"
    else
      echo "FAIL $name stones: $line; prusa-slicer: $(grep -E '^(manifold|number_of_parts)' <<<"$sinfo" | tr '\n' ' '); map (stones, numbers): $drawn"
      fail=1
    fi
  fi
  # The same solid as 3MF and OBJ: trimesh reads all three with the report's volume,
  # prusa-slicer reads the 3MF as one manifold part, and `alankar check` agrees.
  ./target/release/alankar build "$design" -o "$out/$name.3mf" >/dev/null \
    && ./target/release/alankar build "$design" -o "$out/$name.obj" >/dev/null \
    || { echo "FAIL $name: alankar build of the 3MF or OBJ failed"; return 1; }
  info=$(prusa-slicer --info "$out/$name.3mf" 2>/dev/null || true)
  # Each object of the 3MF (the metal, and each stone) one manifold part.
  local objects
  objects=$(python3 -c "import json,sys; print(1 + json.load(open(sys.argv[1])).get('stones', {}).get('count', 0))" "$out/$name.json")
  if line=$(python3 scripts/check-exports.py "$out/$name.json" "$out/$name.3mf" "$out/$name.obj" "$stl") \
    && [[ $(grep -c '^manifold = yes' <<<"$info") == "$objects" ]] && [[ $(grep -c '^number_of_parts = *1$' <<<"$info") == "$objects" ]]; then
    echo "ok   $name exports: $line; prusa-slicer 3mf: $objects objects, each manifold = yes, parts = 1"
  else
    echo "FAIL $name exports: $line; prusa-slicer 3mf: $(grep -E '^(manifold|number_of_parts)' <<<"$info" | tr '\n' ' ')"
    fail=1
  fi
  # The flat pattern, read back by ezdxf: as many closed loops as alankar drew.
  said=$(./target/release/alankar flat "$design" --dxf "$out/$name.dxf") \
    || { echo "FAIL $name: alankar flat failed"; return 1; }
  loops=$(sed -n 's/.* \([0-9]*\) closed loops.*/\1/p' <<<"$said")
  beads=$(sed -n 's/.* \([0-9]*\) beads,.*/\1/p' <<<"$said")
  wires=$(sed -n 's/.* \([0-9]*\) wires;.*/\1/p' <<<"$said")
  if line=$(python3 scripts/check-dxf.py "$out/$name.dxf" "$loops" "$beads" "$wires"); then
    echo "ok   $name flat: $loops loops, $beads beads, $wires wires; $line"
  else
    echo "FAIL $name flat: alankar drew '$loops' loops, '$beads' beads and '$wires' wires; $line"
    fail=1
  fi
  return $fail
}

# one_assembly FILE: builds an assembly (designs/assemblies/) as 3MF and STL; prusa-slicer
# and admesh find the report's parts, each closed and manifold, in the STL, and
# check-assembly.py reads the 3MF in lib3mf's strict mode and trimesh, and measures the
# least gap between parts again.
one_assembly() {
  local file=$1 name parts info ad line
  name=assembly-$(basename "$file" .toml)
  ./target/release/alankar build "$file" -o "$out/$name.3mf" --report "$out/$name.json" >/dev/null \
    && ./target/release/alankar build "$file" -o "$out/$name.stl" >/dev/null \
    || { echo "FAIL $name: alankar build failed"; return 1; }
  parts=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['parts'])" "$out/$name.json")
  info=$(prusa-slicer --info "$out/$name.stl" 2>/dev/null || true)
  # --exact for the facets (no near vertices merged); the parts counted without it (with
  # it admesh counts none).
  ad=$(admesh --exact "$out/$name.stl" 2>&1 || true)
  ad+=$'\n'$(admesh "$out/$name.stl" 2>&1 | grep 'Number of parts' || true)
  if line=$(python3 scripts/check-assembly.py "$out/$name.json" "$out/$name.3mf" "$out/$name.stl") \
    && grep -q '^manifold = yes' <<<"$info" && grep -q "^number_of_parts = *$parts$" <<<"$info" \
    && grep -q "Number of parts *: *$parts " <<<"$ad" && grep -q '^Total disconnected facets *: *0 ' <<<"$ad" \
    && grep -q '^Degenerate facets *: *0$' <<<"$ad"; then
    echo "ok   $name: $line; prusa-slicer manifold = yes, parts = $parts; admesh parts = $parts, disconnected 0, degenerate 0"
  else
    echo "FAIL $name: $line; prusa-slicer: $(grep -E '^(manifold|number_of_parts)' <<<"$info" | tr '\n' ' '); admesh: $(grep -E 'Number of parts|disconnected facets|Degenerate' <<<"$ad" | tr '\n' ' ')"
    return 1
  fi
}

# one_unit UNIT: every unit of the library, embossed and pierced (24 × 2 motifs of 3 mm
# on a 2-6 band), each STL checked.
one_unit() {
  local unit=$1 op design extra stl line fail=0
  for op in emboss pierce; do
    design="$out/units/$unit-$op.toml"
    extra=""
    [[ $op == emboss ]] && extra="height_mm = 0.4"
    printf '%s\n' "[piece]" 'kind = "bangle"' 'size = "2-6"' "width_mm = 12" "thickness_mm = 1.6" \
      "[[pattern]]" "unit = { name = \"$unit\", size_mm = 3 }" 'layout = "grid"' \
      "around = 24" "across = 2" "operation = \"$op\"" "$extra" >"$design"
    stl="$out/units/$unit-$op.stl"
    ./target/release/alankar build "$design" -o "$stl" >/dev/null \
      || { echo "FAIL unit $unit, $op: alankar build failed"; fail=1; continue; }
    if line=$(check_stl "$stl"); then
      echo "ok   unit $unit, $op: $line"
    else
      echo "FAIL unit $unit, $op: $line"
      fail=1
    fi
  done
  return $fail
}

# in_parallel FUNCTION ITEM...: FUNCTION on each item, as many at once as the machine has
# cores, each item's lines printed whole and in the items' order; returns 1 when any failed.
in_parallel() {
  local f=$1 k=0 item fail=0
  shift
  local logs
  logs=$(mktemp -d)
  for item in "$@"; do
    while (($(jobs -rp | wc -l) >= $(nproc))); do wait -n || true; done
    ( "$f" "$item" >"$logs/$k.out" 2>&1 || touch "$logs/$k.failed" ) &
    k=$((k + 1))
  done
  wait
  for ((i = 0; i < k; i++)); do
    cat "$logs/$i.out"
    [[ -e $logs/$i.failed ]] && fail=1
  done
  rm -rf "$logs"
  return $fail
}

fail=0
in_parallel one_design designs/*.toml || fail=1
in_parallel one_assembly designs/assemblies/*.toml || fail=1

# Every design's 3MF read by lib3mf, the 3MF Consortium's reader, in strict mode: no
# warning, one manifold and oriented object with the report's triangles and volume, its
# material, metadata and thumbnail. And a 3MF lib3mf wrote (two objects, components,
# transforms) read by `alankar check` with both volumes.
if python3 scripts/check-3mf.py "$out"; then
  echo "ok   every design's 3MF reads in lib3mf's strict mode"
else
  fail=1
fi
mkdir -p "$out/foreign"
python3 scripts/check-3mf.py --foreign "$out/foreign" ./target/release/alankar | tail -1 || fail=1

mkdir -p "$out/units"
# shellcheck disable=SC2046
in_parallel one_unit $(./target/release/alankar units --names) || fail=1

# The checks must be able to fail: a band with one facet removed is refused.
python3 - "$out/bangle-plain.stl" "$out/broken.stl" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
n = struct.unpack_from("<I", data, 80)[0]
open(sys.argv[2], "wb").write(data[:80] + struct.pack("<I", n - 1) + data[84:84 + 50 * (n - 1)])
PY
if line=$(check_stl "$out/broken.stl"); then
  echo "FAIL the checks passed a band with a facet missing: $line"
  fail=1
else
  echo "ok   a band with a facet missing is refused: $line"
fi
said=$(./target/release/alankar check "$out/broken.stl" || true)
if grep -q 'closed:     NO' <<<"$said" && ! ./target/release/alankar check "$out/broken.stl" >/dev/null; then
  echo "ok   alankar check refuses it too: $(grep verdict <<<"$said")"
else
  echo "FAIL alankar check passed the band with a facet missing"
  fail=1
fi
exit $fail
