#!/usr/bin/python3
"""Feet before/after table: runs `motiongraph synth` on a graph for a set of
paths, with and without footskate cleanup and with both transition blends,
and prints the README's "Feet" tables (markdown) from the metrics JSON.

  tests/bench/feet_table.py build/server/motiongraph GRAPH.mgraph [--labels walk]

Not a test (no assertions): a benchmark whose numbers go in the README.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

PATHS = [
    ("circle r = 1.41 m", ["--circle", "1.41"]),
    ("line 14.1 m", ["--line", "14.1"]),
    ("figure-eight, 3 m lobes", ["--figure-eight", "3"]),
    ("zigzag 6 x 2 m, 60 deg", ["--zigzag", "2,6,60"]),
    ("spiral 1.5 -> 4 m, 2 turns", ["--spiral", "1.5,4,2"]),
]


def synth(tool, graph, path_args, extra, tmp):
    out = os.path.join(tmp, "m.json")
    cmd = [tool, "synth", "--graph", graph, "--quiet", "--metrics", out]
    cmd += path_args + extra
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode not in (0, 3, 4, 5):
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr}")
    with open(out) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tool")
    ap.add_argument("graph")
    ap.add_argument("--labels", default="")
    args = ap.parse_args()
    extra = ["--labels", args.labels] if args.labels else []
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, path_args in PATHS:
            r = {}
            for blend in ("linear", "inertialized"):
                for clean in (False, True):
                    flags = extra + ["--transition-blend", blend]
                    if not clean:
                        flags.append("--no-cleanup")
                    r[(blend, clean)] = synth(args.tool, args.graph, path_args,
                                              flags, tmp)
            rows.append((name, r))
    cm = 100.0
    print("| Path | drift cm/frame before -> after | skate ratio before -> after"
          " | IK error ankle / toe (mm) | root moved (frames, max cm) |"
          " slowed to the source's speed (leg-frames, fading foot behind"
          " by cm) |"
          " rotation speed / p99 before -> after |"
          " fastest joint / its source fastest before -> after |"
          " correction / p99 |"
          " RMS before -> after (cm) | cross-track RMS before -> after (cm) |"
          " cleanup CPU ms per s |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, r in rows:
        b, a = r[("linear", False)], r[("linear", True)]
        print(f"| {name} | {b['mean_slide_per_contact_m'] * cm:.3f} -> "
              f"{a['mean_slide_per_contact_m'] * cm:.4f} | "
              f"{b['skate_ratio']:.3f} -> {a['skate_ratio']:.3f} | "
              f"{a['ik_max_ankle_error_m'] * 1000:.3f} / "
              f"{a['ik_max_lock_error_m'] * 1000:.3f} | "
              f"{a['root_adjusted_frames']} of {a['frames']}, "
              f"{a['max_root_shift_m'] * cm:.2f} | "
              f"{a['speed_limited_leg_frames']}, "
              f"{a['max_speed_limited_lag_m'] * cm:.1f} | "
              f"{b['max_rotation_speed_ratio']:.2f} -> "
              f"{a['max_rotation_speed_ratio']:.2f} | "
              f"{b['max_rotation_speed_over_source_max']:.2f} -> "
              f"{a['max_rotation_speed_over_source_max']:.2f} | "
              f"{a['max_correction_speed_ratio']:.2f} | "
              f"{b['rms_deviation_m'] * cm:.2f} -> "
              f"{a['rms_deviation_m'] * cm:.2f} | "
              f"{b['rms_cross_track_m'] * cm:.2f} -> "
              f"{a['rms_cross_track_m'] * cm:.2f} | "
              f"{a['cleanup_cpu_ms_per_motion_s']:.3f} |")
    print()
    print("| Path | transitions | velocity jump max, linear | inertialized |"
          " p99 in transitions, linear | inertialized | source p99 |"
          " drift after cleanup, inertialized (cm/frame) | outcome linear /"
          " inertialized |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    for name, r in rows:
        lin, ine = r[("linear", False)], r[("inertialized", False)]
        inc = r[("inertialized", True)]
        print(f"| {name} | {lin['transitions_used']} / "
              f"{ine['transitions_used']} | "
              f"{lin['max_transition_jump_rad_s']:.2f} | "
              f"{ine['max_transition_jump_rad_s']:.2f} | "
              f"{lin['transition_jump_p99_rad_s']:.2f} | "
              f"{ine['transition_jump_p99_rad_s']:.2f} | "
              f"{lin['source_jump_p99_rad_s']:.2f} | "
              f"{inc['mean_slide_per_contact_m'] * cm:.4f} | "
              f"{lin['outcome']} / {ine['outcome']} |")


if __name__ == "__main__":
    main()
