#!/usr/bin/env python3
"""The `motiongraph` command-line tool as a user runs it, on real data.

Usage: cli_test.py MOTIONGRAPH_BINARY MOCAP_DIR WORK_DIR

Builds a small graph, follows paths with `synth` (a circle, a zigzag whose end
the walks cannot reach, the cost-to-go option, a bad option) and runs the
circle-radius table of `sweep`, checking exit codes, metrics and messages.
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import unittest

BINARY, DATA, WORK = sys.argv[1:4]
GRAPH = os.path.join(WORK, "cli-walks.mgraph")


def run(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True,
                          timeout=300)


class CliTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(WORK, exist_ok=True)
        # A fixed threshold: these tests are about synthesis, not about the
        # automatic threshold choice (tested in common_graph_test).
        r = run("build", "--data", os.path.join(DATA, "16"), "--clips",
                "16_1[1-6]", "--fps", "30", "--threshold", "rms:0.08",
                "--no-mirror", "--quiet", "--out", GRAPH)
        assert r.returncode == 0, r.stderr

    def synth(self, *args, code=0):
        metrics = os.path.join(WORK, "metrics.json")
        if os.path.exists(metrics):
            os.remove(metrics)
        r = run("synth", "--graph", GRAPH, "--metrics", metrics, *args)
        if code is not None:
            self.assertEqual(r.returncode, code, r.stderr)
        with open(metrics) as f:
            return r.stdout, json.load(f)

    def test_circle_reaches_the_end(self):
        out, m = self.synth("--circle", "1.41")
        self.assertTrue(m["halted"])
        self.assertFalse(m["overshoot"])
        self.assertLessEqual(m["end_distance_m"], 0.3 + 1e-6)
        self.assertIn("reached the end", out)
        self.assertEqual(m["outcome"], "reached_end")
        self.assertTrue(m["followed"])
        # The path as followed: a closed circle from the origin.
        self.assertAlmostEqual(m["path_length_m"], 2 * 3.14159265 * 1.41, 2)
        self.assertEqual(m["path_xz_m"][0], [0, 0])
        self.assertLess(abs(m["path_xz_m"][-1][0]) + abs(m["path_xz_m"][-1][1]), 1e-6)

    def test_exit_codes_say_whether_the_walk_followed(self):
        # 8 m need more than 2 s of motion: the cap (exit 4).
        out, m = self.synth("--line", "8", "--max-motion", "2", code=4)
        self.assertEqual(m["outcome"], "motion_cap")
        self.assertFalse(m["followed"])
        self.assertIn("motion cap", out)
        # A tolerance no walker meets: cannot follow (exit 3).
        out, m = self.synth("--line", "8", "--follow-tolerance", "0.01", code=3)
        self.assertEqual(m["outcome"], "cannot_follow")
        self.assertIn("DID NOT follow", out)
        # --quiet stays quiet only when the walk followed.
        r = run("synth", "--graph", GRAPH, "--line", "4", "--quiet")
        self.assertEqual((r.returncode, r.stdout), (0, ""))
        r = run("synth", "--graph", GRAPH, "--line", "8", "--quiet",
                "--follow-tolerance", "0.01")
        self.assertEqual(r.returncode, 3)
        self.assertIn("outcome", r.stdout)

    def test_invalid_input_exits_2_naming_it(self):
        # Command-line errors (CLI11's own codes were 104-114) and values out
        # of range (some exited 1, some were silently taken as "the default").
        for args, says in [
                (["synth", "--graph", GRAPH, "--line", "4", "--keep", "0"],
                 "--keep"),
                (["synth", "--graph", GRAPH, "--bogus"], "--bogus"),
                (["synth", "--graph", GRAPH, "--circle", "abc"], "--circle"),
                (["synth", "--line", "4"], "--graph"),
                (["build", "--data", os.path.join(DATA, "16"), "--clips",
                  "16_15", "--fps", "-30", "--out",
                  os.path.join(WORK, "x.mgraph")], "--fps"),
                (["build", "--data", os.path.join(DATA, "16"), "--clips",
                  "16_15", "--bvh-scale", "nan", "--out",
                  os.path.join(WORK, "x.mgraph")], "--bvh-scale"),
                (["build", "--data", os.path.join(DATA, "16"), "--clips",
                  "16_15", "--window", "0", "--out",
                  os.path.join(WORK, "x.mgraph")], "window 0"),
                (["build", "--data", os.path.join(DATA, "16"), "--clips",
                  "16_15", "--bridges", "-1", "--out",
                  os.path.join(WORK, "x.mgraph")], "--bridges"),
                (["build", "--data", os.path.join(DATA, "16"), "--clips",
                  "16_15", "--bridge-max-rms", "nan", "--out",
                  os.path.join(WORK, "x.mgraph")], "--bridge-max-rms")]:
            r = run(*args)
            self.assertEqual(r.returncode, 2, (args, r.stderr))
            self.assertIn(says, r.stderr + r.stdout, args)
        self.assertEqual(run("synth", "--help").returncode, 0)
        # Motion written as JSON is not mocap: inspect says what it is for.
        motion = os.path.join(WORK, "motion.json")
        with open(motion, "w") as f:
            f.write('{"frames": []}\n')
        r = run("inspect", motion)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("write .bvh to read it back", r.stderr)

    def test_inspect_summarises_a_graph_file(self):
        # The class's graph: six walks at 30 Hz, unmirrored, automatic labels.
        r = run("inspect", GRAPH)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"graph \S+cli-walks.mgraph: skeleton '16' "
                         r"\(\d+ joints\), 30 Hz, 6 clip\(s\)")
        self.assertRegex(r.stdout, r"[0-9.]+% of the frames kept, 0 clip\(s\) "
                         r"dropped whole")
        self.assertIn("threshold: rms 0.08", r.stdout)
        rows = re.findall(r"^(16_1[1-6]) +\S* +(\d+) +(\d+) ", r.stdout,
                          re.MULTILINE)
        self.assertEqual([name for name, _, _ in rows],
                         ["16_1%d" % i for i in range(1, 7)])
        for _, frames, kept in rows:
            self.assertLess(0, int(kept))
            self.assertLessEqual(int(kept), int(frames))
        j = run("inspect", GRAPH, "--json")
        self.assertEqual(j.returncode, 0, j.stderr)
        g = json.loads(j.stdout)["graphs"][0]
        self.assertEqual(g["frame_rate_hz"], 30)
        self.assertEqual(len(g["clips"]), 6)
        # The same numbers as the text, and what the summary line says.
        self.assertEqual([(c["name"], str(c["frames"]), str(c["kept_frames"]))
                          for c in g["clips"]], rows)
        self.assertAlmostEqual(
            g["frames_kept_fraction"],
            sum(c["kept_frames"] for c in g["clips"]) / g["database_frames"])
        self.assertLessEqual(g["transition_rms_m"]["max"], 0.08 + 1e-9)
        # Walks only: no pair of kinds to bridge.
        self.assertEqual(g["bridges"], 0)
        self.assertNotIn("", g["labels"])
        # Mocap and graphs together is ambiguous; a file that is no graph is
        # named in full.
        r = run("inspect", GRAPH, os.path.join(DATA, "16"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("not both", r.stderr)
        bad = os.path.join(WORK, "not-a-graph.mgraph")
        with open(bad, "w") as f:
            f.write("hello\n")
        r = run("inspect", bad)
        self.assertEqual(r.returncode, 2)
        self.assertIn(bad + ": not a motiongraph graph file", r.stderr)

    def test_a_path_longer_than_a_server_takes_gets_a_units_warning(self):
        # From a server's default limit (200 m) on: a drawing in centimetres
        # (583 m of motion came from a 5 m drawing without a word).
        def synth_line(metres):
            path = os.path.join(WORK, "line%d.csv" % metres)
            with open(path, "w") as f:
                f.write("0,0\n0,%d\n" % metres)
            return run("synth", "--graph", GRAPH, "--path", path, "--max-motion", "2",
                       "--out", os.path.join(WORK, "line%d.bvh" % metres))
        r = synth_line(300)
        self.assertIn("warning: the path is 300 m long (coordinates are metres", r.stderr)
        self.assertIn("takes 200 m by default (--max-path-length-m)", r.stderr)
        self.assertNotIn("coordinates are metres", synth_line(150).stderr)

    def test_cost_to_go_changes_the_search_and_still_reaches_the_end(self):
        _, plain = self.synth("--figure-eight", "3")
        _, m = self.synth("--figure-eight", "3", "--cost-to-go", "0.5")
        self.assertTrue(m["halted"])
        # Deterministic search: a different objective, a different walk.
        self.assertNotEqual(m["total_path_error_m2"],
                            plain["total_path_error_m2"])
        self.assertNotEqual(m["expansions"], plain["expansions"])

    def test_corners_are_followed_and_a_walk_off_the_path_is_ended(self):
        # 90-degree corners every 2 m: these veering walks once circled the
        # end; they now follow the walkable path to its end. With a 2 s
        # horizon: on these six walks, which turn poorly, the default 2.5 s
        # strays 1.8 m off this zigzag (its walk is about 1 m off either way;
        # on the real graphs both reach the end).
        # It reaches the end, but on these walks it cuts a corner by about
        # 1.1 m, more than the follow tolerance, so it says it did not follow
        # (it said "reached_end" before the path's points were checked
        # against the walk), though it stays within 1 m of the line.
        out, m = self.synth("--zigzag", "2,6,45", "--horizon", "2", code=3)
        self.assertTrue(m["halted"])
        self.assertEqual(m["outcome"], "cannot_follow")
        self.assertFalse(m["followed"])
        self.assertLess(m["max_cross_track_m"], 1.0)
        self.assertGreater(m["max_path_miss_m"], 1.0)
        self.assertIn("from the walk traced in order", out)
        # A halt radius larger than the tolerance leaves the end to the
        # halting rule: a walk that halts 2 m short of a line's end followed.
        _, ln = self.synth("--line", "12", "--halt-radius", "2")
        self.assertEqual(ln["outcome"], "reached_end")
        self.assertLess(ln["max_path_miss_m"], 0.5)
        self.assertLess(m["duration_s"], 40)
        self.assertGreater(m["path_length_m"], m["followed_path_length_m"])
        self.assertGreater(len(m["followed_path_xz_m"]), 100)
        # A 1 cm halting radius they cannot meet: past the end the walk
        # wanders off until the search ends it (diverged) or the motion cap
        # does, and the outcome and exit code say it did not follow.
        metrics = os.path.join(WORK, "metrics.json")
        r = run("synth", "--graph", GRAPH, "--metrics", metrics, "--zigzag",
                "2,6,45", "--halt-radius", "0.01", "--out",
                os.path.join(WORK, "off.bvh"))
        with open(metrics) as f:
            m = json.load(f)
        self.assertFalse(m["halted"])
        self.assertFalse(m["followed"])
        if m["diverged"]:
            self.assertEqual((r.returncode, m["outcome"]), (3, "cannot_follow"))
            self.assertIn("stayed off the path", r.stdout)
        else:
            self.assertEqual((r.returncode, m["outcome"]), (4, "motion_cap"))

    def test_bad_cost_to_go_is_a_clear_error(self):
        for bad in ("-1", "4.5"):
            r = run("synth", "--graph", GRAPH, "--line", "5", "--cost-to-go",
                    bad)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--cost-to-go", r.stderr)
            self.assertIn(bad, r.stderr)

    def test_build_mirror_doubles_the_clips(self):
        out = os.path.join(WORK, "cli-mirror.mgraph")
        # Mirrored by default (and at 30 Hz), or on request; --no-mirror off.
        for flags, clips in (((), 4), (("--mirror",), 4), (("--no-mirror",), 2)):
            r = run("build", "--data", os.path.join(DATA, "16"), "--clips",
                    "16_1[1-2]", *flags, "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("clips %d, " % clips, r.stdout)
            self.assertIn("at 30 Hz", r.stdout)

    def test_build_reports_what_the_graph_can_follow(self):
        out = os.path.join(WORK, "cli-check.mgraph")
        # Walks that turn both ways, mirrored: every check path followed.
        r = run("build", "--data", os.path.join(DATA, "16"), "--clips",
                "16_1[1-9]", "--quiet", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"following check: line 10 m [0-9.]+ cm, "
                         r"circle r 1.5 m left [0-9.]+ cm, "
                         r"circle r 1.5 m right [0-9.]+ cm")
        self.assertNotIn("cannot follow", r.stdout)
        # One straight take cannot turn: a warning (the graph is written).
        r = run("build", "--data", os.path.join(DATA, "16"), "--clips",
                "16_15", "--no-mirror", "--quiet", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("warning: this graph cannot follow a circle of radius "
                      "1.5 m turning either way", r.stdout)
        self.assertIn("mirrored", r.stdout)
        self.assertTrue(os.path.exists(out))
        r = run("build", "--data", os.path.join(DATA, "16"), "--clips",
                "16_15", "--no-check", "--quiet", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("following check", r.stdout)

    def test_a_build_that_fails_shows_the_unit_warning(self):
        # The real BVH take at twice its scale: no graph comes out, and the
        # report says why (the figure's height) with the flag to fix it.
        out = os.path.join(WORK, "cli-scale.mgraph")
        if os.path.exists(out):
            os.remove(out)
        r = run("build", "--data", os.path.join(DATA, "bvh"), "--clips",
                "16_15", "--bvh-scale", "0.5", "--quiet", "--out", out)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("FAILED_PRECONDITION", r.stderr)
        self.assertRegex(r.stdout, r"warning: skeleton '16_15' .*outside the "
                         r"1.0-2.5 m of a person: .*--bvh-scale")
        self.assertFalse(os.path.exists(out))
        # `import` warns the same way, and the build it suggests reads the
        # clips as it did.
        r = run("import", os.path.join(DATA, "bvh"), "--clips", "16_15",
                "--bvh-scale", "0.5")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("outside the 1.0-2.5 m of a person", r.stdout + r.stderr)
        self.assertRegex(r.stdout, r"build: motiongraph build --data \S+ "
                         r"--clips '16_15' --bvh-scale 0.5 --out ")
        # The container's bake step passes BAKE_BUILD_FLAGS to the same build.
        bake = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                            "..", "deploy", "container", "bake-graphs.sh")
        baked = os.path.join(WORK, "baked")
        shutil.rmtree(baked, ignore_errors=True)
        os.makedirs(baked)
        for flags, code in (("--labels auto", 0), ("--bvh-scale 0.5", 1)):
            labels = os.path.join(os.path.dirname(bake), "..", "graphs",
                                  "subject16.labels")
            r = subprocess.run(
                ["bash", bake, "--mode", "context", "--mocap", DATA, "--out",
                 baked, "--cli", BINARY, "--labels", labels,
                 "b16=bvh:16_15@30"],
                capture_output=True, text=True, timeout=300,
                env=dict(os.environ, BAKE_BUILD_FLAGS=flags))
            self.assertEqual(r.returncode, code, flags + r.stdout + r.stderr)
            if code == 0:
                # The flag replaced the image's subject-16 labels.
                self.assertTrue(
                    os.path.exists(os.path.join(baked, "b16.mgraph")))
                self.assertIn("labels: automatic by root speed", r.stdout)
            else:
                # The flag reached the build: its figure is 0.5 m per unit.
                self.assertIn("0.5 m per unit (--bvh-scale)", r.stdout)

    def test_build_warns_of_a_name_no_server_serves(self):
        out = os.path.join(WORK, "My Walks (v2).mgraph")
        r = run("build", "--data", os.path.join(DATA, "16"), "--clips", "16_1[1-3]",
                "--fps", "30", "--no-check", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("warning: motiongraph-server --graphs would not serve it: its "
                      "name 'My Walks (v2)'", r.stdout)
        r = run("build", "--data", os.path.join(DATA, "16"), "--clips", "16_1[1-3]",
                "--fps", "30", "--no-check", "--out", os.path.join(WORK, "walks.bin"))
        self.assertIn("would not serve it: it reads only .mgraph files", r.stdout)
        self.assertNotIn("would not serve", run(
            "build", "--data", os.path.join(DATA, "16"), "--clips", "16_1[1-3]",
            "--fps", "30", "--no-check", "--out",
            os.path.join(WORK, "my-walks_v2.mgraph")).stdout)

    def test_a_truncated_take_is_named_or_left_out_on_request(self):
        # A folder of takes, one cut off mid-frame: the build names it by its
        # path and line and says how to build from the rest; with the flag it
        # builds from the rest and names what it left out.
        data = os.path.join(WORK, "truncated", "session")
        shutil.rmtree(os.path.dirname(data), ignore_errors=True)
        os.makedirs(data)
        for name in ("16.asf", "16_11.amc", "16_12.amc"):
            shutil.copy(os.path.join(DATA, "16", name), data)
        with open(os.path.join(DATA, "16", "16_13.amc")) as f:
            text = f.read()
        with open(os.path.join(data, "16_13.amc"), "w") as f:
            f.write(text[:text.index("upperback", len(text) // 2) + 14])
        out = os.path.join(WORK, "cli-truncated.mgraph")
        if os.path.exists(out):
            os.remove(out)
        data_dir = os.path.dirname(data)
        r = run("build", "--data", data_dir, "--quiet", "--out", out)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertRegex(r.stderr, re.escape(os.path.join(data, "16_13.amc")) +
                         r":\d+: bone 'upperback' expects 3 values")
        self.assertIn("--skip-unreadable", r.stderr)
        self.assertFalse(os.path.exists(out))
        r = run("build", "--data", data_dir, "--skip-unreadable", "--quiet",
                "--out", out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("warning: skipped, cannot be read: " +
                      os.path.join(data, "16_13.amc"), r.stdout)
        self.assertIn("clips 4, ", r.stdout)  # two takes, mirrored
        r = run("import", data_dir, "--skip-unreadable")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("--skip-unreadable --out", r.stdout)
        # A second skeleton whose only take cannot be read: inspect lists it
        # without clips, not as a figure 0 m tall.
        other = os.path.join(data_dir, "other")
        os.makedirs(other)
        shutil.copy(os.path.join(DATA, "14", "14.asf"), other)
        with open(os.path.join(other, "14_21.amc"), "w") as f:
            f.write(text[:text.index("upperback", len(text) // 2) + 14])
        r = run("inspect", data_dir, "--skip-unreadable")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("skeleton group '14': 1 skeleton file(s), no clips", r.stdout)
        self.assertIn("skeleton group '16': 1 skeleton file(s), 2 clip(s)", r.stdout)
        r = run("inspect", data_dir, "--skip-unreadable", "--json")
        groups = {g["name"]: g for g in json.loads(r.stdout)["groups"]}
        self.assertIsNone(groups["14"]["height_m"])
        self.assertGreater(groups["16"]["height_m"], 1.5)

    def test_sweep_writes_the_circle_radius_table(self):
        out_dir = os.path.join(WORK, "sweep")
        r = run("sweep", "--data", DATA, "--fps", "30", "--tables", "8",
                "--walk-clips", "16_1[1-6]", "--out-dir", out_dir)
        self.assertEqual(r.returncode, 0, r.stderr[-2000:])
        with open(os.path.join(out_dir, "sweep.md")) as f:
            md = f.read()
        self.assertIn("Table 8", md)
        for radius in ("1.30 m", "1.41 m", "3.00 m"):
            self.assertIn("| %s |" % radius, md)
        with open(os.path.join(out_dir, "sweep.csv"), newline="") as f:
            rows = list(csv.reader(f))[1:]
        # 7 radii x 3 builds x 2 cost-to-go settings.
        self.assertEqual(len(rows), 42)
        self.assertTrue(all(row[0] == "8" for row in rows))
        self.assertEqual({row[4] for row in rows}, {"0.0", "0.5"})
        self.assertEqual({row[1] for row in rows},
                         {"rms 0.08 m, spacing 0.2 s (defaults)",
                          "rms 0.12 m, spacing 0.1 s",
                          "defaults + mirrored clips"})
        # The mirrored build has twice the clips and more transitions.
        transitions = {row[1]: int(row[14]) for row in rows}
        self.assertGreater(transitions["defaults + mirrored clips"],
                           transitions["rms 0.08 m, spacing 0.2 s (defaults)"])
        self.assertTrue(all(float(row[7]) > 0 for row in rows))  # RMS, metres


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
