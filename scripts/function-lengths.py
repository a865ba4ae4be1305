#!/usr/bin/env python3
"""Lists the Rust functions longer than a limit, outside tests, and the longest files.

Issue 23 asks that no function outside tests run over 120 lines. A function is counted
from its `fn` line to the line of its closing brace; braces inside strings, characters
and comments are skipped. Code under `#[cfg(test)]`, `#[test]` and files named
`tests.rs` or under `tests/` is not counted. Exits 1 when a function, or a source file
(other than a `tests.rs`), is over its limit.

    python3 scripts/function-lengths.py [--limit 120] [--files 800]
"""
import argparse
import pathlib
import re
import sys

FN = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?(?:async\s+)?(?:unsafe\s+)?(?:extern\s+\"C\"\s+)?fn\s+(\w+)")


def code_only(text):
    """The text with strings, characters and comments blanked, line breaks kept."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:i + 10]) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            hashes = re.match(r'r(#*)"', text[i:]).group(1)
            end = '"' + hashes
            j = text.find(end, i + len(hashes) + 2)
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i:j + 1]))
            i = j + 1
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", text[i:])
            if m:
                out.append(" " * len(m.group(0)))
                i += len(m.group(0))
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def block_end(lines, start):
    """The index of the line that closes the first brace opened at or after `start`."""
    depth, opened = 0, False
    for k in range(start, len(lines)):
        for ch in lines[k]:
            if ch == "{":
                depth += 1
                opened = True
            elif ch == "}":
                depth -= 1
            elif ch == ";" and not opened and depth == 0:
                return None  # a declaration without a body
        if opened and depth == 0:
            return k
    return None


def functions(path):
    lines = code_only(path.read_text()).split("\n")
    found, k, test_until = [], 0, -1
    while k < len(lines):
        line = lines[k]
        if re.match(r"\s*#\[(cfg\(test\)|test)\]", line):
            end = block_end(lines, k + 1)
            if end is not None:
                test_until = max(test_until, end)
        m = FN.match(line)
        if m and k > test_until:
            end = block_end(lines, k)
            if end is not None:
                found.append((end - k + 1, m.group(1), k + 1))
        k += 1
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=120)
    ap.add_argument("--files", type=int, default=800)
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    sources = [p for p in sorted((root / "crates").rglob("*.rs"))
               if p.name != "tests.rs" and "tests" not in p.relative_to(root).parts[2:-1]]
    long, longest = [], (0, "", "", 0)
    for path in sources:
        for length, name, line in functions(path):
            rel = path.relative_to(root)
            if length > longest[0]:
                longest = (length, rel, name, line)
            if length > args.limit:
                long.append((length, rel, name, line))
    for length, rel, name, line in sorted(long, reverse=True):
        print(f"{length:5} lines  {rel}:{line}  fn {name}")
    big = sorted(((len(p.read_text().splitlines()), p.relative_to(root)) for p in sources),
                 reverse=True)
    over = [(count, rel) for count, rel in big if count > args.files]
    for count, rel in over:
        print(f"file {rel}: {count} lines")
    print(f"{len(long)} functions over {args.limit} lines outside tests; the longest is "
          f"{longest[2]} ({longest[1]}:{longest[3]}, {longest[0]} lines)")
    print(f"{len(over)} source files over {args.files} lines (tests.rs files apart); the "
          f"longest is {big[0][1]} ({big[0][0]} lines)")
    return 1 if long or over else 0


if __name__ == "__main__":
    sys.exit(main())
