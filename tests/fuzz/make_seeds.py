#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus/ (run once; the files are committed).

Small shapes written here (a tetrahedron, a cube of quads, an octahedron and a few broken
variants) in every format sfx reads, and experiment/diagram files exercising every section.
fuzz_mesh inputs start with a selector byte: 0 off, 1 obj, 2 ply, 3 stl, 4 file read
(then one byte: 0 off, 1 obj, 2 ply, 3 stl) of the gzip-compressed content."""
import gzip
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
CUBE_V = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
CUBE_F = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
OCTA_V = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
OCTA_F = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]


def off(v, f, header="OFF", extra=""):
    s = f"{header}\n# seed\n{len(v)} {len(f)} 0\n"
    s += "".join(" ".join(repr(float(c)) for c in p) + extra + "\n" for p in v)
    s += "".join(f"{len(q)} " + " ".join(map(str, q)) + "\n" for q in f)
    return s.encode()


def obj(v, f, style="plain"):
    s = "# seed\no shape\n" + "".join(f"v {a} {b} {c}\n" for a, b, c in v)
    if style == "slashes":
        s += "vt 0 0\nvn 0 0 1\n" + "".join("f " + " ".join(f"{i + 1}/1/1" for i in q) + "\n" for q in f)
    elif style == "relative":
        s += "".join("f " + " ".join(str(i - len(v)) for i in q) + "\n" for q in f)
    else:
        s += "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in f)
    return s.encode()


def ply_ascii(v, f):
    s = ("ply\nformat ascii 1.0\ncomment seed\n"
         f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
         f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n")
    s += "".join(f"{a} {b} {c}\n" for a, b, c in v)
    s += "".join(f"{len(q)} " + " ".join(map(str, q)) + "\n" for q in f)
    return s.encode()


def ply_binary(v, f, big=False, double=False):
    e = ">" if big else "<"
    t = "double" if double else "float"
    head = (f"ply\nformat binary_{'big' if big else 'little'}_endian 1.0\n"
            f"element vertex {len(v)}\nproperty {t} x\nproperty {t} y\nproperty {t} z\n"
            "property uchar red\n"
            f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack(e + ("ddd" if double else "fff") + "B", *p, 7) for p in v)
    body += b"".join(struct.pack(e + "B" + "i" * len(q), len(q), *q) for q in f)
    return head + body


def normal(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])


def stl_ascii(v, f):
    s = "solid seed\n"
    for q in f:
        n = normal(*(v[i] for i in q))
        s += f" facet normal {n[0]} {n[1]} {n[2]}\n  outer loop\n"
        s += "".join(f"   vertex {v[i][0]} {v[i][1]} {v[i][2]}\n" for i in q)
        s += "  endloop\n endfacet\n"
    return (s + "endsolid seed\n").encode()


def stl_binary(v, f):
    out = b"seed binary stl".ljust(80, b" ") + struct.pack("<I", len(f))
    for q in f:
        out += struct.pack("<3f", *normal(*(v[i] for i in q)))
        for i in q:
            out += struct.pack("<3f", *v[i])
        out += b"\0\0"
    return out


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as fh:
        fh.write(data)


def gz(data):
    return gzip.compress(data, mtime=0)


def meshes():
    m = {
        "off-tetra": (0, off(TETRA_V, TETRA_F)),
        "off-cube-quads": (0, off(CUBE_V, CUBE_F)),
        "off-coff": (0, off(OCTA_V, OCTA_F, "COFF", " 255 0 0 255")),
        "off-open": (0, off(TETRA_V, TETRA_F[:3])),
        "off-nonmanifold": (0, off(TETRA_V + [(1, 1, 1)], TETRA_F + [(1, 2, 4)])),
        "obj-octa": (1, obj(OCTA_V, OCTA_F)),
        "obj-cube-slashes": (1, obj(CUBE_V, CUBE_F, "slashes")),
        "obj-relative": (1, obj(TETRA_V, TETRA_F, "relative")),
        "ply-ascii-tetra": (2, ply_ascii(TETRA_V, TETRA_F)),
        "ply-le-cube": (2, ply_binary(CUBE_V, CUBE_F)),
        "ply-be-octa-double": (2, ply_binary(OCTA_V, OCTA_F, big=True, double=True)),
        "stl-ascii-tetra": (3, stl_ascii(TETRA_V, TETRA_F)),
        "stl-binary-octa": (3, stl_binary(OCTA_V, OCTA_F)),
    }
    for name, (fmt, data) in m.items():
        write("fuzz_mesh", name, bytes([fmt]) + data)
    write("fuzz_mesh", "gz-off-tetra", bytes([4, 0]) + gz(m["off-tetra"][1]))
    write("fuzz_mesh", "gz-stl-binary", bytes([4, 3]) + gz(m["stl-binary-octa"][1]))
    write("fuzz_mesh", "gz-ply-two-members", bytes([4, 2]) + gz(m["ply-le-cube"][1][:200]) + gz(m["ply-le-cube"][1][200:]))
    write("fuzz_mesh", "plain-obj-file", bytes([4, 1]) + m["obj-octa"][1])


EXPERIMENTS = {
    "minimal.yaml": """sfx: 1
dataset: {root: data, classes: classes.csv}
mappings: {f1: barycenter-distance}
measurings: {area: area}
distances: {match: matching}
descriptors:
  - {mapping: f1, measuring: area, distance: match}
""",
    "full.yaml": """sfx: 1
name: full
plugin_paths: [../plugins]
dataset:
  root: data/demo
  classes: classes.csv
  include_classes: [human, cup]
  exclude_classes: spring
  max_per_class: 20
  distractors: {classes: [mech, chair], per_class: 4}
  max_faces: 5000000
  generate: {kind: synth, per_class: 6, seed: 1}
skeleton: {levels: 15, refine: true, max_refinement_rounds: 8}
mappings:
  f1: barycenter-distance
  f3: {plugin: integral-geodesic, params: {samples: 32, geodesic: heat}}
  f4: {plugin: curvature-geodesic, params: {scale: 0.25, threshold: 0.5}}
measurings:
  area: area
  rmin: radius-min
  every: {plugin: every-type, params: {n: -2, x: 1.5e3, flag: yes, label: "quoted", mode: slow}}
distances:
  match: matching
  w2: {plugin: wasserstein, params: {p: 2, internal_p: 0}}
descriptors:
  - {mapping: f3, measuring: rmin, distance: match}
  - {mapping: [f1, f3], measuring: all, distance: [match, w2]}
sweep:
  mappings: all
  measurings: [area, rmin]
  distance: [match, w2]
  training: {per_class: 4, seed: 1}
  criterion: pr_area
  top_k: 5
fusion:
  everything: {members: all, normalize: rank, weights: equal}
  top3: {members: {top: 3}, normalize: zscore, weights: learned}
  picked: {members: ["f3/*/match", f1/rmin/w2], normalize: mean}
evaluation: {recall_at: [10, 20, 30]}
output: {dir: results/demo, report: true, matrices: false, diagrams: true}
limits: {max_models: 100000, max_descriptors: 1000, max_matrix_entries: 400000000}
""",
    "levels-list.yaml": """sfx: 1
dataset: {root: /abs/data, classes: psb.cla}
skeleton: {levels: [0.1, 0.25, 0.5, 0.9], refine: false}
mappings: {f2: bounding-sphere-distance}
measurings: {b1: bbox-pair-1, mv: mapping-value}
distances: {h: hausdorff}
sweep: {training: {models: [meshes/1.off.gz, meshes/2.off.gz]}, criterion: last_place}
""",
    "anchors.yaml": """sfx: 1
dataset: &d {root: data, classes: classes.csv}
mappings: &m {f1: barycenter-distance, f2: bounding-sphere-distance}
measurings: {a: area, r: radius-avg}
distances: {m: matching}
descriptors:
  - &one {mapping: all, measuring: all, distance: m}
  - *one
""",
    "steps.yaml": """sfx: 1
dataset: {root: data, classes: classes.csv}
preprocess:
  - orient: {merge_tolerance: 1e-5, outward: true}
  - stitch
  - fill-holes: {max_hole_edges: 50}
mappings: {f1: barycenter-distance}
measurings: {a: area}
distances: {m: matching}
descriptors: [{mapping: f1, measuring: a, distance: m}]
robustness:
  variants:
    noisy: {degrade: [noise: {sigma: 0.02, seed: 3}], preprocess: [orient]}
    flipped: {degrade: [flip-faces: {which: all}]}
  per_class: 2
  seed: 1
  descriptors: [f1/a/m]
""",
    "errors.yaml": """sfx: 1
dataset: {root: data, classes: classes.csv, max_per_clas: 3}
mappings:
  f3: {plugin: integral-geodesics, params: {sample: 8, geodesic: heet}}
measurings: {area: aera}
distances: {match: matching}
descriptors: [{mapping: f3, measuring: area, distance: match}]
""",
}

DIAGRAMS = {
    "points.txt": "# birth death\n0 1\n0.25 0.5\n0.25 0.5\n-1e-3 2.5e2\n",
    "lines.txt": "0.1 inf\n0.2 +inf\n0.3 Infinity # trailing comment\n\n0.4\t\tINF\n",
    "mixed.txt": "0 0\n1 1.5\r\n2 inf\n-0.0 1e308\n5e-324 1e-300\n",
}


def main():
    meshes()
    for name, text in EXPERIMENTS.items():
        write("fuzz_experiment", name, text.encode())
    for name, text in DIAGRAMS.items():
        write("fuzz_diagram", name, text.encode())
    # A valid binary descriptor: one cornerpoint (0, 1) x2 and one cornerline at 0.
    import zlib
    body = b"SFXD" + struct.pack("<HHII", 1, 0, 1, 1) + struct.pack("<ddI", 0.0, 1.0, 2) + struct.pack("<dI", 0.0, 1)
    write("fuzz_diagram", "binary.sfxd", body + struct.pack("<I", zlib.crc32(body)))
    # The same in version 2, binary32 (flag 1) and binary64 (flag 0); multiplicity 300 takes a
    # two-byte varint.
    body = b"SFXD" + struct.pack("<HH", 2, 1) + bytes([1, 1]) + struct.pack("<ff", 0.0, 1.0) + bytes([0xAC, 0x02]) \
        + struct.pack("<f", 0.0) + bytes([1])
    write("fuzz_diagram", "compact-single.sfxd", body + struct.pack("<I", zlib.crc32(body)))
    body = b"SFXD" + struct.pack("<HH", 2, 0) + bytes([1, 1]) + struct.pack("<dd", 0.0, 1.0) + bytes([2]) \
        + struct.pack("<d", 0.0) + bytes([1])
    write("fuzz_diagram", "compact-exact.sfxd", body + struct.pack("<I", zlib.crc32(body)))


if __name__ == "__main__":
    main()
