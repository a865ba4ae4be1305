#!/usr/bin/env python3
"""Builds the plausible designs that tests/plausible.rs writes (PLAUSIBLE_WRITE=DIR), each
with `alankar build` in a process of its own, bounded in time and memory, on every core;
prints the share built per piece kind and the refusals grouped by cause, and lists every
case that failed (an invalid solid, an internal error, a crash, or over its bounds). Each
solid is written beside its design with its report (case-K-KIND.stl, .json), so
`scripts/check-property-meshes.py DIR` checks them all with trimesh and prusa-slicer.

  PLAUSIBLE_CASES=1000 PLAUSIBLE_WRITE=target/plausible cargo test --release --test plausible
  python3 scripts/plausible.py target/plausible [--binary target/release/alankar]
"""
import argparse, collections, concurrent.futures, glob, os, re, resource, subprocess, time

ap = argparse.ArgumentParser()
ap.add_argument("dir")
ap.add_argument("--binary", default="target/release/alankar")
ap.add_argument("--seconds", type=float, default=120)
ap.add_argument("--memory-mb", type=int, default=6000)
a = ap.parse_args()


def bounded():
    limit = a.memory_mb * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def one(path):
    kind = re.search(r"case-\d+-(\w+)\.toml$", path).group(1)
    t = time.time()
    try:
        p = subprocess.run([a.binary, "build", path, "-o", path[:-5] + ".stl", "--report", path[:-5] + ".json"],
                           capture_output=True,
                           text=True, timeout=a.seconds, preexec_fn=bounded)
    except subprocess.TimeoutExpired:
        return path, kind, "failed", f"over {a.seconds:.0f} s", time.time() - t
    said = (p.stderr.strip().splitlines() or [""])[-1]
    if p.returncode == 0:
        ok = "no self-intersections" in p.stdout and "manifold" in p.stdout
        return path, kind, "built" if ok else "failed", p.stdout.strip().splitlines()[0], time.time() - t
    if p.returncode == 2:
        return path, kind, "refused", said, time.time() - t
    return path, kind, "failed", f"exit {p.returncode}: {said[:200]}", time.time() - t


def cause(m):
    m = re.sub(r"^error: [^:]*: ", "", m)
    m = re.sub(r'"[^"]*"', '"…"', m)
    return re.sub(r"-?\d+(\.\d+)?", "#", m)[:150]


paths = sorted(glob.glob(os.path.join(a.dir, "case-*.toml")))
with concurrent.futures.ThreadPoolExecutor(os.cpu_count()) as pool:
    results = list(pool.map(one, paths))
kinds = collections.defaultdict(collections.Counter)
causes = collections.Counter()
for path, kind, outcome, said, secs in results:
    kinds[kind][outcome] += 1
    if outcome == "refused":
        causes[(cause(said), kind)] += 1
built = sum(k["built"] for k in kinds.values())
print(f"plausible designs: {built} of {len(results)} built ({100 * built / max(1, len(results)):.1f}%)")
for kind in sorted(kinds):
    c = kinds[kind]
    n = sum(c.values())
    print(f"  {kind:9} {c['built']:4} of {n:4} built ({100 * c['built'] / n:5.1f}%), {c['refused']} refused, {c['failed']} failed")
for (c, kind), n in causes.most_common():
    print(f"  refused {n:3}x (first on a {kind}): {c}")
slow = sorted(results, key=lambda r: -r[4])[:5]
print("slowest: " + ", ".join(f"{os.path.basename(r[0])} {r[4]:.1f} s" for r in slow))
for path, kind, outcome, said, secs in results:
    if outcome == "failed":
        print(f"FAILED {os.path.basename(path)}: {said}")
