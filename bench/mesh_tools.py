#!/usr/bin/env python3
"""Small, deterministic mesh tools for the benchmark runner (python3 standard library only).

    mesh_tools.py convert IN OUT.obj            any mesh the runner uses -> OBJ
    mesh_tools.py scale IN --faces N OUT.obj    about N faces: decimate and/or subdivide
    mesh_tools.py stats IN                      V, F, boundary and non-manifold edge counts

Reading covers what CGAL cannot read and the scaling source needs: OBJ, OFF (ASCII, and
`OFF BINARY` in either byte order), PLY (ASCII or binary, `face` or `tristrips` elements) and
STL (ASCII or binary). Polygons are fanned into triangles. These readers are for benchmark
inputs only; papercraft's own readers live in src/papercraft/io.

Scaling: `subdivide` splits every triangle into four at its edge midpoints (the surface does not
change, the face count is multiplied by 4); `cluster_decimate` snaps vertices to a regular grid
and keeps one vertex per occupied cell at the mean of its members (Rossignac-Borrel vertex
clustering), dropping faces that collapse, duplicate faces, and face pairs that collapsed onto
each other with opposite orientations. `decimate_to` bisects the cell size for the face count
closest to a target. All of it is deterministic: the same input gives byte-identical output.
"""

import argparse
import math
import os
import struct
import sys

TOOL_VERSION = 1  # bump when an output would change, so cached files are rebuilt


class MeshError(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# Reading


def _fan(poly, faces):
    for k in range(1, len(poly) - 1):
        faces.append((poly[0], poly[k], poly[k + 1]))


def read_obj(data):
    V, F = [], []
    for line in data.decode("latin-1").splitlines():
        if line.startswith("v "):
            p = line.split()
            V.append((float(p[1]), float(p[2]), float(p[3])))
        elif line.startswith("f "):
            idx = []
            for tok in line.split()[1:]:
                i = int(tok.split("/")[0])
                idx.append(i - 1 if i > 0 else len(V) + i)
            _fan(idx, F)
    return V, F


def read_off(data):
    head = data[:64].lstrip()
    if head.startswith(b"OFF BINARY") or head.startswith(b"OFFBINARY"):
        return _read_off_binary(data)
    lines = []
    for line in data.decode("latin-1").splitlines():
        line = line.split("#", 1)[0].split()
        if line:
            lines.append(line)
    if not lines or not lines[0][0].endswith("OFF"):
        raise MeshError("not an OFF file")
    head = lines[0][1:] or lines[1]  # counts on the OFF line or the next one
    body = 1 if lines[0][1:] else 2
    nv, nf = int(head[0]), int(head[1])
    V = [(float(p[0]), float(p[1]), float(p[2])) for p in lines[body:body + nv]]
    F = []
    for p in lines[body + nv:body + nv + nf]:  # one face a line; colour values may follow
        n = int(p[0])
        _fan([int(t) for t in p[1:1 + n]], F)
    if len(V) != nv or len(F) < nf:
        raise MeshError("OFF file is truncated")
    return V, F


def _read_off_binary(data):
    start = data.index(b"BINARY") + len(b"BINARY")
    while data[start:start + 1] in (b"\n", b"\r", b" "):
        start += 1
    # Geomview's binary OFF is big-endian; amo.off (pmp-data) is little-endian. Pick the byte
    # order whose counts fit the file size.
    for order in ("<", ">"):
        nv, nf, _ = struct.unpack_from(order + "3i", data, start)
        if 0 < nv and 0 <= nf and start + 12 + 12 * nv + 16 * nf <= len(data):
            break
    else:
        raise MeshError("binary OFF counts do not fit the file")
    pos = start + 12
    coords = struct.unpack_from(order + "%df" % (3 * nv), data, pos)
    pos += 12 * nv
    V = [coords[3 * i:3 * i + 3] for i in range(nv)]
    F = []
    for _ in range(nf):
        (n,) = struct.unpack_from(order + "i", data, pos)
        idx = struct.unpack_from(order + "%di" % n, data, pos + 4)
        pos += 4 + 4 * n
        if order == ">":  # Geomview: a colour count and that many floats follow
            (nc,) = struct.unpack_from(order + "i", data, pos)
            pos += 4 + 4 * nc
        _fan(list(idx), F)
    return V, F


_PLY_TYPES = {
    "char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
    "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
    "float": "f", "float32": "f", "double": "d", "float64": "d",
}


def read_ply(data):
    end = data.index(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("latin-1").splitlines()
    fmt = None
    elements = []  # (name, count, [(prop name, type or (count type, item type))])
    for line in header:
        p = line.split()
        if not p:
            continue
        if p[0] == "format":
            fmt = p[1]
        elif p[0] == "element":
            elements.append((p[1], int(p[2]), []))
        elif p[0] == "property":
            if p[1] == "list":
                elements[-1][2].append((p[4], (_PLY_TYPES[p[2]], _PLY_TYPES[p[3]])))
            else:
                elements[-1][2].append((p[2], _PLY_TYPES[p[1]]))
    V, F = [], []
    if fmt == "ascii":
        tokens = data[end:].decode("latin-1").split()
        pos = 0

        def take(kind):
            nonlocal pos
            tok = tokens[pos]
            pos += 1
            return float(tok) if kind in "fd" else int(tok)
    else:
        order = "<" if fmt == "binary_little_endian" else ">"
        pos = end

        def take(kind):
            nonlocal pos
            (value,) = struct.unpack_from(order + kind, data, pos)
            pos += struct.calcsize(kind)
            return value

    for name, count, props in elements:
        for _ in range(count):
            row = {}
            for pname, ptype in props:
                if isinstance(ptype, tuple):
                    n = take(ptype[0])
                    row[pname] = [take(ptype[1]) for _ in range(n)]
                else:
                    row[pname] = take(ptype)
            if name == "vertex":
                V.append((row["x"], row["y"], row["z"]))
            elif name == "face":
                _fan(row.get("vertex_indices", row.get("vertex_index", [])), F)
            elif name == "tristrips":
                _decode_strips(row.get("vertex_indices", row.get("vertex_index", [])), F)
    return V, F


def _decode_strips(strip, F):
    """Triangle k of a strip is (s[k], s[k+1], s[k+2]) with the first two swapped for odd k;
    -1 restarts the strip. Degenerate strip triangles (repeated index) are dropped."""
    run = []
    for i in list(strip) + [-1]:
        if i >= 0:
            run.append(i)
            continue
        for k in range(len(run) - 2):
            a, b, c = run[k], run[k + 1], run[k + 2]
            if k % 2:
                a, b = b, a
            if a != b and b != c and a != c:
                F.append((a, b, c))
        run = []


def read_stl(data):
    if len(data) >= 84:
        (n,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * n:  # binary, whatever the header says
            V, F, index = [], [], {}
            for t in range(n):
                vals = struct.unpack_from("<9f", data, 84 + 50 * t + 12)
                tri = []
                for k in range(3):
                    p = vals[3 * k:3 * k + 3]
                    if p not in index:
                        index[p] = len(V)
                        V.append(p)
                    tri.append(index[p])
                F.append(tuple(tri))
            return V, F
    V, F, index, tri = [], [], {}, []
    for line in data.decode("latin-1").splitlines():
        p = line.split()
        if p and p[0] == "vertex":
            q = (float(p[1]), float(p[2]), float(p[3]))
            if q not in index:
                index[q] = len(V)
                V.append(q)
            tri.append(index[q])
            if len(tri) == 3:
                F.append(tuple(tri))
                tri = []
    return V, F


def read_mesh(path):
    """Returns (V, F): lists of 3-tuples of floats and of vertex indices. Raises MeshError."""
    with open(path, "rb") as f:
        data = f.read()
    ext = os.path.splitext(path)[1].lower()
    readers = {".obj": read_obj, ".off": read_off, ".ply": read_ply, ".stl": read_stl}
    if ext not in readers:
        raise MeshError("%s: unknown extension" % path)
    try:
        V, F = readers[ext](data)
    except (ValueError, IndexError, KeyError, struct.error) as e:
        raise MeshError("%s: cannot read (%s)" % (path, e)) from e
    if not F:
        raise MeshError("%s: no faces" % path)
    for f in F:
        for i in f:
            if not 0 <= i < len(V):
                raise MeshError("%s: face index %d out of range" % (path, i))
    return V, F


# ----------------------------------------------------------------------------------------------
# Writing and statistics


def compact(V, F):
    """Drops unreferenced vertices, keeping first-use order."""
    remap, V2 = {}, []
    F2 = []
    for f in F:
        g = []
        for i in f:
            j = remap.get(i)
            if j is None:
                j = remap[i] = len(V2)
                V2.append(V[i])
            g.append(j)
        F2.append(tuple(g))
    return V2, F2


def write_obj(path, V, F, comment=None):
    tmp = path + ".tmp"
    with open(tmp, "w") as out:
        if comment:
            out.write("# %s\n" % comment)
        out.write("".join("v %.9g %.9g %.9g\n" % tuple(p) for p in V))
        out.write("".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in F))
    os.replace(tmp, path)


def stats(V, F):
    edges = {}
    for a, b, c in F:
        for u, v in ((a, b), (b, c), (c, a)):
            key = (u, v) if u < v else (v, u)
            edges[key] = edges.get(key, 0) + 1
    used = {i for f in F for i in f}
    return {
        "vertices": len(used),
        "faces": len(F),
        "boundary_edges": sum(1 for n in edges.values() if n == 1),
        "nonmanifold_edges": sum(1 for n in edges.values() if n > 2),
    }


# ----------------------------------------------------------------------------------------------
# Scaling


def subdivide(V, F):
    """Midpoint subdivision, 1 triangle -> 4, orientation kept."""
    V = list(V)
    mid = {}

    def m(u, v):
        key = (u, v) if u < v else (v, u)
        i = mid.get(key)
        if i is None:
            p, q = V[u], V[v]
            i = mid[key] = len(V)
            V.append(((p[0] + q[0]) * 0.5, (p[1] + q[1]) * 0.5, (p[2] + q[2]) * 0.5))
        return i

    F2 = []
    for a, b, c in F:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        F2 += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return V, F2


def _bbox(V, F):
    used = sorted({i for f in F for i in f})
    lo = [min(V[i][d] for i in used) for d in range(3)]
    hi = [max(V[i][d] for i in used) for d in range(3)]
    return lo, hi


def cluster_decimate(V, F, cell):
    """Vertex clustering on a grid of cubes of side `cell` anchored at the bounding-box minimum."""
    lo, _ = _bbox(V, F)
    cluster_of, sums = {}, []
    vmap = {}
    for f in F:
        for i in f:
            if i in vmap:
                continue
            p = V[i]
            key = (int((p[0] - lo[0]) / cell), int((p[1] - lo[1]) / cell),
                   int((p[2] - lo[2]) / cell))
            c = cluster_of.get(key)
            if c is None:
                c = cluster_of[key] = len(sums)
                sums.append([0.0, 0.0, 0.0, 0])
            s = sums[c]
            s[0] += p[0]
            s[1] += p[1]
            s[2] += p[2]
            s[3] += 1
            vmap[i] = c
    V2 = [(s[0] / s[3], s[1] / s[3], s[2] / s[3]) for s in sums]
    # A face is kept once (as its rotation starting at its smallest index, which keeps its
    # orientation); a face that also appears reversed is where two sheets collapsed onto each
    # other, and both copies are dropped, which avoids most non-manifold edges.
    kept = {}
    for a, b, c in F:
        a, b, c = vmap[a], vmap[b], vmap[c]
        if a == b or b == c or a == c:
            continue
        kept.setdefault(min((a, b, c), (b, c, a), (c, a, b)), None)
    F2 = []
    for a, b, c in kept:
        if min((a, c, b), (c, b, a), (b, a, c)) not in kept:
            F2.append((a, b, c))
    return compact(V2, F2)


def decimate_to(V, F, target, iterations=30):
    """The clustering whose face count is closest to `target` (bisection on log cell size)."""
    lo, hi = _bbox(V, F)
    size = max(h - l for h, l in zip(hi, lo))
    small, large = size * 1e-4, size * 0.5  # face count falls as the cell grows
    best = None
    for _ in range(iterations):
        cell = math.sqrt(small * large)
        V2, F2 = cluster_decimate(V, F, cell)
        if best is None or abs(len(F2) - target) < abs(len(best[1]) - target):
            best = (V2, F2, cell)
        if abs(len(F2) - target) <= 0.005 * target:
            break
        if len(F2) > target:
            small = cell
        else:
            large = cell
    return best


def scale_to(V, F, target):
    """About `target` faces: decimate to target/4^k (k >= 0 the fewest subdivisions needed so
    that this is at most the input count), then subdivide k times. Returns (V, F, recipe)."""
    k = 0
    while target / 4 ** k > len(F) * 1.02:
        k += 1
    base = target / 4 ** k
    recipe = []
    if base < len(F) * 0.98:
        V, F, cell = decimate_to(V, F, base)
        recipe.append("cluster-decimate (cell %.4g) to %d faces" % (cell, len(F)))
    else:
        V, F = compact(V, F)
    for _ in range(k):
        V, F = subdivide(V, F)
        recipe.append("subdivide to %d faces" % len(F))
    return V, F, "; ".join(recipe) or "unchanged"


# ----------------------------------------------------------------------------------------------


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("convert", help="any supported mesh to OBJ")
    c.add_argument("input")
    c.add_argument("output")
    s = sub.add_parser("scale", help="about N faces by decimation and/or midpoint subdivision")
    s.add_argument("input")
    s.add_argument("--faces", type=int, required=True)
    s.add_argument("output")
    t = sub.add_parser("stats", help="counts")
    t.add_argument("input")
    args = ap.parse_args(argv)
    try:
        V, F = read_mesh(args.input)
    except MeshError as e:
        print("mesh_tools: %s" % e, file=sys.stderr)
        return 3
    if args.cmd == "convert":
        V, F = compact(V, F)
        write_obj(args.output, V, F, "converted from %s" % os.path.basename(args.input))
        print("%s: %d vertices, %d faces" % (args.output, len(V), len(F)))
    elif args.cmd == "scale":
        V, F, recipe = scale_to(V, F, args.faces)
        write_obj(args.output, V, F, "%s: %s" % (os.path.basename(args.input), recipe))
        print("%s: %d faces (%s)" % (args.output, len(F), recipe))
    else:
        print(stats(V, F))
    return 0


if __name__ == "__main__":
    sys.exit(main())
