#!/usr/bin/env python3
"""The robustness sweep (issue 10): papercraft once on every mesh of ../shared/meshes, the six
libcgal-demo meshes of the benchmarks, and hand-made broken inputs; writes the outcome table of
docs/robustness.md (between the `sweep` markers) and the raw records to bench/robustness.json.

    python3 bench/robustness.py [--only NAME,...] [--no-advice] [--timeout S]

It reuses run_benchmarks.py's mesh lists, CGAL extraction and child runner (timeout, peak RSS),
and mesh_tools.py to make the hand-made inputs (in build/bench-data/robustness/). For an exit 4
whose message says "Use --size Nmm or less", the run is repeated with that size, and at the
first size with --split-large when the message offers it (unless --no-advice), to show that
the advice gives a kit. Uses the existing Release build.
"""

import argparse
import json
import math
import os
import re
import shutil
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import mesh_tools  # noqa: E402
import run_benchmarks as rb  # noqa: E402

OUT_DIR = os.path.join(ROOT, "build", "robustness-out")
DATA_DIR = os.path.join(rb.BENCH_DATA, "robustness")
SWEEP_RE = re.compile(r"<!-- sweep -->.*?<!-- /sweep -->", re.S)
ADVICE_RE = re.compile(r"Use --size (\d+(?:\.\d+)?)mm or less")


def write_text(path, text, mode="w"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, mode) as f:
        f.write(text)
    return path


def box(V, F, lo, hi):
    """Appends the closed box [lo, hi] (12 triangles, outward)."""
    b = len(V)
    for i in range(8):
        V.append(tuple(hi[k] if (i >> k) & 1 else lo[k] for k in range(3)))
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    for a, c, d, e in quads:
        F.append((b + a, b + c, b + d))
        F.append((b + a, b + d, b + e))


def handmade_inputs(shared_dir):
    """(id, path, note) of the hand-made inputs; each file is rebuilt every time (cheap)."""
    os.makedirs(DATA_DIR, exist_ok=True)
    src = os.path.join(shared_dir, "bunny.obj")
    V, F = mesh_tools.read_mesh(src)
    out = []

    def obj(name, V_, F_, note):
        path = os.path.join(DATA_DIR, name)
        mesh_tools.write_obj(path, V_, F_, note)
        out.append((name, path, note))

    for scale in (1e6, 1e-6):
        obj("bunny-x%g.obj" % scale, [tuple(c * scale for c in p) for p in V], F,
            "bunny.obj with every coordinate times %g" % scale)
    with open(src, "rb") as f:
        data = f.read()
    cut = data[: len(data) // 2]
    cut = cut[: cut.rfind(b"\n") + 1] + b"f 1 2 "  # ends in the middle of a face line
    path = write_text(os.path.join(DATA_DIR, "bunny-truncated.obj"), cut, "wb")
    out.append(("bunny-truncated.obj", path, "bunny.obj cut in the middle of a face line"))
    ply = os.path.join(shared_dir, "igea.ply")
    if os.path.isfile(ply):
        with open(ply, "rb") as f:
            data = f.read()
        path = write_text(os.path.join(DATA_DIR, "igea-truncated.ply"), data[: len(data) * 3 // 5],
                          "wb")
        out.append(("igea-truncated.ply", path, "binary igea.ply cut at 60 % of its bytes"))
    Vn = list(V)
    Vn[len(Vn) // 2] = (float("nan"), 0.0, 0.0)
    path = os.path.join(DATA_DIR, "bunny-nan.obj")
    with open(path, "w") as f:
        f.write("".join("v %r %r %r\n" % p if not math.isnan(p[0]) else "v nan 0 0\n" for p in Vn))
        f.write("".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in F))
    out.append(("bunny-nan.obj", path, "bunny.obj with one vertex `v nan 0 0`"))
    # Non-manifold: two boxes sharing one edge (4 faces on it) plus a fin on a third edge.
    Vb, Fb = [], []
    box(Vb, Fb, (0, 0, 0), (1, 1, 1))
    box(Vb, Fb, (1, 1, 0), (2, 2, 1))
    Vb += [(0.0, 0.0, 1.0), (0.0, 1.0, 1.0), (-0.5, 0.5, 1.8)]
    n = len(Vb)
    Fb.append((n - 3, n - 2, n - 1))
    Vm, Fm = mesh_tools.compact(*weld(Vb, Fb))
    obj("nonmanifold-boxes.obj", Vm, Fm,
        "two unit boxes sharing an edge, and a fin triangle on a third box edge")
    # Many tiny components: 400 boxes of 1e-3 of the bunny's size around one large box.
    Vt, Ft = [], []
    box(Vt, Ft, (0, 0, 0), (1, 0.8, 0.6))
    for i in range(400):
        x, y = (i % 20) * 0.05, (i // 20) * 0.05
        box(Vt, Ft, (x, y, 0.7), (x + 1e-3, y + 1e-3, 0.701))
    obj("many-tiny-components.obj", Vt, Ft, "a 1 × 0.8 × 0.6 box and 400 boxes of side 0.001")
    # Slivers: a box whose top is a fan of 2000 needle triangles.
    Vs, Fs = [], []
    box(Vs, Fs, (0, 0, 0), (1, 1, 1))
    top = [f for f in Fs if all(Vs[i][2] == 1 for i in f)]
    Fs = [f for f in Fs if f not in top]
    centre = len(Vs)
    Vs.append((0.5, 0.5, 1.0))
    ring = []
    k = 500
    for side in range(4):
        for j in range(k):
            t = j / k
            ring.append([(t, 0.0), (1.0, t), (1 - t, 1.0), (0.0, 1 - t)][side])
    corner = {(0.0, 0.0): 4, (1.0, 0.0): 5, (1.0, 1.0): 7, (0.0, 1.0): 6}
    idx = []
    for p in ring:
        if p in corner:
            idx.append(corner[p])
        else:
            idx.append(len(Vs))
            Vs.append((p[0], p[1], 1.0))
    for j in range(len(idx)):
        Fs.append((centre, idx[j], idx[(j + 1) % len(idx)]))
    for j in range(0, 100, 2):  # 50 zero-area triangles along one top edge
        Fs.append((idx[j], idx[j + 1], idx[j + 2]))
    obj("sliver-fan-box.obj", Vs, Fs,
        "unit box whose top is a fan of 2000 needle triangles (T-junctions with the sides) "
        "plus 50 zero-area triangles")
    # Not a mesh at all.
    out.append(("empty.obj", write_text(os.path.join(DATA_DIR, "empty.obj"), ""), "empty file"))
    out.append(("garbage.stl", write_text(os.path.join(DATA_DIR, "garbage.stl"),
                                          bytes(range(256)) * 7, "wb"), "1792 bytes 0–255"))
    return out


def weld(V, F):
    """Merges exactly equal positions."""
    seen, remap, V2 = {}, [], []
    for p in V:
        key = tuple(float(c) for c in p)
        if key not in seen:
            seen[key] = len(V2)
            V2.append(key)
        remap.append(seen[key])
    return V2, [tuple(remap[i] for i in f) for f in F]


def run_one(binary, path, stem, extra, timeout_s):
    out = os.path.join(OUT_DIR, stem)
    shutil.rmtree(out, ignore_errors=True)
    r = rb.run_child([binary, path, "-o", out, "--quiet"] + extra, timeout_s)
    rec = {"exit_code": r["exit_code"], "wall_s": r["wall_s"], "peak_mb": r["peak_mb"],
           "message": r["message"], "options": extra}
    if r["exit_code"] == 0:
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)
        m = rep.get("metrics", {})
        rec.update({k: m.get(k) for k in ("parts", "pages", "overlaps", "overlaps_in_parts",
                                          "parts_inside_out", "seam_mismatch_max", "unprinted_parts", "rms_error",
                                          "tabs_dropped", "outside_margins", "hausdorff")})
        # Parts whose faces are farther from the paper model than twice the default error bound.
        rec["parts_far"] = sum(1 for p in rep.get("parts", [])
                               if p.get("distance_to_model_max", 0.0) > 2 * 0.05)
        rec["seams_mismatched"] = m.get("seams_mismatched")
        rec["faces"] = rep["input"]["faces"]
        rec["faces_in_file"] = rep["input"].get("faces_in_file")
        rec["components"] = rep["input"]["components"]
        rec["repairs"] = {k: v for k, v in rep["input"]["repairs"].items() if v}
        rec["report_message"] = rep.get("message", "")
    leftovers = sorted(os.listdir(out)) if os.path.isdir(out) else []
    if r["exit_code"] != 0 and leftovers:
        rec["leftovers"] = leftovers
    return rec


def fmt(v, digits=2):
    if v is None:
        return "–"
    if isinstance(v, float):
        return "%.*f" % (digits, v)
    return str(v)


def table(rows):
    lines = ["| input | faces | exit | parts | pages | overlaps (layout / in parts / inside out) | "
             "seam mismatch (largest, fraction) | seams > 0.1 % apart (surfaces apart / cut) | "
             "unprinted | parts > 0.1 L off | Hausdorff (L) | wall s | message |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for row in rows:
        for k, rec in enumerate(row["runs"]):
            name = row["id"] if k == 0 else "↳ " + " ".join(rec["options"])
            ov = "–" if rec.get("overlaps") is None else "%d / %d / %d" % (
                rec["overlaps"], rec["overlaps_in_parts"], rec.get("parts_inside_out") or 0)
            msg = rec["message"].replace("|", "\\|") if rec["exit_code"] != 0 else ""
            if rec.get("leftovers"):
                msg += " **left files: %s**" % ", ".join(rec["leftovers"])
            sm = rec.get("seams_mismatched")
            causes = "–" if sm is None else "%d (%d / %d)" % (
                sm["total"], sm["surfaces_apart"], sm["cut_by_unfolding"])
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %.1f | %s |" % (
                name, fmt(rec.get("faces")), rec["exit_code"], fmt(rec.get("parts")),
                fmt(rec.get("pages")), ov, fmt(rec.get("seam_mismatch_max")), causes,
                fmt(rec.get("unprinted_parts")), fmt(rec.get("parts_far")),
                fmt(rec.get("hausdorff"), 3), rec["wall_s"], msg))
    return "\n".join(lines)


def write_markdown(path, commit, elapsed, notes, rows):
    block = ("<!-- sweep -->\nProduced by `python3 bench/robustness.py` at commit `%s` in %.0f s "
             "(Release build, one run per input, shared 2-core machine). Raw records: "
             "`bench/robustness.json`.%s\n\n%s\n<!-- /sweep -->" % (
                 commit, elapsed, "".join(" " + n + "." for n in notes), table(rows)))
    text = open(path).read() if os.path.isfile(path) else ""
    text = SWEEP_RE.sub(lambda _: block, text) if SWEEP_RE.search(text) else text + "\n" + block + "\n"
    with open(path, "w") as f:
        f.write(text)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", help="comma-separated input names")
    ap.add_argument("--no-advice", action="store_true",
                    help="do not rerun exit-4 meshes with the --size or --split-large they suggest")
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--shared-dir", default=os.path.join(os.path.dirname(ROOT), "shared", "meshes"))
    ap.add_argument("--papercraft", default=os.path.join(rb.BUILD_DIR, "bin", "papercraft"))
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "robustness.json"))
    ap.add_argument("--markdown", default=os.path.join(ROOT, "docs", "robustness.md"))
    ap.add_argument("--table-only", action="store_true",
                    help="rewrite the table from --results without running anything")
    args = ap.parse_args(argv)
    if args.table_only:
        with open(args.results) as f:
            saved = json.load(f)
        write_markdown(args.markdown, saved["commit"], saved["elapsed_s"], saved["notes"],
                       saved["inputs"])
        return 0
    notes = []
    inputs = [(m["id"], m["path"], m["source"]) for m in rb.shared_meshes(args.shared_dir, notes)]
    inputs += [(m["id"], m["path"], m["source"]) for m in rb.cgal_demo_meshes(notes)]
    inputs += [(i, p, "hand-made: " + note) for i, p, note in handmade_inputs(args.shared_dir)]
    if args.only:
        names = {n.strip().lower() for n in args.only.split(",")}
        inputs = [x for x in inputs if x[0].lower() in names]
    t0 = time.perf_counter()
    rows = []
    for ident, path, source in inputs:
        stem = re.sub(r"[^A-Za-z0-9_.-]", "-", ident)
        rb.log("robustness: %s" % ident)
        runs = [run_one(args.papercraft, path, stem, [], args.timeout)]
        m = ADVICE_RE.search(runs[0]["message"] or "")
        if runs[0]["exit_code"] == 4 and m and not args.no_advice:
            runs.append(run_one(args.papercraft, path, stem, ["--size", m.group(1) + "mm"],
                                args.timeout))
        if (runs[0]["exit_code"] == 4 and "--split-large" in (runs[0]["message"] or "")
                and not args.no_advice):
            runs.append(run_one(args.papercraft, path, stem, ["--split-large"], args.timeout))
        rows.append({"id": ident, "path": path, "source": source, "runs": runs})
    elapsed = time.perf_counter() - t0
    commit = rb.sh(["git", "rev-parse", "--short=12", "HEAD"]) or "?"
    with open(args.results, "w") as f:
        json.dump({"commit": commit, "elapsed_s": elapsed, "notes": notes, "inputs": rows}, f,
                  indent=1)
    write_markdown(args.markdown, commit, elapsed, notes, rows)
    rb.log("robustness: %d inputs in %.0f s; wrote %s and %s" % (len(rows), elapsed, args.results,
                                                                 args.markdown))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
