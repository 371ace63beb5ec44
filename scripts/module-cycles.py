#!/usr/bin/env python3
"""Fails when two modules of a crate depend on each other, directly or round a longer circle.

A module's dependencies are the crate modules its file names (`use crate::x`, `crate::x::`,
`super::x` for a sibling). Doc comments and tests are left out: a link in a doc or a
test of one module using another is not a dependency of the code. Usage:
    scripts/module-cycles.py SRC_DIR [SRC_DIR ...]
"""

import pathlib
import re
import sys


def modules(src: pathlib.Path):
    """Module path (`wall::job`) -> file, for every .rs file under src."""
    out = {}
    for f in src.rglob("*.rs"):
        rel = f.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] in ("lib", "main", "mod"):
            parts = parts[:-1]
        if parts and parts[0] == "bin":
            continue
        out["::".join(parts)] = f
    return out


def code_of(text: str) -> str:
    """The file without comments and without its `#[cfg(test)]` module."""
    text = re.sub(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{.*", "", text, flags=re.S)
    return "\n".join(line.split("//")[0] for line in text.splitlines())


def deps(name: str, text: str, known):
    found = set()
    for m in re.finditer(r"crate::((?:\w+::)*\w+)", text):
        path = m.group(1).split("::")
        # The longest known module the path starts with.
        for k in range(len(path), 0, -1):
            cand = "::".join(path[:k])
            if cand in known:
                found.add(cand)
                break
    parent = name.rsplit("::", 1)[0] if "::" in name else ""
    for m in re.finditer(r"super::(\w+)", text):
        cand = f"{parent}::{m.group(1)}" if parent else m.group(1)
        if cand in known:
            found.add(cand)
    for m in re.finditer(r"use\s+crate::\{([^}]*)\}", text):
        for item in m.group(1).split(","):
            head = item.strip().split("::")[0]
            if head in known:
                found.add(head)
    # A module does not depend on itself or on its own submodules or parents.
    return {d for d in found if d != name and not d.startswith(name + "::") and not name.startswith(d + "::") and d}


def cycles(graph):
    seen, stack, on, out = set(), [], set(), []

    def visit(n):
        seen.add(n)
        stack.append(n)
        on.add(n)
        for d in sorted(graph.get(n, ())):
            if d in on:
                out.append(stack[stack.index(d):] + [d])
            elif d not in seen:
                visit(d)
        stack.pop()
        on.discard(n)

    for n in sorted(graph):
        if n not in seen:
            visit(n)
    return out


def main(dirs):
    bad = 0
    for d in dirs:
        mods = modules(pathlib.Path(d))
        graph = {n: deps(n, code_of(f.read_text()), mods) for n, f in mods.items()}
        for c in cycles(graph):
            print(f"{d}: module circle " + " -> ".join(c), file=sys.stderr)
            bad += 1
    if bad == 0:
        print(f"no module circles in {', '.join(dirs)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
