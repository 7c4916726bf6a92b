#!/usr/bin/env python3
"""Tests of the benchmark runner and mesh tools, against a fake papercraft that writes reports
with every key, with the keys of a partial pipeline only, or fails.

    python3 -m unittest discover -s bench -p 'test_*.py'      (also registered with CTest)
"""

import json
import os
import struct
import sys
import tempfile
import textwrap
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesh_tools  # noqa: E402
import run_benchmarks as rb  # noqa: E402

CUBE_OBJ = """v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1
f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7
f 4 1 5\nf 4 5 8
"""

FULL_METRICS = {"parts": 3, "parts_by_surface": {"plane": 2, "cylinder": 1, "cone": 0},
                "rms_error": 0.0081, "max_error": 0.049, "segmentation_rms_error": 0.0062,
                "segmentation_max_error": 0.04, "seam_mismatch_max": 0.001, "overlaps": 0,
                "pages": 2}

# Writes report.json as papercraft would. FAKE_MODE: full | partial | segmentation | fail.
FAKE = textwrap.dedent("""\
    #!/usr/bin/env python3
    import json, os, sys
    mode = os.environ.get("FAKE_MODE", "full")
    args = sys.argv[1:]
    if args == ["--version"]:
        print("papercraft 0.0-fake"); sys.exit(0)
    if mode == "fail":
        print("papercraft: %s: malformed input at line 3" % args[0], file=sys.stderr)
        sys.exit(3)
    out = args[args.index("-o") + 1]
    os.makedirs(out, exist_ok=True)
    report = {"version": 1, "status": "ok", "input": {"faces": 12, "faces_in_file": 12},
              "timings_s": {"load": 0.01, "total": 0.01}, "parts": [], "metrics": {},
              "peak_memory_mb": 5.0, "options": {"argv": args}}
    if mode == "partial":
        report["skipped_stages"] = ["initial", "iterative"]
    elif mode == "segmentation":
        report["metrics"] = {"segmentation_rms_error": 0.01, "segmentation_max_error": 0.05}
        report["parts"] = [{"id": 0, "surface": "plane"}, {"id": 1, "surface": "cone"}]
    else:
        report["metrics"] = METRICS
        report["timings_s"] = {"load": 0.01, "initial": 0.02, "iterative": 0.03, "total": 0.06}
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump(report, f)
    """).replace("METRICS", repr(FULL_METRICS))


class Fixture(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.fake = os.path.join(self.dir, "papercraft")
        with open(self.fake, "w") as f:
            f.write(FAKE)
        os.chmod(self.fake, 0o755)
        self.meshes = os.path.join(self.dir, "meshes")
        os.makedirs(self.meshes)
        with open(os.path.join(self.meshes, "cube.obj"), "w") as f:
            f.write(CUBE_OBJ)
        self.old_out, self.old_log = rb.BENCH_OUT, rb.log
        rb.BENCH_OUT = os.path.join(self.dir, "out")
        rb.log = lambda msg: None

    def tearDown(self):
        rb.BENCH_OUT, rb.log = self.old_out, self.old_log
        os.environ.pop("FAKE_MODE", None)
        self.tmp.cleanup()

    def run_fake(self, mode, runs=2):
        os.environ["FAKE_MODE"] = mode
        return rb.run_papercraft(self.fake, os.path.join(self.meshes, "cube.obj"), "cube", [],
                                 runs, 60)


class SummaryTest(Fixture):
    def test_full_report(self):
        s = self.run_fake("full")["summary"]
        self.assertEqual(s["ok_runs"], 2)
        self.assertEqual(rb.f_parts(s), "3 (2/1/0)")
        self.assertEqual(s["error_kind"], "surface")
        self.assertEqual(rb.f_error(s, "rms_error"), "0.0081 ᵐ")
        self.assertEqual(rb.f_ours_error(s, "rms"), "0.0062 ˢ")  # VSA compares like with like
        self.assertEqual(s["pages"], 2)
        self.assertEqual(rb.seg_time(s), 0.05)
        self.assertEqual(s["timings_s"]["total"]["n"], 2)

    def test_partial_report_shows_dashes(self):
        s = self.run_fake("partial")["summary"]
        for key in ("rms_error", "max_error"):
            self.assertEqual(rb.f_error(s, key), rb.DASH)
        self.assertEqual(rb.f_parts(s), rb.DASH)
        self.assertIsNone(s["seam_mismatch_max"])
        self.assertEqual(s["skipped_stages"], ["initial", "iterative"])
        self.assertIsNone(rb.seg_time(s))

    def test_segmentation_error_fallback_and_surface_counts(self):
        s = self.run_fake("segmentation")["summary"]
        self.assertEqual(s["error_kind"], "segmentation")
        self.assertEqual(rb.f_error(s, "max_error"), "0.0500 ˢ")
        self.assertEqual(rb.f_parts(s), "2 (1/0/1)")

    def test_failing_run_is_recorded(self):
        row = self.run_fake("fail", runs=1)
        s = row["summary"]
        self.assertEqual(s["ok_runs"], 0)
        self.assertEqual(s["failure"]["exit_code"], 3)
        self.assertIn("malformed input", s["failure"]["message"])
        self.assertIsNone(row["report"])

    def test_stale_report_is_not_read(self):
        self.run_fake("full", runs=1)
        self.assertIsNone(self.run_fake("fail", runs=1)["report"])


class EndToEndTest(Fixture):
    def main(self, *extra):
        md = os.path.join(self.dir, "benchmarks.md")
        res = os.path.join(self.dir, "results.json")
        argv = ["--no-build", "--no-vsa", "--no-scaling", "--runs", "1", "--only", "cube",
                "--shared-dir", self.meshes, "--papercraft", self.fake, "--markdown", md,
                "--results", res] + list(extra)
        self.assertEqual(rb.main(argv), 0)
        with open(md, encoding="utf-8") as f, open(res) as g:
            return f.read(), json.load(g)

    def test_manual_section_is_kept(self):
        md = os.path.join(self.dir, "benchmarks.md")
        manual = ("<!-- manual -->\n## bench_surface\n\n| a | b |\n|---|---|\n| 1 | 2 |\n"
                  "<!-- /manual -->")
        with open(md, "w") as f:
            f.write("# old\n\nstale table\n\n" + manual + "\n\ntrailing\n")
        text, results = self.main()
        self.assertIn(manual, text)
        self.assertNotIn("stale table", text)
        text2, _ = self.main()
        self.assertEqual(text2.count(manual), 1)
        self.assertEqual(results["meshes"][0]["summary"]["parts"], 3)
        self.assertIn("| cube.obj | 12 | 3 (2/1/0) |", text)

    def test_options_after_double_dash_reach_papercraft(self):
        _, results = self.main("--", "--lambda", "3")
        self.assertEqual(results["meshes"][0]["command"][-2:], ["--lambda", "3"])
        self.assertEqual(results["options"]["papercraft_options"], ["--lambda", "3"])

    def test_targets_without_the_big_bunny(self):
        _, results = self.main()
        statuses = {t["target"]: t["status"] for t in results["targets"]}
        self.assertEqual(statuses["stanford-bunny.obj whole pipeline < 10 s"], "NOT MEASURED")
        mem = results["targets"][-1]
        self.assertEqual(mem["status"], "MET")


class HelpersTest(unittest.TestCase):
    def test_strip_options(self):
        self.assertEqual(rb.strip_options(["--lambda", "3", "--parts", "9", "--max-error=0.1"],
                                          ["--max-error", "--lambda"]), ["--parts", "9"])

    def test_fit_exponent(self):
        pts = [(n, 2e-6 * n ** 1.5) for n in (1e4, 4e4, 1.6e5)]
        self.assertAlmostEqual(rb.fit_exponent(pts), 1.5)
        self.assertIsNone(rb.fit_exponent(pts[:1]))

    def test_vsa_proxies_clamped_below_a_third_of_the_faces(self):
        self.assertEqual(rb.vsa_proxies_for({"parts": 35, "faces": 6598})[0], 35)
        self.assertEqual(rb.vsa_proxies_for({"parts": None, "faces": 48})[0], 15)
        self.assertIsNone(rb.vsa_proxies_for({"parts": 20, "faces": 48})[0])


class MeshToolsTest(unittest.TestCase):
    def cube(self):
        with tempfile.NamedTemporaryFile("w", suffix=".obj", delete=False) as f:
            f.write(CUBE_OBJ)
        try:
            return mesh_tools.read_mesh(f.name)
        finally:
            os.unlink(f.name)

    def test_subdivision_keeps_a_closed_oriented_mesh(self):
        V, F = mesh_tools.subdivide(*self.cube())
        st = mesh_tools.stats(V, F)
        self.assertEqual((st["faces"], st["boundary_edges"], st["nonmanifold_edges"]),
                         (48, 0, 0))
        directed = {(a, b) for f in F for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
        self.assertEqual(len(directed), 3 * len(F))

    def test_decimation_is_deterministic_and_near_the_target(self):
        V, F = self.cube()
        for _ in range(3):
            V, F = mesh_tools.subdivide(V, F)  # 768 faces
        a = mesh_tools.scale_to(V, F, 200)
        b = mesh_tools.scale_to(V, F, 200)
        self.assertEqual(a, b)
        self.assertLess(abs(len(a[1]) - 200), 100)

    def test_tristrips_decode_with_alternating_winding_and_restart(self):
        F = []
        mesh_tools._decode_strips([0, 1, 2, 3, -1, 4, 5, 6], F)
        self.assertEqual(F, [(0, 1, 2), (2, 1, 3), (4, 5, 6)])

    def test_little_endian_binary_off(self):
        data = b"OFF BINARY\n" + struct.pack("<3i", 3, 1, 0) + struct.pack("<9f", *range(9)) \
            + struct.pack("<4i", 3, 0, 1, 2)
        V, F = mesh_tools.read_off(data)
        self.assertEqual((len(V), F), (3, [(0, 1, 2)]))
        self.assertEqual(V[1], (3.0, 4.0, 5.0))


if __name__ == "__main__":
    unittest.main()
