#!/usr/bin/python3
"""Example client of the motiongraph gRPC server (package motiongraph.v1).

Runs with Debian's python3-grpcio and python3-protobuf (use /usr/bin/python3):

  /usr/bin/python3 client/python/motiongraph_client.py --server 127.0.0.1:50051 list
  /usr/bin/python3 client/python/motiongraph_client.py --server 127.0.0.1:50051 \\
      circle --radius 1.41 --out circle.bvh

Verbs: list, skeleton, circle, path, random, steer, stats, health. A synthesis is written as
BVH (centimetres, channels Zrotation Xrotation Yrotation = Rz*Rx*Ry, as the C++
BVH reader and writer use), or JSON when the output ends in .json.

Generated stubs (motiongraph_pb2, motiongraph_pb2_grpc, health_pb2, ...) are
found in $MOTIONGRAPH_PYTHON_STUBS, else in build/client/python/gen of this
repository (the build makes them), else generated on the fly with protoc and
/usr/bin/grpc_python_plugin into a temporary directory.

Conventions (see proto/motiongraph/v1/motiongraph.proto): metres, seconds,
radians; Y up, floor = XZ plane; quaternions (w, x, y, z); joints depth-first.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PROTO_ROOT = os.path.join(REPO, "proto")
GRPC_PROTO_ROOT = "/usr/share/grpc-proto/grpc"


def _stubs_present(directory):
    return os.path.isfile(
        os.path.join(directory, "motiongraph", "v1", "motiongraph_pb2_grpc.py")
    ) and os.path.isfile(os.path.join(directory, "health", "v1", "health_pb2_grpc.py"))


def _generate_stubs():
    """Runs protoc into a temporary directory (removed at exit)."""
    protoc = shutil.which("protoc")
    plugin = "/usr/bin/grpc_python_plugin"
    if protoc is None or not os.path.exists(plugin):
        sys.exit(
            "motiongraph_client: no generated stubs found and protoc or "
            "grpc_python_plugin is missing (apt-get install protobuf-compiler "
            "protobuf-compiler-grpc grpc-proto), or set MOTIONGRAPH_PYTHON_STUBS"
        )
    out = tempfile.mkdtemp(prefix="motiongraph-stubs-")
    import atexit

    atexit.register(shutil.rmtree, out, True)
    for include, proto in (
        (PROTO_ROOT, "motiongraph/v1/motiongraph.proto"),
        (GRPC_PROTO_ROOT, "health/v1/health.proto"),
    ):
        subprocess.run(
            [protoc, "-I", include, "--python_out", out, "--grpc_out", out,
             "--plugin=protoc-gen-grpc=" + plugin, proto],
            check=True,
        )
    return out


def _find_stubs():
    env = os.environ.get("MOTIONGRAPH_PYTHON_STUBS")
    if env:
        if not _stubs_present(env):
            sys.exit("motiongraph_client: MOTIONGRAPH_PYTHON_STUBS=%s holds no stubs" % env)
        return env
    built = os.path.join(REPO, "build", "client", "python", "gen")
    if _stubs_present(built):
        return built
    return _generate_stubs()


sys.path.insert(0, _find_stubs())

import grpc  # noqa: E402
from health.v1 import health_pb2, health_pb2_grpc  # noqa: E402
from motiongraph.v1 import motiongraph_pb2 as pb  # noqa: E402
from motiongraph.v1 import motiongraph_pb2_grpc as pb_grpc  # noqa: E402


# ---------------------------------------------------------------- connection


def connect(args):
    options = [
        ("grpc.max_receive_message_length", 64 << 20),
        # Within the server's --min-client-ping-interval-s (10 s by default).
        ("grpc.keepalive_time_ms", 30000),
    ]
    if args.tls_ca:
        with open(args.tls_ca, "rb") as f:
            creds = grpc.ssl_channel_credentials(root_certificates=f.read())
        if args.tls_server_name:
            options.append(("grpc.ssl_target_name_override", args.tls_server_name))
        return grpc.secure_channel(args.server, creds, options=options)
    return grpc.insecure_channel(args.server, options=options)


def metadata(args):
    token = args.token
    if args.token_file:
        with open(args.token_file) as f:
            token = f.read().strip()
    return [("authorization", "Bearer " + token)] if token else []


# ------------------------------------------------------------------ paths


def circle_path(radius_m, points_per_metre=20.0):
    """The same polyline as common/path_io CirclePath: from the origin heading
    +Z, turning left (counter-clockwise seen from +Y), closed at the origin."""
    n = max(8, int(math.ceil(2.0 * math.pi * radius_m * points_per_metre)))
    points = [(0.0, 0.0)]
    for k in range(1, n):
        theta = 2.0 * math.pi * k / n
        points.append((radius_m * (1.0 - math.cos(theta)), radius_m * math.sin(theta)))
    points.append((0.0, 0.0))
    return points


class InvalidInput(RuntimeError):
    """A file whose contents are invalid: exit code 2, as motiongraph synth."""


def read_path_file(path):
    """Points (x, z) in metres and per-segment labels (or []) from a path file
    in the formats `motiongraph synth --path` reads: JSON {"points": [[x, z],
    ...], "labels": [...]} or a bare [[x, z], ...]; CSV one "x,z" (or
    "x,z,label") per line with an optional "x,z" header, '#' comments. The server checks the
    numbers (a NaN is INVALID_ARGUMENT naming the point); this only parses."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except UnicodeDecodeError as e:
        raise InvalidInput("%s: not UTF-8 text (%s)" % (path, e.reason))
    if text.startswith("\ufeff"):  # A byte-order mark, as spreadsheets write.
        text = text[1:]
    if not path.lower().endswith((".json", ".csv")):
        raise InvalidInput("%s: expected a .json or .csv path file (as motiongraph synth "
                           "--path)" % path)
    labels = []
    if path.lower().endswith(".json"):
        try:
            doc = json.loads(text)
        except ValueError as e:
            raise InvalidInput("%s: not JSON: %s" % (path, e))
        if isinstance(doc, dict):
            unknown = sorted(set(doc) - {"points", "labels", "spacing_m"})
            if unknown:
                # As motiongraph synth: a typo must not be silently ignored.
                raise InvalidInput('%s: unknown key "%s", expected "points", "labels" or '
                                   '"spacing_m"' % (path, unknown[0]))
            points, labels = doc.get("points"), doc.get("labels", [])
        else:
            points = doc
        if not isinstance(points, list):
            raise InvalidInput('%s: expected {"points": [[x, z], ...]} or [[x, z], ...]' % path)
        out = []
        for i, p in enumerate(points):
            if not (isinstance(p, list) and len(p) == 2
                    and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                            for v in p)):
                raise InvalidInput("%s: points[%d]: expected [x, z] numbers, got %r"
                                   % (path, i, p))
            try:
                x, z = float(p[0]), float(p[1])
            except OverflowError:  # A JSON integer of hundreds of digits.
                x = z = float("inf")
            if not (math.isfinite(x) and math.isfinite(z)):
                raise InvalidInput("%s: points[%d]: %r is not finite" % (path, i, p))
            out.append((x, z))
        if not (isinstance(labels, list) and all(isinstance(l, str) and l for l in labels)):
            raise InvalidInput('%s: "labels" must be an array of non-empty strings, one per '
                               'segment' % path)
        if labels and len(labels) + 1 != len(out):
            raise InvalidInput('%s: "labels" has %d entries; %d points take %d (one per '
                               'segment)' % (path, len(labels), len(out), len(out) - 1))
        return out, labels
    out = []
    header_possible = True
    for n, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0]  # A comment runs to the line's end.
        fields = [f.strip() for f in line.split(",")]
        if not line.strip():
            continue
        if header_possible and [f.lower() for f in fields[:2]] == ["x", "z"] \
                and (len(fields) == 2 or fields[2].lower() == "label"):
            header_possible = False
            continue
        header_possible = False
        if len(fields) not in (2, 3):
            hint = ""
            if len(fields) == 1:
                # What separates the fields instead (as synth says).
                for sep, name in ((";", "semicolons"), ("\t", "tabs"), (" ", "spaces")):
                    if sep in line.strip():
                        hint = " (fields are separated by commas; this line has %s)" % name
                        break
            raise InvalidInput('%s:%d: expected "x,z" or "x,z,label", got %d field(s)%s'
                               % (path, n, len(fields), hint))
        try:
            x, z = float(fields[0]), float(fields[1])
        except ValueError:
            raise InvalidInput("%s:%d: expected numbers, got %r" % (path, n, line))
        if not (math.isfinite(x) and math.isfinite(z)):
            raise InvalidInput("%s:%d: %r is not finite" % (path, n, line.strip()))
        out.append((x, z))
        # A label names the segment ending at its row: none on the first row,
        # and every later row has one or none does (as synth reads them).
        has_label = len(fields) == 3 and bool(fields[2])
        if len(out) == 1:
            if has_label:
                raise InvalidInput("%s:%d: the first point takes no label (a label names the "
                                   "segment ending at its row)" % (path, n))
        elif has_label and len(out) > 2 and not labels:
            raise InvalidInput("%s:%d: label given, but earlier rows have none" % (path, n))
        elif labels and not has_label:
            raise InvalidInput("%s:%d: missing label (earlier rows have one)" % (path, n))
        if has_label:
            labels.append(fields[2])
    return out, labels


# --------------------------------------------------------------- streaming


def collect(stream):
    """Reads a Synthesize/RandomWalk stream: (header, frames, summary, stats).
    Checks that frames arrive in order without gaps."""
    header, summary, frames = None, None, []
    t0 = time.monotonic()
    first_chunk_s = None
    for message in stream:
        kind = message.WhichOneof("kind")
        if kind == "header":
            header = message.header
        elif kind == "chunk":
            chunk = message.chunk
            if chunk.first_frame != len(frames):
                raise RuntimeError(
                    "frame %d arrived, expected %d" % (chunk.first_frame, len(frames)))
            if first_chunk_s is None:
                first_chunk_s = time.monotonic() - t0
            frames.extend(chunk.frames)
        elif kind == "summary":
            summary = message.summary
    if header is None or summary is None:
        raise RuntimeError("the stream ended without a header or summary")
    return header, frames, summary, {"first_chunk_s": first_chunk_s,
                                     "total_s": time.monotonic() - t0}


# ------------------------------------------------------------------- BVH


def quat_to_euler_zxy(w, x, y, z):
    """Angles (z, x, y) in degrees with R = Rz(z) * Rx(x) * Ry(y)."""
    r01 = 2 * (x * y - w * z)
    r11 = 1 - 2 * (x * x + z * z)
    r20 = 2 * (x * z - w * y)
    r21 = 2 * (y * z + w * x)
    r22 = 1 - 2 * (x * x + y * y)
    sx = max(-1.0, min(1.0, r21))
    ax = math.asin(sx)
    if abs(sx) < 0.9999999:
        az = math.atan2(-r01, r11)
        ay = math.atan2(-r20, r22)
    else:  # Gimbal lock: put the whole yaw into z.
        r00 = 1 - 2 * (y * y + z * z)
        r10 = 2 * (x * y + w * z)
        az = math.atan2(r10, r00)
        ay = 0.0
    return tuple(math.degrees(a) for a in (az, ax, ay))


def write_bvh(path, skeleton, frames, frame_rate_hz):
    joints = list(skeleton.joints)
    children = [[] for _ in joints]
    for j, joint in enumerate(joints):
        if joint.parent >= 0:
            children[joint.parent].append(j)
    cm = 100.0  # BVH in centimetres.
    lines = ["HIERARCHY"]
    channel_joints = []

    def offset(j):
        o = joints[j].offset_m
        return "OFFSET %.6f %.6f %.6f" % (o.x * cm, o.y * cm, o.z * cm)

    def emit(j, depth):
        pad = "  " * depth
        if joints[j].end_site and j > 0:
            lines.extend([pad + "End Site", pad + "{", pad + "  " + offset(j), pad + "}"])
            return
        lines.append(pad + ("ROOT " if j == 0 else "JOINT ") + joints[j].name)
        lines.append(pad + "{")
        lines.append(pad + "  " + offset(j))
        if j == 0:
            lines.append(pad + "  CHANNELS 6 Xposition Yposition Zposition "
                         "Zrotation Xrotation Yrotation")
        else:
            lines.append(pad + "  CHANNELS 3 Zrotation Xrotation Yrotation")
        channel_joints.append(j)
        for c in children[j]:
            emit(c, depth + 1)
        if not children[j]:  # Readers expect an End Site under a leaf joint.
            lines.extend([pad + "  End Site", pad + "  {", pad + "    OFFSET 0 0 0",
                          pad + "  }"])
        lines.append(pad + "}")

    emit(0, 0)
    lines.append("MOTION")
    lines.append("Frames: %d" % len(frames))
    lines.append("Frame Time: %.8f" % (1.0 / frame_rate_hz))
    for frame in frames:
        values = []
        q = frame.local_rotations_wxyz
        for j in channel_joints:
            if j == 0:
                values.extend(v * cm for v in frame.root_position_m)
            values.extend(quat_to_euler_zxy(q[4 * j], q[4 * j + 1], q[4 * j + 2], q[4 * j + 3]))
        lines.append(" ".join("%.6f" % v for v in values))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_json(path, header, frames, summary):
    doc = {
        "graph": header.graph,
        "frame_rate_hz": header.frame_rate_hz,
        "joints": [j.name for j in header.skeleton.joints],
        "root_positions_m": [list(f.root_position_m) for f in frames],
        "local_rotations_wxyz": [list(f.local_rotations_wxyz) for f in frames],
        "frames": summary.frames if summary is not None else len(frames),
    }
    with open(path, "w") as f:
        json.dump(doc, f)


def check_out(args):
    """--out names a .bvh or .json file in a folder that exists: said before any
    synthesis, not after it (an "out.txt" was written as BVH)."""
    out = getattr(args, "out", "")
    if not out:
        return
    if not out.lower().endswith((".bvh", ".json")):
        raise InvalidInput("--out %s: expected a .bvh or .json file name" % out)
    folder = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(folder):
        raise InvalidInput("--out %s: no such folder %s" % (out, folder))


def save(args, header, frames, summary):
    if not args.out:
        return
    if args.out.lower().endswith(".json"):
        write_json(args.out, header, frames, summary)
    else:
        write_bvh(args.out, header.skeleton, frames, header.frame_rate_hz)


# ------------------------------------------------------------------- verbs


def cmd_list(args, stub):
    response = stub.ListGraphs(pb.ListGraphsRequest(), metadata=metadata(args),
                               timeout=args.timeout)
    for g in response.graphs:
        labels = [l for l in g.labels if l]
        print("%s: skeleton %s, %.0f Hz, %d clips, %d frames, %d nodes, %d edges, "
              "%d transitions, %.1f%% kept, window %.3f s, motion kinds: %s"
              % (g.name, g.skeleton_name, g.frame_rate_hz, g.clips, g.database_frames,
                 g.nodes, g.edges, g.transitions, 100 * g.frames_kept_fraction, g.window_s,
                 ", ".join(labels) if labels else "none (unlabelled)"))
        if g.kind_reach:
            # What a path may ask for in turn (path labels "walk" then "run").
            print("  a walk leads from: %s%s"
                  % (", ".join("%s to %s %s" % (k.__getattribute__("from"), k.to,
                                                 "yes" if k.reachable else "NO")
                               for k in g.kind_reach),
                     "; %d bridges between kinds" % g.bridges if g.bridges else ""))
    for f in response.failed_graphs:
        print("%s: FAILED to load (%s): %s" % (f.name, f.origin, f.error))


def cmd_skeleton(args, stub):
    response = stub.GetSkeleton(pb.GetSkeletonRequest(graph=first_graph(args, stub)),
                                metadata=metadata(args), timeout=args.timeout)
    for j, joint in enumerate(response.skeleton.joints):
        o = joint.offset_m
        print("%2d %-14s parent %2d offset (%.4f, %.4f, %.4f) m%s"
              % (j, joint.name, joint.parent, o.x, o.y, o.z,
                 " end site" if joint.end_site else ""))


# Outcomes that mean "the walk followed the path to its end" (motiongraph.v1.Outcome).
FOLLOWED = ("OUTCOME_REACHED_END", "OUTCOME_GUARD", "OUTCOME_COMPLETED")
# Exit codes as `motiongraph synth`: 0 followed, 3 cannot follow, 4 motion cap,
# 5 overshoot, 6 cancelled (1: an RPC or other error).
EXIT_CODES = {"OUTCOME_CANNOT_FOLLOW": 3, "OUTCOME_MOTION_CAP": 4,
              "OUTCOME_OVERSHOOT": 5, "OUTCOME_CANCELLED": 6}


def outcome_name(summary):
    return pb.Outcome.Name(summary.outcome)


def report(header, frames, summary, timing):
    """Prints what arrived and how it ended; returns the exit code."""
    m = summary.metrics
    print("%s: %d frames (%.2f s at %.0f Hz), first chunk after %.1f ms, all in %.1f ms"
          % (header.graph, len(frames), m.duration_s, header.frame_rate_hz,
             1000 * (timing["first_chunk_s"] or 0), 1000 * timing["total_s"]))
    if header.path_length_m > 0:
        print("  RMS deviation %.4f m, max %.3f m, cross-track RMS %.4f m, max %.3f m, "
              "the path traced in order %.3f m from the walk (tolerance %.2f m), "
              "search CPU %.1f ms"
              % (m.rms_deviation_m, m.max_deviation_m, m.rms_cross_track_m,
                 m.max_cross_track_m, m.max_path_miss_m, m.follow_tolerance_m,
                 1000 * m.search_cpu_s))
    print("  footslide per transition frame %.4f m, %d transitions"
          % (m.avg_footslide_per_transition_frame_m, m.transitions_used))
    print("  feet: planted drift %.3f cm per contact frame (%.4f m/s), skate ratio %.3f; "
          "cleanup %s" % (100 * m.mean_slide_per_contact_m, m.planted_drift_m_s,
                          m.skate_ratio, "on" if m.cleanup else "off"))
    if m.cleanup:
        print("  cleanup: IK error %.2f mm, root moved on %d frames (max %.1f cm), "
              "%d leg-frames slowed to the source's speed (foot lag up to %.1f cm), "
              "%.3f ms CPU per second of motion, %.3f s behind"
              % (1000 * m.ik_max_error_m, m.root_adjusted_frames,
                 100 * m.max_root_shift_m, m.speed_limited_leg_frames,
                 100 * m.max_speed_limited_lag_m, m.cleanup_cpu_ms_per_motion_s,
                 m.cleanup_delay_s))
    print("  transitions %s: largest velocity jump %.2f rad/s (source p99 %.2f)"
          % (pb.TransitionBlend.Name(m.transition_blend)[len("TRANSITION_BLEND_"):].lower(),
             m.max_transition_jump_rad_s, m.source_jump_p99_rad_s))
    if m.max_rotation_speed_over_source_max > 0:
        print("  fastest joint %.2fx its fastest in the source (above 1: a pop); "
              "rotation speed up to %.2fx the source p99"
              % (m.max_rotation_speed_over_source_max, m.max_rotation_speed_ratio))
    if m.label_mismatch_frames > 0:
        print("  labels: %d of %d frames played another kind of motion than the path asks "
              "for there (a switch takes some frames; many more mean no walk leads from "
              "one kind to the other)"
              % (m.label_mismatch_frames, len(frames)))
    name = outcome_name(summary)
    line = "  outcome: %s" % name[len("OUTCOME_"):].lower()
    if name not in FOLLOWED:
        line += " (the walk did NOT follow the path; it ended %.2f m from its end)" \
            % summary.end_distance_m
    print(line)
    return 0 if name in FOLLOWED else EXIT_CODES.get(name, 1)


def first_graph(args, stub):
    """The graph to use: --graph, else the first the server lists."""
    if args.graph:
        return args.graph
    graphs = stub.ListGraphs(pb.ListGraphsRequest(), metadata=metadata(args),
                             timeout=args.timeout).graphs
    if not graphs:
        raise RuntimeError("the server holds no graphs")
    return graphs[0].name


def motion_options(args):
    """The request's cleanup and transition_blend fields from --no-cleanup and
    --transition-blend."""
    blend = {"linear": pb.TRANSITION_BLEND_LINEAR,
             "inertialized": pb.TRANSITION_BLEND_INERTIALIZED}[args.transition_blend]
    return {"cleanup": not args.no_cleanup, "transition_blend": blend}


def follow(args, stub, points, path_labels=()):
    """Synthesize along `points` (with a label per segment, or none); saves and
    reports like every path verb."""
    request = pb.SynthesizeRequest(graph=first_graph(args, stub), client_tag="python-example",
                                   **motion_options(args))
    for x, z in points:
        request.path.add(x_m=x, z_m=z)
    request.path_labels.extend(path_labels)
    request.search.labels.extend(l for l in args.labels.split(",") if l)
    stream = stub.Synthesize(request, metadata=metadata(args), timeout=args.timeout)
    header, frames, summary, timing = collect(stream)
    if summary.frames != len(frames):
        raise RuntimeError("summary says %d frames, got %d" % (summary.frames, len(frames)))
    save(args, header, frames, summary)
    return report(header, frames, summary, timing)


# The largest circle asked for (metres): 6.3 km round, beyond any server's
# path length limit; larger radii would only build a huge list of points.
MAX_CIRCLE_RADIUS_M = 1000.0


def cmd_circle(args, stub):
    if not (math.isfinite(args.radius) and 0 < args.radius <= MAX_CIRCLE_RADIUS_M):
        raise InvalidInput("--radius %r: expected metres in (0, %g]"
                           % (args.radius, MAX_CIRCLE_RADIUS_M))
    return follow(args, stub, circle_path(args.radius))


def cmd_path(args, stub):
    points, labels = read_path_file(args.file)
    return follow(args, stub, points, labels)


def cmd_random(args, stub):
    request = pb.RandomWalkRequest(graph=first_graph(args, stub), seconds=args.seconds,
                                   seed=args.seed, client_tag="python-example",
                                   **motion_options(args))
    stream = stub.RandomWalk(request, metadata=metadata(args), timeout=args.timeout)
    header, frames, summary, timing = collect(stream)
    save(args, header, frames, summary)
    return report(header, frames, summary, timing)


# -------------------------------------------------------------------- steer


def load_timeline(path):
    """A steering timeline: JSON {"graph": NAME (optional), "duration_s": S,
    "options": {SteerOptions fields, e.g. "lead_s": 0.1}, "inputs": [...]}; each
    input has "t" (seconds since the first frame arrived) and either
    "velocity": [x, z] (m/s, world floor frame) or "heading_deg" (from +Z towards
    +X) with "speed" (m/s), or "stop": true; optional "facing_deg" and "label".
    """
    with open(path, encoding="utf-8-sig") as f:  # A byte-order mark is skipped.
        text = f.read()
    try:
        doc = json.loads(text)
    except ValueError as e:
        raise InvalidInput("%s: not JSON: %s" % (path, e))
    if not isinstance(doc, dict):
        raise InvalidInput('%s: expected {"inputs": [...], ...}, got %s'
                           % (path, type(doc).__name__))
    unknown = sorted(set(doc) - {"graph", "duration_s", "options", "inputs"})
    if unknown:
        raise InvalidInput('%s: unknown key "%s", expected "graph", "duration_s", "options" '
                           'or "inputs"' % (path, unknown[0]))
    if not isinstance(doc.get("inputs", []), list) or \
            not isinstance(doc.get("options", {}), dict):
        raise InvalidInput('%s: "inputs" must be a list and "options" an object' % path)

    def number(i, key, value, low=None):
        """inputs[i].key as a finite float (at least `low`), else InvalidInput."""
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError):
            v = float("nan")
        if isinstance(value, bool) or not math.isfinite(v) or (low is not None and v < low):
            raise InvalidInput("%s: inputs[%d].%s %r: expected a finite number%s"
                               % (path, i, key, value, "" if low is None else " >= %g" % low))
        return v
    inputs = []
    keys = ("t", "velocity", "heading_deg", "speed", "stop", "facing_deg", "label")
    for i, item in enumerate(doc.get("inputs", [])):
        if not isinstance(item, dict):
            raise InvalidInput("%s: inputs[%d]: expected an object, got %r" % (path, i, item))
        unknown = sorted(set(item) - set(keys))
        if unknown:
            # A misspelt "speed" would walk at the default speed unnoticed.
            raise InvalidInput('%s: inputs[%d]: unknown key "%s", expected one of %s'
                               % (path, i, unknown[0], ", ".join(keys)))
        if "stop" in item and not isinstance(item["stop"], bool):
            raise InvalidInput("%s: inputs[%d].stop %r: expected true or false"
                               % (path, i, item["stop"]))
        if "t" not in item:
            raise InvalidInput("%s: inputs[%d] has no \"t\"" % (path, i))
        if not isinstance(item.get("label", ""), str):
            raise InvalidInput("%s: inputs[%d].label %r: expected a motion kind, e.g. \"walk\""
                               % (path, i, item["label"]))
        inp = pb.SteerInput(sequence=i + 1, label=item.get("label", ""))
        if item.get("stop"):
            vx, vz = 0.0, 0.0
        elif "velocity" in item:
            v = item["velocity"]
            if not (isinstance(v, list) and len(v) == 2):
                raise InvalidInput("%s: inputs[%d].velocity: expected [x, z] m/s, got %r"
                                   % (path, i, v))
            vx, vz = number(i, "velocity[0]", v[0]), number(i, "velocity[1]", v[1])
        elif "heading_deg" in item:
            a = math.radians(number(i, "heading_deg", item["heading_deg"]))
            # A negative speed would walk the other way: give the heading.
            speed = number(i, "speed", item["speed"], 0.0) if "speed" in item else 1.3
            vx, vz = speed * math.sin(a), speed * math.cos(a)
        else:
            raise InvalidInput("%s: inputs[%d] needs velocity, heading_deg or stop"
                               % (path, i))
        inp.velocity_m_s.x, inp.velocity_m_s.z = vx, vz
        if "facing_deg" in item:
            a = math.radians(number(i, "facing_deg", item["facing_deg"]))
            inp.facing.x, inp.facing.z = math.sin(a), math.cos(a)
        inputs.append((number(i, "t", item["t"], 0.0), inp))
    inputs.sort(key=lambda ti: ti[0])
    last = inputs[-1][0] if inputs else 0.0
    duration_s = doc.get("duration_s", last + 3.0)
    if not (isinstance(duration_s, (int, float)) and not isinstance(duration_s, bool)
            and math.isfinite(duration_s) and duration_s > 0):
        raise InvalidInput("%s: duration_s %r: expected seconds > 0" % (path, duration_s))
    if inputs and inputs[-1][0] > duration_s:
        late = [t for t, _ in inputs if t > duration_s]
        raise InvalidInput("%s: %d input(s) after duration_s %g s (the first at t = %g s): "
                           "they would never be sent" % (path, len(late), duration_s, late[0]))
    return doc, inputs, float(duration_s)


def steer_options(doc, path=""):
    o = pb.SteerOptions()
    for key, value in doc.get("options", {}).items():
        try:
            if key == "planner":
                o.planner = pb.SteerOptions.Planner.Value(value)
            elif key == "labels":
                o.labels.extend(value)
            elif key == "start_position":
                o.start_position.x_m, o.start_position.z_m = value
            elif key in pb.SteerOptions.DESCRIPTOR.fields_by_name:
                setattr(o, key, value)
            else:
                raise InvalidInput('%s: options: unknown key "%s", expected one of %s'
                                   % (path, key, ", ".join(sorted(
                                       pb.SteerOptions.DESCRIPTOR.fields_by_name))))
        except (TypeError, ValueError, AttributeError) as e:
            raise InvalidInput("%s: options.%s %r: %s" % (path, key, value, e))
    return o


def _direction(inp):
    return math.atan2(inp.velocity_m_s.x, inp.velocity_m_s.z)


def _wrap(a):
    return math.remainder(a, 2 * math.pi)


def steer_responses(fps, headings, positions, chunks, inputs):
    """Responses in motion time, measured from the motion time each input was
    received at (SteerStatus): the heading turned 10 degrees towards a direction
    change of 45 degrees or more; the root speed (centred over 0.25 s) covered
    90% of a speed change of 0.3 m/s or more."""
    n = len(headings)
    received, first_frame = {}, {}
    for first, status in chunks:
        if status.input_sequence not in received:
            received[status.input_sequence] = status.input_received_motion_s
            first_frame[status.input_sequence] = first
    h = max(1, int(round(0.125 * fps)))
    speed = []
    for f in range(n):
        a, b = max(0, f - h), min(n - 1, f + h)
        dx = positions[b][0] - positions[a][0]
        dz = positions[b][1] - positions[a][1]
        speed.append(math.hypot(dx, dz) * fps / (b - a) if b > a else 0.0)
    out = []
    for i, (t, inp) in enumerate(inputs):
        seq = inp.sequence
        if seq not in received:
            continue
        r = received[seq]
        f0 = min(max(0, int(round(r * fps))), n - 1)
        end = n
        if i + 1 < len(inputs) and inputs[i + 1][1].sequence in first_frame:
            end = first_frame[inputs[i + 1][1].sequence]
        entry = {"t": t, "sequence": seq, "received_motion_s": r}
        before = inputs[i - 1][1] if i > 0 else None
        if before is not None and math.hypot(inp.velocity_m_s.x, inp.velocity_m_s.z) > 0.2 \
                and math.hypot(before.velocity_m_s.x, before.velocity_m_s.z) > 0.2:
            change = _wrap(_direction(inp) - _direction(before))
            if abs(change) >= math.radians(45):
                entry["direction_change_deg"] = math.degrees(change)
                entry["turn_10deg_s"] = None
                for f in range(max(f0 + 1, first_frame[seq]), end):
                    turned = headings[f] - headings[f0]
                    if abs(change) > math.radians(170):
                        turned = abs(turned)
                    elif change < 0:
                        turned = -turned
                    if turned >= math.radians(10):
                        entry["turn_10deg_s"] = f / fps - r
                        break
        v_before = math.hypot(before.velocity_m_s.x, before.velocity_m_s.z) if before else 0.0
        v_now = math.hypot(inp.velocity_m_s.x, inp.velocity_m_s.z)
        a, b = int((r + 1.0) * fps), min(end, int((r + 2.0) * fps))
        if abs(v_now - v_before) >= 0.3 and b > a:
            settled = sum(speed[a:b]) / (b - a)
            change = settled - speed[f0]
            entry["requested_speed_m_s"] = v_now
            entry["settled_speed_m_s"] = settled
            # The time below is to 90% of where the speed settled; it answers
            # the input only if that is near what was asked (a stop on a graph
            # without standing motion settles at its slowest walk).
            entry["reached_requested"] = abs(settled - v_now) <= max(0.25, 0.2 * v_now)
            entry["speed_90pct_s"] = None
            for f in range(f0, b):
                if (speed[f] - speed[f0]) * (1 if change >= 0 else -1) >= 0.9 * abs(change):
                    entry["speed_90pct_s"] = f / fps - r
                    break
        out.append(entry)
    return out


def _percentile(values, p):
    if not values:
        return None
    values = sorted(values)
    rank = max(1, int(math.ceil(p / 100.0 * len(values))))
    return values[rank - 1]


def cmd_steer(args, stub):
    doc, inputs, duration_s = load_timeline(args.timeline)
    import threading

    start = pb.SteerStart(graph=args.graph or doc.get("graph") or first_graph(args, stub),
                          options=steer_options(doc, args.timeline),
                          client_tag="python-example")
    if inputs and inputs[0][0] <= 0.0:
        start.input.CopyFrom(inputs[0][1])
        inputs_to_send = inputs[1:]
    else:
        inputs_to_send = inputs
    first_frame, summary_seen, finished = (threading.Event(), threading.Event(),
                                           threading.Event())
    # Set with either of the two above, so waits end at once on them.
    wake = threading.Event()
    clock = {}
    # The server ends a session it hears nothing from for --steer-idle-timeout-s
    # (30 s by default) and takes at most 60 messages per second: between
    # inputs the newest is sent again every KEEPALIVE_S (a repeat is no change
    # to the server), and inputs closer than MIN_GAP_S are merged into the
    # newest of them.
    KEEPALIVE_S, MIN_GAP_S = 1.0, 0.02

    def requests():
        yield pb.SteerRequest(start=start)
        while not first_frame.wait(0.1):
            if finished.is_set():
                return
        newest = start.input if start.HasField("input") else pb.SteerInput()
        sent = [time.monotonic()]

        def wait_until(t):
            """Yields keep-alive repeats until motion time t; True if the call ended."""
            while True:
                if summary_seen.is_set():
                    return True  # The server ended it: close, send no more.
                now = time.monotonic()
                due = clock["t0"] + t
                if now >= due:
                    return False
                wake.wait(min(due - now, sent[0] + KEEPALIVE_S - now))
                if finished.is_set() or summary_seen.is_set():
                    return True
                if time.monotonic() >= sent[0] + KEEPALIVE_S:
                    sent[0] = time.monotonic()
                    yield pb.SteerRequest(input=newest)

        i = 0
        while i < len(inputs_to_send):
            t = max(inputs_to_send[i][0], sent[0] + MIN_GAP_S - clock["t0"])
            if (yield from wait_until(t)):
                return
            # The newest input due by now; those before it are merged away.
            elapsed = time.monotonic() - clock["t0"]
            while i + 1 < len(inputs_to_send) and inputs_to_send[i + 1][0] <= elapsed:
                i += 1
            newest = inputs_to_send[i][1]
            sent[0] = time.monotonic()
            yield pb.SteerRequest(input=newest)
            i += 1
        if (yield from wait_until(duration_s)):
            return
        yield pb.SteerRequest(end=pb.SteerEnd())
        # Close our side once the summary is in, as the protocol asks.
        wake.wait()

    header, summary, frames, chunks, late = None, None, [], [], 0
    error = None
    try:
        for message in stub.Steer(requests(), metadata=metadata(args),
                                  timeout=duration_s + args.timeout):
            kind = message.WhichOneof("kind")
            if kind == "header":
                header = message.header
            elif kind == "chunk":
                chunk = message.chunk
                if chunk.first_frame != len(frames):
                    raise RuntimeError("frame %d arrived, expected %d"
                                       % (chunk.first_frame, len(frames)))
                now = time.monotonic()
                if not frames:
                    clock["t0"] = now
                    first_frame.set()
                # A frame arriving after its display time would stall playback.
                late += sum(1 for i in range(len(chunk.frames))
                            if now - clock["t0"] > (chunk.first_frame + i) / header.frame_rate_hz + 0.05)
                chunks.append((chunk.first_frame, chunk.steer))
                frames.extend(chunk.frames)
            elif kind == "summary":
                summary = message.summary
                summary_seen.set()
                wake.set()
    except grpc.RpcError as e:
        # After its summary the session is complete (a draining server ends it
        # and then closes the call); before it, keep what arrived.
        if summary is None:
            error = e
    finally:
        finished.set()
        wake.set()
    if error is not None:
        if header is not None and frames:
            save(args, header, frames, None)
            if args.out:
                print("motiongraph_client: the session ended early; wrote the %d frames "
                      "that arrived to %s" % (len(frames), args.out), file=sys.stderr)
        raise error
    if header is None or summary is None:
        raise RuntimeError("the stream ended without a header or summary")
    fps = header.frame_rate_hz
    headings, positions = [], []
    for fr in frames:
        q = fr.local_rotations_wxyz
        yaw = 2.0 * math.atan2(q[2], q[0])
        headings.append(yaw if not headings else headings[-1] + _wrap(yaw - headings[-1]))
        positions.append((fr.root_position_m[0], fr.root_position_m[2]))
    responses = steer_responses(fps, headings, positions, chunks, inputs)
    turns = [e["turn_10deg_s"] for e in responses if e.get("turn_10deg_s") is not None]
    speeds = [e["speed_90pct_s"] for e in responses
              if e.get("speed_90pct_s") is not None and e.get("reached_requested")]
    missed = [e for e in responses if "reached_requested" in e and not e["reached_requested"]]
    st = summary.steer
    print("%s: %d frames (%.1f s at %.0f Hz), %d inputs (%d sent with keep-alive repeats), planner %s, "
          "ended: %s"
          % (header.graph, len(frames), len(frames) / fps, fps, len(inputs), st.inputs,
             st.planner,
             pb.SteerSummary.EndReason.Name(st.end_reason)[len("END_REASON_"):].lower()))
    print("  turn 10 deg: %d of %d direction changes, p50 %s s, p95 %s s (motion time)"
          % (len(turns), sum(1 for e in responses if "turn_10deg_s" in e),
             _fmt(_percentile(turns, 50)), _fmt(_percentile(turns, 95))))
    print("  speed 90%%: %d of %d speed changes, p50 %s s, p95 %s s"
          % (len(speeds), sum(1 for e in responses if "speed_90pct_s" in e),
             _fmt(_percentile(speeds, 50)), _fmt(_percentile(speeds, 95))))
    for e in missed:
        print("  speed change at t = %.2f s NOT reached: asked %.2f m/s, settled at %.2f m/s"
              % (e["t"], e["requested_speed_m_s"], e["settled_speed_m_s"]))
    print("  server: %.2f ms CPU per s of motion, %d late frames; here: %d frames "
          "arrived > 50 ms after their display time"
          % (1000 * st.cpu_s_per_motion_s, st.late_frames, late))
    if args.report:
        with open(args.report, "w") as f:
            json.dump({"graph": header.graph, "frames": len(frames), "frame_rate_hz": fps,
                       "end_reason": pb.SteerSummary.EndReason.Name(st.end_reason),
                       "late_frames_client": late, "late_frames_server": st.late_frames,
                       "server_cpu_s_per_motion_s": st.cpu_s_per_motion_s,
                       "turn_10deg_p50_s": _percentile(turns, 50),
                       "turn_10deg_p95_s": _percentile(turns, 95),
                       "speed_90pct_p50_s": _percentile(speeds, 50),
                       "speed_90pct_p95_s": _percentile(speeds, 95),
                       "inputs": responses}, f, indent=1)
    save(args, header, frames, summary)
    if st.end_reason != pb.SteerSummary.END_REASON_CLIENT:
        # The server ended the session before the timeline did: the motion is
        # shorter than asked (a session limit, like synth's motion cap, is 4).
        print("motiongraph_client: the session ended before the timeline's %.1f s: %s "
              "after %.1f s of motion"
              % (duration_s, pb.SteerSummary.EndReason.Name(st.end_reason)[len("END_REASON_"):]
                 .lower(), len(frames) / fps), file=sys.stderr)
        return 4 if st.end_reason == pb.SteerSummary.END_REASON_SESSION_LIMIT else 1
    return 0


def _fmt(v):
    return "-" if v is None else "%.3f" % v


def cmd_stats(args, stub):
    s = stub.GetServerStats(pb.GetServerStatsRequest(), metadata=metadata(args),
                            timeout=args.timeout)
    print("%s: up %.1f s, %d/%d streams, %d workers, RSS %.1f MiB"
          % (s.server_id, s.uptime_s, s.active_streams, s.max_concurrent_streams,
             s.worker_threads, s.resident_memory_bytes / 2**20))
    for c in s.counts:
        print("  %-14s %-18s %d" % (c.method, c.code, c.count))


def cmd_health(args, channel):
    stub = health_pb2_grpc.HealthStub(channel)
    response = stub.Check(health_pb2.HealthCheckRequest(service=args.service),
                          timeout=args.timeout)
    name = health_pb2.HealthCheckResponse.ServingStatus.Name(response.status)
    print(name)
    # A script can test the exit code: 0 only when the service is serving.
    return 0 if name == "SERVING" else 1


def positive_seconds(text):
    v = float(text)
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError("%r: expected seconds > 0" % text)
    return v


def seed_number(text):
    v = int(text)
    if not 0 <= v < 2 ** 64:
        raise argparse.ArgumentTypeError("%r: expected 0 to 2^64 - 1" % text)
    return v


def add_motion_flags(p):
    p.add_argument("--no-cleanup", action="store_true",
                   help="leave foot skating in (no footskate cleanup)")
    p.add_argument("--transition-blend", choices=("linear", "inertialized"),
                   default="linear", help="how transitions are played")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--server", default="127.0.0.1:50051", help="host:port")
    parser.add_argument("--token", default="", help="Bearer token")
    parser.add_argument("--token-file", default="", help="File holding the bearer token")
    parser.add_argument("--tls-ca", default="", help="PEM root certificate: use TLS")
    parser.add_argument("--tls-server-name", default="", help="Override the TLS name")
    parser.add_argument("--timeout", type=positive_seconds, default=60.0,
                        help="Deadline, seconds (> 0); a call past it ends cancelled, exit 6")
    verbs = parser.add_subparsers(dest="verb", required=True)
    verbs.add_parser("list", help="Graphs on the server")
    graph_help = "graph name (default: the first the server lists)"
    p = verbs.add_parser("skeleton", help="Joints of a graph's skeleton")
    p.add_argument("--graph", default="", help=graph_help)
    p = verbs.add_parser("circle", help="Follow a circle; write BVH or JSON. Exit code: 0 the "
                         "walk followed it to the end, 3 cannot follow, 4 motion cap, "
                         "5 overshoot, 6 cancelled, 2 invalid input, 1 another error")
    p.add_argument("--graph", default="", help=graph_help)
    p.add_argument("--radius", type=float, default=1.41, help="metres")
    p.add_argument("--labels", default="", help="motion kinds to use, e.g. walk (see list)")
    p.add_argument("--out", default="", help="OUT.bvh or OUT.json")
    add_motion_flags(p)
    p = verbs.add_parser("path", help="Follow your own path from a file (JSON or CSV, as "
                         "motiongraph synth --path reads); write BVH or JSON. Exit codes as "
                         "for circle")
    p.add_argument("file", help='path.json ({"points": [[x, z], ...], optional "labels": '
                   '[one per segment]}) or path.csv (x,z or x,z,label lines); labels are sent '
                   'as path_labels')
    p.add_argument("--graph", default="", help=graph_help)
    p.add_argument("--labels", default="", help="motion kinds to use, e.g. walk (see list)")
    p.add_argument("--out", default="", help="OUT.bvh or OUT.json")
    add_motion_flags(p)
    p = verbs.add_parser("random", help="Seeded random walk; write BVH or JSON")
    p.add_argument("--graph", default="", help=graph_help)
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--seed", type=seed_number, default=1, help="0 to 2^64 - 1")
    p.add_argument("--out", default="")
    add_motion_flags(p)
    p = verbs.add_parser("steer", help="Drive a character live from a JSON timeline of "
                         "inputs (time -> velocity/label); write BVH or JSON and the "
                         "measured response times")
    p.add_argument("timeline", help='timeline.json: {"duration_s": S, "options": {...}, '
                   '"inputs": [{"t": s, "heading_deg": d, "speed": m/s} | {"t": s, '
                   '"velocity": [x, z]} | {"t": s, "stop": true}, ...]}, optional '
                   '"facing_deg" and "label" per input, "graph" (README "Drive mode and the Steer '
                   'API"). Exit code: 0 the whole timeline was played, 4 the server\'s '
                   'session limit ended it first, 1 the server ended it otherwise '
                   '(draining) or another error, 2 invalid input, 6 past --timeout '
                   '(on top of the timeline\'s duration)')
    p.add_argument("--graph", default="", help=graph_help + "; overrides the timeline's")
    p.add_argument("--out", default="", help="OUT.bvh or OUT.json")
    p.add_argument("--report", default="", help="write the response times as JSON here")
    verbs.add_parser("stats", help="Server counters")
    p = verbs.add_parser("health", help="gRPC health check (no token needed)")
    p.add_argument("--service", default="")
    args = parser.parse_args()

    channel = connect(args)
    try:
        if args.verb == "health":
            return cmd_health(args, channel)
        check_out(args)
        stub = pb_grpc.MotionGraphServiceStub(channel)
        code = {"list": cmd_list, "skeleton": cmd_skeleton, "circle": cmd_circle,
                "path": cmd_path, "random": cmd_random, "steer": cmd_steer,
                "stats": cmd_stats}[args.verb](args, stub)
    except grpc.RpcError as e:
        print("motiongraph_client: %s: %s" % (e.code().name, e.details()), file=sys.stderr)
        # As motiongraph synth: invalid input 2, a call past its deadline or
        # cancelled 6 (the outcome "cancelled"), any other error 1.
        if e.code() == grpc.StatusCode.INVALID_ARGUMENT:
            return 2
        if e.code() in (grpc.StatusCode.DEADLINE_EXCEEDED, grpc.StatusCode.CANCELLED):
            return 6
        return 1
    except InvalidInput as e:
        print("motiongraph_client: %s" % e, file=sys.stderr)
        return 2
    except RuntimeError as e:
        print("motiongraph_client: %s" % e, file=sys.stderr)
        return 1
    except OSError as e:
        print("motiongraph_client: %s" % ("%s: %s" % (e.filename, e.strerror)
                                           if e.filename else e), file=sys.stderr)
        return 1
    finally:
        channel.close()
    return code or 0


if __name__ == "__main__":
    sys.exit(main())
