#!/usr/bin/env python3
"""The concerns of libsfx and what each includes of the others; fails on a cycle.

A concern is a folder of framework/src (its code) and of framework/include/sfx (its headers), so
a header's path names the folder that implements it. SDK headers (sdk/include/sfx/*.hpp, the
plugin-facing types) sit below every concern.

  scripts/check_layers.py [REPO]          prints the layers, lowest first; exit 1 on a cycle
  scripts/check_layers.py [REPO] --dot    the graph in Graphviz dot
"""
import os
import re
import sys

args = [a for a in sys.argv[1:] if not a.startswith("--")]
root = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
src = os.path.join(root, "framework", "src")
inc = os.path.join(root, "framework", "include", "sfx")
concerns = sorted(d for d in os.listdir(src) if os.path.isdir(os.path.join(src, d)))
edges = {c: set() for c in concerns}
stray = []
include = re.compile(r'#include [<"](?:sfx/)?([a-z_]+)/[a-z_0-9]+\.hpp[>"]')
flat = re.compile(r'#include <sfx/([a-z_0-9]+)\.hpp>')
sdk = set(f for f in os.listdir(os.path.join(root, "sdk", "include", "sfx")) if f.endswith(".hpp"))
for c in concerns:
    for base in (os.path.join(src, c), os.path.join(inc, c)):
        if not os.path.isdir(base):
            continue
        for dirpath, _, files in os.walk(base):
            for f in files:
                if not f.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(dirpath, f)
                text = open(path, encoding="utf-8", errors="replace").read()
                for m in include.finditer(text):
                    if m.group(1) in edges and m.group(1) != c:
                        edges[c].add(m.group(1))
                for m in flat.finditer(text):
                    if m.group(1) + ".hpp" not in sdk:
                        stray.append("%s: <sfx/%s.hpp> is neither an SDK header nor under a concern" % (path, m.group(1)))

# Layers: a concern's layer is one more than the highest layer it includes.
layer, state, cycle = {}, {}, []
def visit(c, path):
    if state.get(c) == 1:
        cycle.extend(path[path.index(c):] + [c])
        return 0
    if c in layer:
        return layer[c]
    state[c] = 1
    layer[c] = 1 + max([visit(d, path + [c]) for d in sorted(edges[c])] or [-1])
    state[c] = 2
    return layer[c]
for c in concerns:
    visit(c, [])
if "--dot" in sys.argv:
    print("digraph concerns {\n  rankdir=BT;")
    for c in concerns:
        for d in sorted(edges[c]):
            print('  "%s" -> "%s";' % (c, d))
    print("}")
else:
    for level in range(max(layer.values()) + 1):
        names = [c for c in concerns if layer[c] == level]
        for c in names:
            print("%d  %-12s -> %s" % (level, c, ", ".join(sorted(edges[c])) or "(SDK only)"))
for s in stray:
    print("stray include:", s, file=sys.stderr)
if cycle:
    print("cycle between concerns: " + " -> ".join(cycle), file=sys.stderr)
sys.exit(1 if cycle or stray else 0)
