#!/usr/bin/env python3
"""Runs papercraft on every mesh of ../shared/meshes (default options; a mesh that exits 4 is
run again at the --size its message suggests) and prints the printable-kit oracles of issue 7
and the assembly order's check of issue 11, one row per mesh, from report.json and layout.json:

  overlaps (parts/tabs/labels, exact test), items outside the margins, largest relative
  difference between a seam's two printed edges (oracle: <= 0.001), seams between two printed
  parts without a tab, pages against ceil(area of parts and tabs / (0.6 * page area)), steps
  that glue to no earlier part (must be 0 but for the first of each piece), and parts whose
  paper is not theirs: over themselves (metrics.overlaps_in_parts) / turned inside out as a
  whole (metrics.parts_inside_out).

  "60 % bound" counts the whole sheet (paper_used's denominator); "60 % of printable" counts the
  area inside the margins above the legend strip.

  python3 bench/check_kits.py [--bin build/release/bin/papercraft] [--out /tmp/kits] [--no-run]
                              [MESH...]
  --no-run reads the outputs an earlier run left in --out.
"""
import argparse, json, math, os, re, subprocess, sys, time

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser()
ap.add_argument("--bin", default=os.path.join(root, "build/release/bin/papercraft"))
ap.add_argument("--meshes", default=os.path.join(root, "..", "shared", "meshes"))
ap.add_argument("--out", default="/tmp/papercraft-kits")
ap.add_argument("--no-run", action="store_true")
ap.add_argument("names", nargs="*")
a = ap.parse_args()
names = a.names or sorted(n for n in os.listdir(a.meshes)
                          if n.lower().endswith((".obj", ".off", ".ply", ".stl")))
print("| mesh | size mm | parts | pages | 60 % bound | 60 % of printable | paper used | overlaps | "
      "outside | seam print mismatch | seams without tab | unglued steps | over / inside out | s |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in names:
    out = os.path.join(a.out, os.path.splitext(n)[0])
    args = [a.bin, os.path.join(a.meshes, n), "-o", out, "--quiet"]
    size = 200
    t = time.time()
    if a.no_run:
        ok = os.path.exists(os.path.join(out, "report.json"))
        r = subprocess.CompletedProcess(args, 0 if ok else -1, "", "" if ok else "no report")
        if ok:
            size = round(json.load(open(os.path.join(out, "report.json")))["options"]["size_mm"])
    else:
        r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode == 4:
        m = re.search(r"--size (\d+)mm or less", r.stderr)
        if m:
            size = int(m.group(1))
            r = subprocess.run(args + ["--size", f"{size}mm"], capture_output=True, text=True)
    dt = time.time() - t
    if r.returncode != 0:
        print(f"| {n} | {size} | exit {r.returncode}: {r.stderr.strip()[:80]} ||||||||||")
        continue
    rep = json.load(open(os.path.join(out, "report.json")))
    lay = json.load(open(os.path.join(out, "layout.json")))
    m = rep["metrics"]
    page = lay["paper"]["width_mm"] * lay["paper"]["height_mm"]
    area_pages = m["paper_used"] * m["pages"]  # area of parts and tabs, in pages
    bound = max(1, math.ceil(area_pages / 0.6 - 1e-9))
    w, h, mg = lay["paper"]["width_mm"], lay["paper"]["height_mm"], lay["paper"]["margin_mm"]
    printable = (w - 2 * mg) * (h - 2 * mg - 5.0)  # the layout's 5 mm legend strip
    bound_printable = max(1, math.ceil(area_pages * page / (0.6 * printable) - 1e-9))
    built, unglued = set(), 0
    for st in rep["assembly"]["steps"]:
        if not st["starts_piece"] and not (set(st["glue_to"]) & built):
            unglued += 1
        built.add(st["part"])
    print(f"| {n} | {size} | {m['parts']} | {m['pages']} | {bound} | {bound_printable} | "
          f"{m['paper_used']:.2f} | {m['overlaps']} | "
          f"{m['outside_margins']} | {m['seam_print_mismatch_max']:.3g} | "
          f"{m['seams_without_tab']} | {unglued} | "
          f"{m['overlaps_in_parts']} / {m.get('parts_inside_out', 0)} | "
          f"{'' if a.no_run else f'{dt:.0f}'} |")
    sys.stdout.flush()
