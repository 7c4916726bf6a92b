#!/usr/bin/env python3
"""The papercraft benchmark suite: quality and speed on real meshes, CGAL's VSA beside it, a
scaling series, and the targets. Writes bench/results.json (everything raw) and
docs/benchmarks.md (the tables).

    python3 bench/run_benchmarks.py [--quick] [--runs N] [--only NAME[,NAME]] [--no-build]
                                    [--no-vsa] [--no-scaling] [-- PAPERCRAFT OPTIONS...]

Options after `--` are passed to every papercraft run (e.g. `-- --lambda 3`).

It builds the Release preset (papercraft and vsa_compare only) unless --no-build, then for every
mesh runs `build/release/bin/papercraft MESH -o build/bench-out/<stem> --quiet` N times and reads
report.json. Keys the report does not have (stages not built yet) are shown as "–". A run that
exits non-zero is recorded with its exit code and message. Wall time and peak resident memory
are the child's own (os.wait4). Python 3 standard library only.
"""

import argparse
import datetime
import json
import math
import os
import re
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tarfile
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import mesh_tools  # noqa: E402  (a sibling file, found through the path above)

BUILD_DIR = os.path.join(ROOT, "build", "release")
BENCH_DATA = os.path.join(ROOT, "build", "bench-data")
BENCH_OUT = os.path.join(ROOT, "build", "bench-out")
CGAL_DEMO_TARBALL = "/usr/share/doc/libcgal-demo/data.tar.gz"
CGAL_DEMO_MESHES = ["bunny00", "elephant", "fandisk", "cow", "lion", "mushroom"]
MESH_EXTENSIONS = (".obj", ".off", ".ply", ".stl")

# DESIGN §11 order; stages a report adds beyond these are listed after them.
STAGES = ["load", "preprocess", "initial", "iterative", "refine", "seams", "unfold", "metric", "layout",
          "render", "total"]
SURFACES = ["plane", "cylinder", "cone"]

# --quick: small and medium meshes, a CAD part, an analytic shape and one CGAL demo mesh.
QUICK_MESHES = ["bunny.obj", "fandisk.obj", "decimated-knight.off", "plate_holes.STL", "cone.off",
                "cgal/elephant.off"]
QUICK_MAX_SCALE_FACES = 40000

SCALE_SIZES = [10000, 40000, 160000, 640000]
SCALE_MESH = "stanford-bunny.obj"

REFERENCE_MESH = "stanford-bunny.obj"
REFERENCE_OPTIONS = ["--max-error", "0.05", "--lambda", "3"]  # the paper's bunny setting
REFERENCE_FIGURES = [  # DESIGN §10
    {"method": "Shatz, Tal, Leifman (the paper)", "parts": 35, "rms_error": 0.0077},
    {"method": "Mitani and Suzuki", "parts": 33, "rms_error": 0.0126},
]
VSA_DEFAULT_PROXIES = 35  # when our part count is unknown: the paper's bunny count

TARGET_BUNNY_FULL_S = 10.0  # stanford-bunny.obj, whole pipeline
TARGET_BUNNY_S = 1.5  # bunny.obj
TARGET_MEMORY_KB_PER_FACE = 1.0
TARGET_MEMORY_BASE_MB = 200.0

MANUAL_RE = re.compile(r"<!-- manual -->.*?<!-- /manual -->", re.S)
DEFAULT_MANUAL = ("<!-- manual -->\n(Nothing here yet: micro-benchmark tables go between these "
                  "markers.)\n<!-- /manual -->")

DASH = "–"


def log(msg):
    print(msg, file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------------------------
# Running a child


# Peak memory. A child's ru_maxrss (os.wait4) on Linux is at least the RSS of the process it was
# forked from: exec keeps the high-water mark of the pre-exec image, which for a child of this
# script is the whole Python interpreter with its meshes (tens of MB). GNU time forks the
# measured program from its own small image, so its %M is the program's own peak, give or take
# ~1 MB. Use it when present; otherwise fall back to wait4 and say so.
TIME_BIN = "/usr/bin/time" if os.access("/usr/bin/time", os.X_OK) else None
MEMORY_METHOD = ("GNU time %M (peak RSS of the program itself)" if TIME_BIN else
                 "os.wait4 ru_maxrss (over-estimates: includes the RSS of the Python runner "
                 "at fork time)")


def run_child(cmd, timeout_s, capture_stdout=False):
    """Runs cmd; returns exit code, wall seconds, peak RSS (MiB) of the child, its stderr and
    (if asked) stdout. Never raises for a failing child."""
    with tempfile.TemporaryFile() as err, tempfile.TemporaryFile() as out, \
            tempfile.NamedTemporaryFile(prefix="bench-time-") as mem:
        full = ([TIME_BIN, "-f", "%M", "-o", mem.name, "--"] if TIME_BIN else []) + list(cmd)
        start = time.perf_counter()
        try:
            # Own session, so that a timeout kills the program and not only GNU time.
            proc = subprocess.Popen(full, stdin=subprocess.DEVNULL,
                                    stdout=out if capture_stdout else subprocess.DEVNULL,
                                    stderr=err, start_new_session=True)
        except OSError as e:
            return {"exit_code": None, "wall_s": 0.0, "peak_mb": None,
                    "message": "cannot start %s: %s" % (full[0], e), "stderr": "", "stdout": ""}
        lock, state = threading.Lock(), {"reaped": False, "timed_out": False}

        def kill():
            with lock:
                if not state["reaped"]:
                    state["timed_out"] = True
                    os.killpg(proc.pid, signal.SIGKILL)

        timer = threading.Timer(timeout_s, kill)
        timer.start()
        try:
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            with lock:
                state["reaped"] = True
            timer.cancel()
        wall = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)  # already reaped by wait4
        err.seek(0)
        stderr = err.read().decode("utf-8", "replace")
        out.seek(0)
        stdout = out.read().decode("utf-8", "replace")
        peak_kib = usage.ru_maxrss  # KiB on Linux
        code = proc.returncode
        if TIME_BIN:
            with open(mem.name, errors="replace") as f:
                time_out = f.read()
            words = time_out.split()
            peak_kib = int(words[-1]) if words and words[-1].isdigit() else None
            m = re.search(r"terminated by signal (\d+)", time_out)
            if m:  # GNU time exits with 128 + n then; show it as -n, as Python does
                code = -int(m.group(1))
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    message = lines[0] if lines else ""
    if state["timed_out"]:
        message = "timed out after %g s" % timeout_s
    elif code < 0 and not message:
        message = "killed by signal %d" % -code
    return {"exit_code": code, "wall_s": wall,
            "peak_mb": None if peak_kib is None else peak_kib / 1024.0,
            "message": message, "stderr": stderr[-4000:], "stdout": stdout}


# ----------------------------------------------------------------------------------------------
# Inputs


def shared_meshes(shared_dir, notes):
    if not os.path.isdir(shared_dir):
        notes.append("shared meshes not found at %s: skipped" % shared_dir)
        return []
    meshes = []
    for name in sorted(os.listdir(shared_dir), key=str.lower):
        if name.lower().endswith(MESH_EXTENSIONS):
            meshes.append({"id": name, "name": name, "path": os.path.join(shared_dir, name),
                           "source": "shared", "stem": os.path.splitext(name)[0]})
    return meshes


def cgal_demo_meshes(notes):
    dest = os.path.join(BENCH_DATA, "cgal")
    if not os.path.isfile(CGAL_DEMO_TARBALL):
        notes.append("%s not found (package libcgal-demo): CGAL demo meshes skipped"
                     % CGAL_DEMO_TARBALL)
        return []
    wanted = {"data/meshes/%s.off" % n: n for n in CGAL_DEMO_MESHES}
    missing = [n for n in CGAL_DEMO_MESHES
               if not os.path.isfile(os.path.join(dest, n + ".off"))]
    if missing:
        os.makedirs(dest, exist_ok=True)
        try:
            with tarfile.open(CGAL_DEMO_TARBALL) as tar:
                for member in tar:
                    name = wanted.get(member.name)
                    if name in missing and member.isfile():
                        with tar.extractfile(member) as src, \
                                open(os.path.join(dest, name + ".off"), "wb") as dst:
                            shutil.copyfileobj(src, dst)
        except (OSError, tarfile.TarError) as e:
            notes.append("cannot extract from %s: %s" % (CGAL_DEMO_TARBALL, e))
    meshes = []
    for n in CGAL_DEMO_MESHES:
        path = os.path.join(dest, n + ".off")
        if not os.path.isfile(path):
            notes.append("data/meshes/%s.off is not in %s: skipped" % (n, CGAL_DEMO_TARBALL))
            continue
        meshes.append({"id": "cgal/%s.off" % n, "name": "%s.off (cgal)" % n, "path": path,
                       "source": "libcgal-demo", "stem": "cgal-" + n})
    return meshes


def matches(mesh, names):
    keys = {mesh["id"].lower(), os.path.basename(mesh["path"]).lower(), mesh["stem"].lower(),
            os.path.splitext(os.path.basename(mesh["path"]))[0].lower()}
    return any(n.lower() in keys for n in names)


# A generated file `X` has `X.stamp.json`: {"input": what it was made from, "info": {...}}. It
# is remade when the input (path, size, mtime, mesh_tools version, parameters) changes.
def _stamp_ok(target, stamp):
    try:
        with open(target + ".stamp.json") as f:
            return json.load(f).get("input") == stamp and os.path.isfile(target)
    except (OSError, ValueError, AttributeError):
        return False


def _source_stamp(path, **extra):
    st = os.stat(path)
    return dict(source=os.path.abspath(path), size=st.st_size, mtime=int(st.st_mtime),
                tool_version=mesh_tools.TOOL_VERSION, **extra)


def _write_stamp(target, stamp, **info):
    with open(target + ".stamp.json", "w") as f:
        json.dump({"input": stamp, "info": info}, f)


def _stamp_info(target):
    with open(target + ".stamp.json") as f:
        return json.load(f).get("info", {})


def needs_conversion(path):
    """True when CGAL's readers cannot read the file: PLY with tristrips, OFF BINARY."""
    ext = os.path.splitext(path)[1].lower()
    try:
        with open(path, "rb") as f:
            head = f.read(4096)
    except OSError:
        return False
    if ext == ".ply":
        return b"element tristrips" in head.split(b"end_header")[0]
    if ext == ".off":
        return head.lstrip().startswith((b"OFF BINARY", b"OFFBINARY"))
    return False


def converted_obj(mesh):
    """An OBJ copy of mesh (cached in build/bench-data/converted/) for vsa_compare."""
    target = os.path.join(BENCH_DATA, "converted", mesh["stem"] + ".obj")
    stamp = _source_stamp(mesh["path"])
    if not _stamp_ok(target, stamp):
        os.makedirs(os.path.dirname(target), exist_ok=True)
        V, F = mesh_tools.compact(*mesh_tools.read_mesh(mesh["path"]))
        mesh_tools.write_obj(target, V, F, "converted from %s" % os.path.basename(mesh["path"]))
        _write_stamp(target, stamp)
    return target


def scaled_mesh(source, faces):
    """source scaled to about `faces` faces (cached in build/bench-data/scaling/)."""
    stem = os.path.splitext(os.path.basename(source))[0]
    target = os.path.join(BENCH_DATA, "scaling", "%s-%d.obj" % (stem, faces))
    stamp = _source_stamp(source, faces=faces)
    if not _stamp_ok(target, stamp):
        os.makedirs(os.path.dirname(target), exist_ok=True)
        V, F = mesh_tools.read_mesh(source)
        V, F, recipe = mesh_tools.scale_to(V, F, faces)
        mesh_tools.write_obj(target, V, F, "%s: %s" % (os.path.basename(source), recipe))
        _write_stamp(target, stamp, recipe=recipe, stats=mesh_tools.stats(V, F))
    info = _stamp_info(target)
    return target, info.get("recipe", ""), info.get("stats", {})


# ----------------------------------------------------------------------------------------------
# papercraft runs


def get(d, *keys):
    """d[k0][k1]... or None when any level is absent or null."""
    for k in keys:
        if not isinstance(d, dict) or d.get(k) is None:
            return None
        d = d[k]
    return d


def run_papercraft(binary, mesh_path, out_stem, extra, runs, timeout_s):
    out_dir = os.path.join(BENCH_OUT, out_stem)
    cmd = [binary, mesh_path, "-o", out_dir, "--quiet"] + list(extra)
    records, last_report = [], None
    for _ in range(runs):
        # A failed run leaves earlier outputs in place (DESIGN §11): start from an empty folder
        # so that a stale report.json is never read as this run's.
        shutil.rmtree(out_dir, ignore_errors=True)
        r = run_child(cmd, timeout_s)
        rec = {k: r[k] for k in ("exit_code", "wall_s", "peak_mb", "message")}
        if r["exit_code"] == 0:
            try:
                with open(os.path.join(out_dir, "report.json")) as f:
                    report = json.load(f)
                rec["timings_s"] = report.get("timings_s") or {}
                rec["report_peak_memory_mb"] = report.get("peak_memory_mb")
                last_report = report
            except (OSError, ValueError) as e:
                rec["message"] = "exit 0 but no readable report.json (%s)" % e
                rec["report_missing"] = True
        else:
            rec["stderr"] = r["stderr"]
        records.append(rec)
    return {"command": cmd, "runs": records, "report": last_report,
            "summary": summarize(records, last_report)}


def spread(values):
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "n": len(values)}


def summarize(records, report):
    ok = [r for r in records if r["exit_code"] == 0 and not r.get("report_missing")]
    failed = [r for r in records if r not in ok]
    s = {"runs": len(records), "ok_runs": len(ok)}
    if failed:
        s["failure"] = {"exit_code": failed[0]["exit_code"], "message": failed[0]["message"]}
    s["wall_s"] = spread([r["wall_s"] for r in ok])
    s["peak_mb"] = max((r["peak_mb"] for r in ok if r["peak_mb"] is not None), default=None)
    stages = []
    for r in ok:
        for k in r["timings_s"]:
            if k not in stages:
                stages.append(k)
    s["timings_s"] = {k: spread([r["timings_s"].get(k) for r in ok]) for k in stages}
    if report is None:
        return s
    s["faces"] = get(report, "input", "faces")
    s["faces_in_file"] = get(report, "input", "faces_in_file")
    parts = report.get("parts") or []
    s["parts"] = get(report, "metrics", "parts")
    if s["parts"] is None and parts:
        s["parts"] = len(parts)
    by_surface = get(report, "metrics", "parts_by_surface")
    if by_surface is None and parts and all("surface" in p for p in parts):
        by_surface = {k: sum(1 for p in parts if p["surface"] == k) for k in SURFACES}
    s["parts_by_surface"] = by_surface
    # Surface error (DESIGN §10, two-sided Metro) when present, else the segmentation's
    # vertex-to-part-surface error; the label says which.
    for key, label in (("", "surface"), ("segmentation_", "segmentation")):
        if get(report, "metrics", key + "rms_error") is not None:
            s["rms_error"] = get(report, "metrics", key + "rms_error")
            s["max_error"] = get(report, "metrics", key + "max_error")
            s["error_kind"] = label
            break
    s["segmentation_rms_error"] = get(report, "metrics", "segmentation_rms_error")
    s["segmentation_max_error"] = get(report, "metrics", "segmentation_max_error")
    for key in ("seam_mismatch_max", "overlaps", "overlaps_in_parts", "pages"):
        s[key] = get(report, "metrics", key)
    # Median over the seams between two parts of |a − b| / max(a, b), a and b the seam's
    # printed lengths on its two parts.
    mismatch = sorted(abs(a - b) / max(a, b) for a, b in
                      (t.get("flat_length_abs", [0, 0]) for t in report.get("seams") or []
                       if len(t.get("parts", [])) == 2) if max(a, b) > 0)
    s["seam_mismatch_median"] = mismatch[len(mismatch) // 2] if mismatch else None
    s["skipped_stages"] = report.get("skipped_stages") or []
    s["status"] = report.get("status")
    return s


# ----------------------------------------------------------------------------------------------
# vsa_compare runs


def run_vsa(binary, mesh, proxies, repeat, timeout_s):
    cmd = [binary, mesh["path"], "--proxies", str(proxies), "--repeat", str(repeat)]
    conv, r = None, None
    if needs_conversion(mesh["path"]):
        try:
            conv = converted_obj(mesh)
        except (mesh_tools.MeshError, OSError) as e:
            r = {"exit_code": 3, "wall_s": 0.0, "peak_mb": None, "stdout": "",
                 "message": "CGAL cannot read it and conversion to OBJ failed: %s" % e}
    if r is None:
        r = run_child(cmd + (["--obj-from", conv] if conv else []), timeout_s,
                      capture_stdout=True)
    if r["exit_code"] == 3 and conv is None:  # CGAL could not read it: try an OBJ copy
        try:
            conv = converted_obj(mesh)
            r = run_child(cmd + ["--obj-from", conv], timeout_s, capture_stdout=True)
        except (mesh_tools.MeshError, OSError) as e:
            r["message"] += "; conversion to OBJ failed too: %s" % e
    rec = {"command": cmd + (["--obj-from", conv] if conv else []), "exit_code": r["exit_code"],
           "wall_s": r["wall_s"], "peak_mb": r["peak_mb"], "message": r["message"],
           "converted_from": mesh["path"] if conv else None}
    if r["exit_code"] == 0:
        try:
            rec["result"] = json.loads(r["stdout"].strip().splitlines()[-1])
        except (ValueError, IndexError) as e:
            rec["exit_code"] = None
            rec["message"] = "unreadable output (%s): %r" % (e, r["stdout"][:200])
    return rec


def vsa_proxies_for(summary):
    """(proxies, why): our part count when known, else the paper's bunny count; clamped below
    F/3 (CGAL ignores the count beyond that)."""
    parts = summary.get("parts") if summary else None
    faces = summary.get("faces") if summary else None
    if parts:
        if faces and parts >= faces // 3:
            return None, "our %d parts is not below F/3 = %d" % (parts, faces // 3)
        return parts, "our part count"
    n = VSA_DEFAULT_PROXIES
    if faces and n >= faces // 3:
        n = faces // 3 - 1
        if n < 1:
            return None, "too few faces"
    return n, "our part count unknown; fixed %d" % n


# ----------------------------------------------------------------------------------------------
# Machine, fitting, targets


def sh(cmd, cwd=ROOT):
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True,
                              timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def machine_info(papercraft):
    cpu, mem_kb = "", None
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    mem_kb = int(line.split()[1])
    except OSError:
        pass
    compiler = build_type = ""
    try:
        with open(os.path.join(BUILD_DIR, "CMakeCache.txt")) as f:
            for line in f:
                if line.startswith("CMAKE_CXX_COMPILER:"):
                    compiler = line.split("=", 1)[1].strip()
                elif line.startswith("CMAKE_BUILD_TYPE:"):
                    build_type = line.split("=", 1)[1].strip()
    except OSError:
        pass
    dirty = sh(["git", "status", "--porcelain", "--untracked-files=no"])
    return {
        "nproc": len(os.sched_getaffinity(0)),
        "cpu_count": os.cpu_count(),
        "cpu_model": cpu,
        "memory_gb": round(mem_kb / 1024 / 1024, 1) if mem_kb else None,
        "load_average_start": list(os.getloadavg()),
        "kernel": os.uname().release,
        "python": sys.version.split()[0],
        "date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "git_head": sh(["git", "rev-parse", "HEAD"]),
        "git_branch": sh(["git", "rev-parse", "--abbrev-ref", "HEAD"]),
        "git_dirty": bool(dirty),
        "papercraft_version": sh([papercraft, "--version"]) if papercraft else "",
        "cgal_version": sh(["dpkg-query", "-W", "-f", "${Version}", "libcgal-dev"]),
        "compiler": (compiler + " " + sh([compiler, "-dumpfullversion"])).strip()
        if compiler else "",
        "build_type": build_type,
        "memory_method": MEMORY_METHOD,
    }


def fit_exponent(points):
    """Least-squares slope of log(y) against log(x) over points with x, y > 0."""
    pts = [(math.log(x), math.log(y)) for x, y in points if x and y and x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def memory_limit_mb(faces):
    return faces * TARGET_MEMORY_KB_PER_FACE / 1024.0 + TARGET_MEMORY_BASE_MB


def evaluate_targets(results):
    by_id = {m["mesh"]["id"]: m for m in results["meshes"]}
    targets = []

    def time_target(mesh_id, limit, fallback=None):
        row = by_id.get(mesh_id)
        source = "mesh table"
        if (row is None or not get(row, "summary", "wall_s")) and fallback:
            row, source = fallback, "reference run (%s)" % " ".join(REFERENCE_OPTIONS)
        t = {"target": "%s whole pipeline < %g s" % (mesh_id, limit), "limit": limit,
             "unit": "s"}
        wall = get(row, "summary", "wall_s", "median") if row else None
        if wall is None:
            t.update(status="NOT MEASURED", measured=None,
                     note="%s not run or failed" % mesh_id)
        else:
            t.update(status="MET" if wall < limit else "MISSED", measured=wall,
                     note="median wall time of the papercraft process, %s" % source)
            skipped = get(row, "summary", "skipped_stages")
            if skipped:
                t["partial"] = skipped
        targets.append(t)

    time_target(REFERENCE_MESH, TARGET_BUNNY_FULL_S, results.get("reference", {}).get("run"))
    time_target("bunny.obj", TARGET_BUNNY_S)

    worst, partial = None, set()
    rows = [(m["mesh"]["name"], m) for m in results["meshes"]]
    if results.get("reference", {}).get("run"):
        rows.append(("%s (reference options)" % REFERENCE_MESH, results["reference"]["run"]))
    rows += [("scaling %d" % s["faces_target"], s["run"]) for s in results.get("scaling", [])
             if s.get("run")]
    for name, row in rows:
        s = row.get("summary") or {}
        faces = s.get("faces_in_file") or s.get("faces")
        if not faces or s.get("peak_mb") is None:
            continue
        ratio = s["peak_mb"] / memory_limit_mb(faces)
        if worst is None or ratio > worst[0]:
            worst = (ratio, name, s["peak_mb"], memory_limit_mb(faces), faces)
        partial.update(s.get("skipped_stages") or [])
    t = {"target": "peak memory < %g KB per input face + %g MB" % (TARGET_MEMORY_KB_PER_FACE,
                                                                    TARGET_MEMORY_BASE_MB),
         "unit": "MiB"}
    if worst is None:
        t.update(status="NOT MEASURED", measured=None, note="no successful run")
    else:
        t.update(status="MET" if worst[0] < 1 else "MISSED", measured=worst[2],
                 limit=worst[3],
                 note="worst case over %d meshes measured: %s (%d faces), %.0f%% of its limit "
                      "(KB read as KiB, MB as MiB)"
                 % (len(rows), worst[1], worst[4], 100 * worst[0]))
        if partial:
            t["partial"] = stage_order(partial)
    targets.append(t)
    return targets


# ----------------------------------------------------------------------------------------------
# Markdown


def f_num(x, spec="%.3g"):
    return DASH if x is None else spec % x


def f_ratio(x):
    return "%.0f" % x if x >= 100 else "%.2g" % x


def f_err(x):
    return DASH if x is None else "%.4f" % x


def f_time(sp, with_spread=True):
    if not sp:
        return DASH
    if not with_spread or sp["n"] == 1 or sp["min"] == sp["max"]:
        return "%.3g" % sp["median"]
    return "%.3g (%.3g–%.3g)" % (sp["median"], sp["min"], sp["max"])


def f_parts(s):
    if not s or s.get("parts") is None:
        return DASH
    by = s.get("parts_by_surface")
    if not by:
        return "%d" % s["parts"]
    return "%d (%s)" % (s["parts"], "/".join(str(by.get(k, DASH)) for k in SURFACES))


def f_error(s, key):
    if not s or s.get(key) is None:
        return DASH
    return "%.4f %s" % (s[key], "ˢ" if s.get("error_kind") == "segmentation" else "ᵐ")


def f_ours_error(s, which):
    """Our error for the VSA table: the segmentation error (VSA's definition) when reported,
    else the surface error, labelled."""
    if s and s.get("segmentation_%s_error" % which) is not None:
        return "%.4f ˢ" % s["segmentation_%s_error" % which]
    if s and s.get("error_kind") == "surface" and s.get("%s_error" % which) is not None:
        return "%.4f ᵐ" % s["%s_error" % which]
    return DASH


def table(header, rows, left=()):
    """A Markdown table; column 0 and the columns named in `left` are left-aligned."""
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---" if i == 0 or h in left else "---:"
                            for i, h in enumerate(header)) + "|"]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def stage_order(names):
    names = set(names)
    return [k for k in STAGES if k in names] + sorted(names - set(STAGES))


def stage_columns(summaries):
    seen = []
    for s in summaries:
        for k in (s or {}).get("timings_s", {}):
            if k not in seen:
                seen.append(k)
    return [k for k in STAGES if k in seen] + [k for k in seen if k not in STAGES]


def failure_text(s):
    f = s.get("failure") if s else None
    if not f:
        return ""
    return "exit %s: %s" % (f["exit_code"], f["message"])


def render_markdown(results, manual_blocks):
    m = results["machine"]
    o = results["options"]
    out = ["# Benchmarks", ""]
    out.append("Produced by `%s` on %s (UTC), %s build, in %.0f s. Raw figures: `%s`. "
               "Do not edit by hand, except between the `manual` markers at the end, which the "
               "runner keeps." % (o["command"], m["date_utc"].replace("+00:00", ""),
                                  m["build_type"] or "?", results["elapsed_s"],
                                  o["results_file"]))
    out.append("")
    out.append("Machine: %s, %d cores usable (%s in all), %s GB RAM, 1-minute load average "
               "%.1f at the start and %.1f at the end (other work on the machine slows the "
               "figures down); Linux %s; %s; CGAL %s. Commit `%s`%s (branch `%s`); %s."
               % (m["cpu_model"] or "unknown CPU", m["nproc"], m["cpu_count"],
                  m["memory_gb"], m["load_average_start"][0], m["load_average_end"][0],
                  m["kernel"],
                  m["compiler"] or "compiler unknown", m["cgal_version"] or "?",
                  m["git_head"][:12], " with uncommitted changes" if m["git_dirty"] else "",
                  m["git_branch"], m["papercraft_version"] or "papercraft version unknown"))
    out.append("")
    extra = " ".join(shlex.quote(a) for a in o["papercraft_options"]) or "(none)"
    out.append("papercraft options: %s. Runs per mesh: %d. Times in seconds (median, with "
               "min–max when the runs differ), memory in MiB (peak resident set of the process, "
               "largest over the runs; measured with %s). Errors are fractions of L, the "
               "longest bounding-box side: ᵐ = surface distance to the paper model "
               "(`metrics.rms_error`, two-sided, Metro-style), ˢ = segmentation error "
               "(`metrics.segmentation_rms_error`: over vertex–part incidences, distance to the "
               "part's surface). \"%s\" = not in the report (stage not built yet) or not run."
               % (extra, o["runs"], m["memory_method"], DASH))
    if results["notes"]:
        out += [""] + ["- " + n for n in results["notes"]]
    skipped = stage_order({st for r in results["meshes"]
                           for st in (get(r, "summary", "skipped_stages") or [])})
    if skipped:
        out += ["", "**The papercraft build measured here skips stages: %s.** Its times and "
                "memory are those of the stages it has." % ", ".join(skipped)]

    # Meshes
    summaries = [r["summary"] for r in results["meshes"]]
    out += ["", "## Meshes", ""]
    rows = []
    for r in results["meshes"]:
        s = r["summary"]
        rows.append([r["mesh"]["name"], f_num(s.get("faces"), "%d"), f_parts(s),
                     f_error(s, "rms_error"), f_error(s, "max_error"),
                     "%s / %s" % (f_num(s.get("seam_mismatch_median"), "%.2g"),
                                  f_num(s.get("seam_mismatch_max"), "%.2g")),
                     f_num(s.get("overlaps_in_parts"), "%d"), f_num(s.get("overlaps"), "%d"),
                     f_num(s.get("pages"), "%d"), f_time(s.get("wall_s")),
                     "%d/%d" % (s["ok_runs"], s["runs"]), f_num(s.get("peak_mb"), "%.0f"),
                     failure_text(s)])
    out.append(table(["mesh", "faces", "parts (plane/cyl/cone)", "RMS", "max",
                      "seam mismatch median / max", "parts over themselves", "page overlaps", "pages",
                      "wall s", "ok runs", "peak MiB",
                      "failure"], rows, left={"failure"}))
    cols = stage_columns(summaries)
    if cols:
        out += ["", "Per stage (seconds, from `timings_s` of report.json):", ""]
        rows = [[r["mesh"]["name"]] + [f_time(r["summary"]["timings_s"].get(c)) for c in cols]
                for r in results["meshes"]]
        out.append(table(["mesh"] + cols, rows))

    # VSA
    if results.get("vsa"):
        out += ["", "## CGAL Variational Shape Approximation beside papercraft", ""]
        out.append("`vsa_compare` runs CGAL's `approximate_triangle_mesh` (L2,1 metric, plane "
                   "proxies, hierarchical seeding, 20 iterations) with as many proxies as "
                   "papercraft made parts (or a fixed count when that is not known). Its time is "
                   "that call alone (median of %d); papercraft's is the whole process, and the "
                   "segmentation stages alone (`initial` + `iterative`) when reported. Both RMS "
                   "columns are over vertex–part incidences, distance to the part's surface (a "
                   "VSA proxy's surface is its area-weighted plane), as fractions of L."
                   % o["vsa_repeat"])
        out.append("")
        rows = []
        for v in results["vsa"]:
            res = v.get("result") or {}
            ours = v.get("ours") or {}
            seg = seg_time(ours)
            vs = res.get("seconds")
            ratio = f_ratio(ours["wall_s"]["median"] / vs) if vs and ours.get("wall_s") else DASH
            seg_ratio = f_ratio(seg / vs) if vs and seg else DASH
            note = v["why"]
            if res and res.get("proxies") != res.get("requested_proxies"):
                note += "; VSA made %s (it keeps one or more per connected component)" \
                        % res.get("proxies")
            rows.append([v["mesh"], f_num(res.get("faces") or ours.get("faces"), "%d"),
                         f_num(ours.get("parts"), "%d"),
                         f_num(res.get("proxies"), "%d") if res else DASH,
                         f_time(ours.get("wall_s"), False), f_num(seg, "%.3g"),
                         f_num(vs, "%.3g"), ratio, seg_ratio,
                         f_ours_error(ours, "rms"), f_err(res.get("rms_error")),
                         f_ours_error(ours, "max"), f_err(res.get("max_error")),
                         note if v.get("exit_code") == 0 else
                         "exit %s: %s" % (v.get("exit_code"), v.get("message"))])
        out.append(table(["mesh", "faces", "our parts", "VSA proxies", "ours s",
                          "ours segm. s", "VSA s", "ours/VSA", "segm./VSA", "our RMS",
                          "VSA RMS", "our max", "VSA max", "note"], rows, left={"note"}))

    # Scaling
    if results.get("scaling"):
        sc = results["scaling_fit"]
        out += ["", "## Scaling", ""]
        out.append("`%s` brought to about 10K, 40K, 160K and 640K faces by grid vertex "
                   "clustering (down) and midpoint subdivision (up), see `bench/mesh_tools.py`; "
                   "files in `build/bench-data/scaling/`." % sc["source"])
        out.append("")
        scols = stage_columns([s["run"]["summary"] for s in results["scaling"] if s.get("run")])
        rows = []
        for s in results["scaling"]:
            if not s.get("run"):
                rows.append([s["faces_target"], DASH, s.get("note", "")] +
                            [DASH] * (len(scols) + 3))
                continue
            sm = s["run"]["summary"]
            mb = sm.get("peak_mb")
            faces = sm.get("faces") or s["faces"]
            rows.append([s["faces_target"], f_num(faces, "%d"), s.get("recipe", "")] +
                        [f_time(sm["timings_s"].get(c)) for c in scols] +
                        [f_time(sm.get("wall_s")), f_num(mb, "%.0f"),
                         f_num(mb / faces * 1000 if mb and faces else None, "%.2f")
                         + ("" if not failure_text(sm) else " " + failure_text(sm))])
        exps = ["exponent", "", ""] + [f_num(sc["stages"].get(c), "%.2f") for c in scols] + \
               [f_num(sc["wall"], "%.2f"), f_num(sc["memory"], "%.2f"), ""]
        rows.append(exps)
        out.append(table(["target faces", "faces", "made by"] + scols +
                         ["wall s", "peak MiB", "MiB per 1K faces"], rows, left={"made by"}))
        out.append("")
        out.append("Exponent: least-squares slope of log(time) (or log(peak memory)) against "
                   "log(faces); 1 is linear. Wall time: %s." % f_num(sc["wall"], "%.2f"))

    # Reference figures
    ref = results.get("reference") or {}
    out += ["", "## Reference figures: the Stanford bunny", ""]
    if ref.get("note"):
        out.append(ref["note"])
    else:
        out.append("The paper's setting on `%s`: `%s`. The paper's RMS is the distance between "
                   "the input and the paper model; ours is shown with its kind (ᵐ surface, "
                   "ˢ segmentation), VSA's over vertex–part incidences."
                   % (REFERENCE_MESH, " ".join(REFERENCE_OPTIONS)))
        out.append("")
        rows = [[f["method"], f["parts"], "%.4f" % f["rms_error"], DASH, "published"]
                for f in REFERENCE_FIGURES]
        s = ref["run"]["summary"]
        rows.append(["papercraft (this build)", f_num(s.get("parts"), "%d"),
                     f_error(s, "rms_error"), f_time(s.get("wall_s")),
                     failure_text(s) or "measured"])
        for v in ref.get("vsa", []):
            res = v.get("result") or {}
            rows.append(["CGAL VSA, %s proxies" % v["requested"],
                         f_num(res.get("proxies"), "%d"), f_err(res.get("rms_error")),
                         f_num(res.get("seconds"), "%.3g"),
                         "measured (approximation call only)" if res else
                         "exit %s: %s" % (v.get("exit_code"), v.get("message"))])
        out.append(table(["method", "parts", "RMS (fraction of L)", "seconds", "source"], rows,
                     left={"source"}))

    # Targets
    out += ["", "## Targets", ""]
    rows = []
    for t in results["targets"]:
        measured = DASH if t["measured"] is None else (
            "%.3g %s (limit %.0f)" % (t["measured"], t["unit"], t["limit"])
            if t["unit"] == "MiB" else "%.3g %s" % (t["measured"], t["unit"]))
        note = t["note"]
        if t.get("partial"):
            note += "; **partial pipeline** (skipped: %s), not yet a whole-pipeline figure" \
                    % ", ".join(t["partial"])
        status = t["status"] + (" (partial pipeline)" if t.get("partial") else "")
        rows.append([t["target"], status, measured, note])
    out.append(table(["target", "status", "measured", "how"], rows, left={"status", "how"}))

    out += ["", "## Micro-benchmarks and notes (hand-written)", "",
            "Kept as it is by the runner: everything between the `manual` markers.", ""]
    out.append("\n\n".join(manual_blocks))
    return "\n".join(out) + "\n"


def seg_time(summary):
    t = (summary or {}).get("timings_s") or {}
    parts = [get(t, k, "median") for k in ("initial", "iterative")]
    if all(p is None for p in parts):
        return None
    return sum(p for p in parts if p is not None)


# ----------------------------------------------------------------------------------------------


def parse_args(argv):
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(
        description="Run the papercraft benchmarks and write bench/results.json and "
                    "docs/benchmarks.md.",
        epilog="Options after `--` are passed to every papercraft run.")
    ap.add_argument("--quick", action="store_true",
                    help="about 6 small/medium meshes, 1 run, scaling up to %d faces, no "
                         "reference rerun unless its mesh is selected; under 2 minutes"
                         % QUICK_MAX_SCALE_FACES)
    ap.add_argument("--runs", type=int, help="papercraft runs per mesh (default 3; 1 with --quick)")
    ap.add_argument("--only", help="comma-separated mesh names (file name or stem; CGAL demo "
                                   "meshes also as cgal/NAME.off)")
    ap.add_argument("--no-build", action="store_true", help="use the existing build")
    ap.add_argument("--no-vsa", action="store_true", help="skip the CGAL VSA comparison")
    ap.add_argument("--no-scaling", action="store_true", help="skip the scaling series")
    ap.add_argument("--max-scale-faces", type=int,
                    help="skip scaling sizes above this (default 640000; %d with --quick)"
                         % QUICK_MAX_SCALE_FACES)
    ap.add_argument("--scale-mesh", default=SCALE_MESH, help="shared mesh for the scaling series")
    ap.add_argument("--vsa-repeat", type=int,
                    help="vsa_compare --repeat (default 3; 1 with --quick)")
    ap.add_argument("--timeout", type=float, default=1800,
                    help="seconds before a single run is killed (default 1800)")
    ap.add_argument("--shared-dir", default=os.path.join(os.path.dirname(ROOT), "shared",
                                                         "meshes"),
                    help="the shared test meshes (default ../shared/meshes from the repo root)")
    ap.add_argument("--papercraft", default=os.path.join(BUILD_DIR, "bin", "papercraft"))
    ap.add_argument("--vsa-compare", default=os.path.join(BUILD_DIR, "bin", "vsa_compare"))
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "results.json"),
                    help="where to write the raw results")
    ap.add_argument("--markdown", default=os.path.join(ROOT, "docs", "benchmarks.md"),
                    help="where to write the tables")
    args = ap.parse_args(argv)
    args.papercraft_options = extra
    if args.runs is None:
        args.runs = 1 if args.quick else 3
    if args.vsa_repeat is None:
        args.vsa_repeat = 1 if args.quick else 3
    if args.max_scale_faces is None:
        args.max_scale_faces = QUICK_MAX_SCALE_FACES if args.quick else 640000
    if args.runs < 1 or args.vsa_repeat < 1:
        ap.error("--runs and --vsa-repeat must be at least 1")
    return args


def build(with_vsa):
    targets = ["papercraft"] + (["vsa_compare"] if with_vsa else [])
    for cmd in (["cmake", "--preset", "release"],
                ["cmake", "--build", "--preset", "release", "--target"] + targets):
        log("$ " + shlex.join(cmd))
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            log((r.stdout + r.stderr)[-3000:])
            log("run_benchmarks: `%s` failed (exit %d); fix the build or pass --no-build"
                % (shlex.join(cmd), r.returncode))
            return False
    return True


def strip_options(options, names):
    out, skip = [], False
    for a in options:
        if skip:
            skip = False
            continue
        if a in names:
            skip = True
            continue
        if any(a.startswith(n + "=") for n in names):
            continue
        out.append(a)
    return out


def main(argv):
    args = parse_args(argv)
    t_start = time.perf_counter()
    if not args.no_build and not build(not args.no_vsa):
        return 1
    if not os.access(args.papercraft, os.X_OK):
        log("run_benchmarks: %s is not there; build first (cmake --preset release && cmake "
            "--build --preset release) or pass --papercraft" % args.papercraft)
        return 1
    notes = []
    if os.path.abspath(args.papercraft) != os.path.join(BUILD_DIR, "bin", "papercraft"):
        notes.append("papercraft binary: %s (not this checkout's build: the commit below is "
                     "the runner's, not necessarily the binary's)" % args.papercraft)
    vsa_bin = None
    if not args.no_vsa:
        if os.access(args.vsa_compare, os.X_OK):
            vsa_bin = args.vsa_compare
        else:
            notes.append("%s not built: VSA comparison skipped" % args.vsa_compare)

    meshes = shared_meshes(args.shared_dir, notes) + cgal_demo_meshes(notes)
    if args.only:
        names = [n.strip() for n in args.only.split(",") if n.strip()]
        unknown = [n for n in names if not any(matches(m, [n]) for m in meshes)]
        if unknown:
            notes.append("--only: no mesh named %s" % ", ".join(unknown))
        meshes = [m for m in meshes if matches(m, names)]
    elif args.quick:
        meshes = [m for m in meshes if m["id"] in QUICK_MESHES]
    for n in notes:
        log("note: " + n)

    command = "python3 bench/run_benchmarks.py" + (" " + shlex.join(argv) if argv else "")
    results = {
        "version": 1,
        "machine": machine_info(args.papercraft),
        "options": {"command": command, "runs": args.runs, "quick": args.quick,
                    "only": args.only, "vsa": vsa_bin is not None,
                    "scaling": not args.no_scaling, "max_scale_faces": args.max_scale_faces,
                    "scale_mesh": args.scale_mesh, "vsa_repeat": args.vsa_repeat,
                    "timeout_s": args.timeout, "papercraft": args.papercraft,
                    "papercraft_options": args.papercraft_options,
                    "shared_dir": args.shared_dir,
                    "results_file": os.path.relpath(args.results, ROOT)},
        "notes": notes,
        "meshes": [],
    }

    # 1. papercraft on every mesh
    for i, mesh in enumerate(meshes, 1):
        row = run_papercraft(args.papercraft, mesh["path"], mesh["stem"],
                             args.papercraft_options, args.runs, args.timeout)
        row["mesh"] = mesh
        results["meshes"].append(row)
        s = row["summary"]
        log("[%d/%d] %-28s %s s, %s MiB, parts %s%s"
            % (i, len(meshes), mesh["name"], f_time(s.get("wall_s")),
               f_num(s.get("peak_mb"), "%.0f"), f_parts(s),
               ("  " + failure_text(s)) if failure_text(s) else ""))

    # 2. VSA at our part counts
    if vsa_bin:
        results["vsa"] = []
        for row in results["meshes"]:
            mesh = row["mesh"]
            proxies, why = vsa_proxies_for(row["summary"])
            entry = {"mesh": mesh["name"], "mesh_id": mesh["id"], "why": why,
                     "ours": row["summary"]}
            if proxies is None:
                entry.update(exit_code=None, message="skipped: " + why)
            else:
                entry.update(run_vsa(vsa_bin, mesh, proxies, args.vsa_repeat, args.timeout))
                entry["requested"] = proxies
                m = re.search(r"below F/3 = (\d+)", entry.get("message") or "")
                if entry["exit_code"] == 2 and m and not row["summary"].get("parts") \
                        and int(m.group(1)) > 1:
                    # Our face count was unknown, so the fixed count was not clamped: retry.
                    proxies = int(m.group(1)) - 1
                    entry["why"] = "our part count unknown; fixed %d" % proxies
                    entry.update(run_vsa(vsa_bin, mesh, proxies, args.vsa_repeat, args.timeout))
                    entry["requested"] = proxies
            results["vsa"].append(entry)
            res = entry.get("result")
            log("vsa %-28s %s" % (mesh["name"], "%d proxies, %.3g s, RMS %.4f"
                                  % (res["proxies"], res["seconds"], res["rms_error"]) if res
                                  else "exit %s: %s" % (entry.get("exit_code"),
                                                        entry.get("message"))))

    # 3. The paper's bunny setting
    ref_mesh = next((m for m in meshes if m["id"] == REFERENCE_MESH), None)
    if ref_mesh is None:
        why = ("not run: %s is not among the meshes of this run%s" %
               (REFERENCE_MESH, " (--quick or --only)" if args.quick or args.only else ""))
        results["reference"] = {"note": why}
    else:
        opts = strip_options(args.papercraft_options, ["--max-error", "--lambda"])
        ref = run_papercraft(args.papercraft, ref_mesh["path"], ref_mesh["stem"] + "-paper",
                             opts + REFERENCE_OPTIONS, args.runs, args.timeout)
        results["reference"] = {"mesh": REFERENCE_MESH, "options": REFERENCE_OPTIONS,
                                "run": ref, "vsa": []}
        s = ref["summary"]
        log("reference %s %s: %s s, parts %s, RMS %s" % (
            REFERENCE_MESH, " ".join(REFERENCE_OPTIONS), f_time(s.get("wall_s")), f_parts(s),
            f_error(s, "rms_error")))
        if vsa_bin:
            counts = [REFERENCE_FIGURES[0]["parts"]]
            if s.get("parts") and s["parts"] not in counts:
                counts.append(s["parts"])
            for n in counts:
                v = run_vsa(vsa_bin, ref_mesh, n, args.vsa_repeat, args.timeout)
                v["requested"] = n
                results["reference"]["vsa"].append(v)

    # 4. Scaling
    if not args.no_scaling:
        results["scaling"] = []
        source = os.path.join(args.shared_dir, args.scale_mesh)
        if not os.path.isfile(source):
            notes.append("scaling skipped: %s not found" % source)
            del results["scaling"]
        else:
            for target in SCALE_SIZES:
                entry = {"faces_target": target}
                if target > args.max_scale_faces:
                    entry["note"] = "skipped (above --max-scale-faces %d)" % args.max_scale_faces
                    results["scaling"].append(entry)
                    continue
                t0 = time.perf_counter()
                path, recipe, st = scaled_mesh(source, target)
                entry.update(path=path, recipe=recipe, mesh_stats=st, faces=st.get("faces"),
                             make_s=time.perf_counter() - t0)
                entry["run"] = run_papercraft(args.papercraft, path, "scaling-%d" % target,
                                              args.papercraft_options, args.runs, args.timeout)
                s = entry["run"]["summary"]
                log("scaling %7d faces: %s s, %s MiB%s" % (
                    entry["faces"], f_time(s.get("wall_s")), f_num(s.get("peak_mb"), "%.0f"),
                    ("  " + failure_text(s)) if failure_text(s) else ""))
                results["scaling"].append(entry)
            ok = [e for e in results["scaling"] if get(e, "run", "summary", "wall_s")]
            stages = stage_columns([e["run"]["summary"] for e in ok])
            results["scaling_fit"] = {
                "source": args.scale_mesh,
                "wall": fit_exponent([(e["run"]["summary"].get("faces") or e["faces"],
                                       e["run"]["summary"]["wall_s"]["median"]) for e in ok]),
                "memory": fit_exponent([(e["run"]["summary"].get("faces") or e["faces"],
                                         e["run"]["summary"]["peak_mb"]) for e in ok]),
                "stages": {c: fit_exponent([(e["run"]["summary"].get("faces") or e["faces"],
                                             get(e, "run", "summary", "timings_s", c, "median"))
                                            for e in ok]) for c in stages},
            }

    # 5. Targets and outputs
    results["targets"] = evaluate_targets(results)
    results["machine"]["load_average_end"] = list(os.getloadavg())
    results["elapsed_s"] = time.perf_counter() - t_start

    old = ""
    if os.path.isfile(args.markdown):
        with open(args.markdown, encoding="utf-8") as f:
            old = f.read()
    manual = MANUAL_RE.findall(old) or [DEFAULT_MANUAL]
    for path, text in ((args.results, json.dumps(results, indent=1) + "\n"),
                       (args.markdown, render_markdown(results, manual))):
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    for t in results["targets"]:
        log("target %-55s %s" % (t["target"], t["status"]))
    log("wrote %s and %s in %.0f s" % (os.path.relpath(args.results, ROOT),
                                       os.path.relpath(args.markdown, ROOT),
                                       results["elapsed_s"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
