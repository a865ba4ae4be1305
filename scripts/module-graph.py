#!/usr/bin/env python3
"""The library's module graph, from what each top-level module of crates/alankar/src
names of the others (`crate::X` in `use` lines and in paths, outside its tests), and its
cycles. Prints each module with the modules it uses; exits 1 if any cycle is found.

usage: module-graph.py [--dot]
"""
import os
import re
import sys

SRC = os.path.join(os.path.dirname(__file__), "..", "crates", "alankar", "src")


def module_of(path):
    rel = os.path.relpath(path, SRC)
    top = rel.split(os.sep)[0]
    return top[:-3] if top.endswith(".rs") else top


def without_tests(text):
    """The text before a `#[cfg(test)]` module (tests may reach anywhere)."""
    m = re.search(r"^\s*#\[cfg\(test\)\]\s*\n\s*mod \w+", text, re.M)
    return text[: m.start()] if m else text


def without_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


modules = {}
for root, _, files in os.walk(SRC):
    for f in files:
        # A module's tests (a `tests.rs` beside it) may reach anywhere.
        if f.endswith(".rs") and f != "tests.rs":
            path = os.path.join(root, f)
            m = module_of(path)
            if m in ("lib", "main"):
                continue
            text = without_comments(without_tests(open(path, encoding="utf-8").read()))
            uses = modules.setdefault(m, set())
            for name in re.findall(r"\bcrate::(\w+)", text):
                if name != m:
                    uses.add(name)
            # `use crate::{a, b::c}` groups.
            for group in re.findall(r"\bcrate::\{([^}]*)\}", text):
                for name in re.findall(r"(?:^|,)\s*(\w+)", group):
                    if name != m:
                        uses.add(name)
names = sorted(modules)
for m in names:
    modules[m] &= set(names)

if "--dot" in sys.argv:
    print("digraph modules {")
    for m in names:
        for u in sorted(modules[m]):
            print(f"  {m} -> {u};")
    print("}")
    sys.exit(0)

for m in names:
    print(f"{m:12} uses {', '.join(sorted(modules[m])) or '—'}")

# Cycles: strongly connected components of more than one module (Tarjan).
index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]


def visit(v):
    index[v] = low[v] = counter[0]
    counter[0] += 1
    stack.append(v)
    on.add(v)
    for w in modules[v]:
        if w not in index:
            visit(w)
            low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop()
            on.discard(w)
            comp.append(w)
            if w == v:
                break
        if len(comp) > 1:
            comps.append(sorted(comp))


sys.setrecursionlimit(10000)
for m in names:
    if m not in index:
        visit(m)
if comps:
    for c in comps:
        inner = [f"{a} → {b}" for a in c for b in sorted(modules[a]) if b in c]
        print(f"CYCLE among {', '.join(c)}: {'; '.join(inner)}")
    sys.exit(1)
print(f"{len(names)} modules, no cycle")
