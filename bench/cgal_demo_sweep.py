#!/usr/bin/env python3
"""Every mesh file of Debian's libcgal-demo data (issue 10, beyond the six of the benchmarks):
papercraft once on each (default options, PDF only), and again at the --size an exit 4
names; prints the exit codes and the printed kits' oracles summed, and writes the records to
build/cgal-demo-sweep/records.json.

    python3 bench/cgal_demo_sweep.py [--max-mb 1.7] [--timeout 180] [--jobs 2]

The files (OFF, OBJ, PLY, STL, whatever folder of data/ they are in) are extracted into
build/cgal-demo-sweep/data/. Uses the existing Release build.
"""

import argparse
import concurrent.futures
import json
import os
import re
import shutil
import sys
import tarfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import run_benchmarks as rb  # noqa: E402

OUT = os.path.join(ROOT, "build", "cgal-demo-sweep")
BINARY = os.path.join(rb.BUILD_DIR, "bin", "papercraft")
ADVICE_RE = re.compile(r"Use --size (\d+(?:\.\d+)?)mm or less")


def extract(max_bytes):
    paths = []
    with tarfile.open(rb.CGAL_DEMO_TARBALL) as tar:
        for member in tar:
            if not (member.isfile() and member.name.lower().endswith(rb.MESH_EXTENSIONS)):
                continue
            if member.size > max_bytes:
                continue
            dest = os.path.join(OUT, member.name)
            if not os.path.isfile(dest) or os.path.getsize(dest) != member.size:
                os.makedirs(os.path.dirname(dest), exist_ok=True)
                with tar.extractfile(member) as src, open(dest, "wb") as dst:
                    shutil.copyfileobj(src, dst)
            paths.append(dest)
    return sorted(paths)


def run(path, extra, timeout_s):
    stem = os.path.relpath(path, os.path.join(OUT, "data")).replace("/", "_")
    out = os.path.join(OUT, "kits", stem + ("-" + "-".join(extra).replace("-", "") if extra else ""))
    shutil.rmtree(out, ignore_errors=True)
    r = rb.run_child([BINARY, path, "-o", out, "--quiet", "--formats", "pdf"] + extra, timeout_s)
    rec = {"input": stem, "options": extra, "exit_code": r["exit_code"], "wall_s": r["wall_s"],
           "message": r["message"]}
    report = os.path.join(out, "report.json")
    if r["exit_code"] == 0 and os.path.isfile(report):
        with open(report) as f:
            m = json.load(f)["metrics"]
        rec.update({k: m.get(k) for k in ("parts", "pages", "overlaps", "outside_margins",
                                          "overlaps_in_parts", "parts_inside_out",
                                          "seams_without_tab", "seams",
                                          "hausdorff", "components_left_out", "unprinted_parts")})
        rec["seams_mismatched"] = (m.get("seams_mismatched") or {}).get("total")
    elif r["exit_code"] != 0 and os.path.isdir(out) and os.listdir(out):
        rec["leftovers"] = sorted(os.listdir(out))
    return rec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-mb", type=float, default=1.7)
    ap.add_argument("--timeout", type=float, default=180.0)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    if not os.path.isfile(rb.CGAL_DEMO_TARBALL):
        sys.exit("%s not found (apt-get install libcgal-demo)" % rb.CGAL_DEMO_TARBALL)
    if not os.path.isfile(BINARY):
        sys.exit("%s not found: build the release preset first" % BINARY)
    paths = extract(int(a.max_mb * 1e6))
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        first = list(pool.map(lambda p: (p, run(p, [], a.timeout)), paths))
        again = [(p, ["--size", m.group(1) + "mm"]) for p, r in first
                 if r["exit_code"] == 4 and (m := ADVICE_RE.search(r["message"]))]
        second = list(pool.map(lambda pe: run(pe[0], pe[1], a.timeout), again))
    records = [r for _, r in first] + second
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "records.json"), "w") as f:
        json.dump(records, f, indent=1)

    def count(rs, code):
        return sum(1 for r in rs if r["exit_code"] == code)
    firsts = [r for _, r in first]
    print("%d inputs: exit 0 %d, exit 3 %d, exit 4 %d, other %d" % (
        len(firsts), count(firsts, 0), count(firsts, 3), count(firsts, 4),
        sum(1 for r in firsts if r["exit_code"] not in (0, 3, 4))))
    print("exit 4 rerun at the advised --size: %d of %d exit 0" % (count(second, 0), len(second)))
    kits = [r for r in records if r["exit_code"] == 0]
    total = lambda k: sum(r.get(k) or 0 for r in kits)  # noqa: E731
    print("%d kits: parts %d, sheets %d, layout overlaps %d, outside the margins %d, parts over "
          "themselves %d (in %d kits), turned inside out %d, seams without a tab %d (in %d kits), seams more than 0.1 %% "
          "apart %d of %d (%d kits with none), pieces left out %d, unprinted parts %d" % (
              len(kits), total("parts"), total("pages"), total("overlaps"),
              total("outside_margins"), total("overlaps_in_parts"),
              sum(1 for r in kits if r.get("overlaps_in_parts")), total("parts_inside_out"),
              total("seams_without_tab"),
              sum(1 for r in kits if r.get("seams_without_tab")), total("seams_mismatched"),
              total("seams"), sum(1 for r in kits if not r.get("seams_mismatched")),
              total("components_left_out"), total("unprinted_parts")))
    slow = max(records, key=lambda r: r["wall_s"])
    print("slowest: %s %s %.1f s; left files after a failure: %d" % (
        slow["input"], " ".join(slow["options"]), slow["wall_s"],
        sum(1 for r in records if r.get("leftovers"))))
    for r in records:
        if r["exit_code"] not in (0, 3, 4):
            print("  %s %s: exit %s %s" % (r["input"], " ".join(r["options"]), r["exit_code"],
                                          r["message"]))


if __name__ == "__main__":
    main()
