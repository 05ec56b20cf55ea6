#!/usr/bin/python3
"""Tests of deploy/container/configure-podman.py on temporary files (never /etc).

The script edits a root-owned file that other people's tools also read, so each behaviour it
promises is checked: creation, insertion under existing tables, idempotence, keeping other
content and conflicting values, refusing invalid TOML, --check exit codes, the backup.
"""

import os
import subprocess
import sys
import tempfile
import tomllib
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy",
                      "container", "configure-podman.py")
ULIMITS = ["nofile=16384:16384", "nproc=8192:8192"]


class ConfigurePodmanTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.file = os.path.join(self.dir.name, "containers.conf")

    def tearDown(self):
        self.dir.cleanup()

    def run_script(self, *extra):
        return subprocess.run([sys.executable, SCRIPT, "--file", self.file, *extra],
                              capture_output=True, text=True)

    def write(self, text):
        with open(self.file, "w", encoding="utf-8") as f:
            f.write(text)

    def read(self):
        with open(self.file, encoding="utf-8") as f:
            return f.read()

    def test_creates_missing_file_with_both_settings(self):
        self.assertEqual(self.run_script().returncode, 0)
        data = tomllib.loads(self.read())
        self.assertEqual(data["containers"]["default_ulimits"], ULIMITS)
        self.assertEqual(data["engine"]["runtime"], "runc")
        self.assertFalse(os.path.exists(self.file + ".motiongraph-orig"))

    def test_second_run_changes_nothing(self):
        self.run_script()
        before = self.read()
        result = self.run_script()
        self.assertEqual(result.returncode, 0)
        self.assertIn("already configured", result.stdout)
        self.assertEqual(self.read(), before)

    def test_inserts_under_existing_tables_and_keeps_everything_else(self):
        original = ('# site settings\n[containers]\nlog_size_max = 10\n\n'
                    '[engine]\nevents_logger = "file"\n\n[network]\nnetwork_backend = "netavark"\n')
        self.write(original)
        self.assertEqual(self.run_script().returncode, 0)
        text = self.read()
        data = tomllib.loads(text)
        self.assertEqual(data["containers"]["log_size_max"], 10)
        self.assertEqual(data["containers"]["default_ulimits"], ULIMITS)
        self.assertEqual(data["engine"]["events_logger"], "file")
        self.assertEqual(data["engine"]["runtime"], "runc")
        self.assertEqual(data["network"]["network_backend"], "netavark")
        self.assertTrue(text.startswith("# site settings\n"))
        self.assertEqual(text.count("[containers]"), 1)
        self.assertEqual(text.count("[engine]"), 1)
        with open(self.file + ".motiongraph-orig", encoding="utf-8") as f:
            self.assertEqual(f.read(), original)

    def test_keeps_a_conflicting_value_and_warns(self):
        self.write('[engine]\nruntime = "crun"\n')
        result = self.run_script()
        self.assertEqual(result.returncode, 0)
        self.assertIn("is kept", result.stderr)
        data = tomllib.loads(self.read())
        self.assertEqual(data["engine"]["runtime"], "crun")
        self.assertEqual(data["containers"]["default_ulimits"], ULIMITS)

    def test_refuses_invalid_toml_and_leaves_it_alone(self):
        self.write("[containers\n")
        result = self.run_script()
        self.assertEqual(result.returncode, 2)
        self.assertIn("not valid TOML", result.stderr)
        self.assertEqual(self.read(), "[containers\n")

    def test_check_reports_without_writing(self):
        self.write("[containers]\n")
        result = self.run_script("--check")
        self.assertEqual(result.returncode, 1)
        self.assertIn("default_ulimits", result.stdout)
        self.assertEqual(self.read(), "[containers]\n")
        self.run_script()
        self.assertEqual(self.run_script("--check").returncode, 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
