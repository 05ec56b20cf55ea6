#!/usr/bin/python3
"""Makes podman and buildah usable on this kind of machine (run as root).

The host's open-file/process limits and its cgroup mode break podman's
defaults, so /etc/containers/containers.conf needs

  [containers]
  default_ulimits = ["nofile=16384:16384", "nproc=8192:8192"]
  [engine]
  runtime = "runc"

This script adds exactly those two keys and nothing else, idempotently:

- a missing file is created with both tables;
- a key already set to our value is left alone (a second run changes nothing);
- a key set to a different value is left alone too, with a warning (someone
  chose it on purpose; the build may then fail, and the warning says why);
- a missing key is inserted directly under its table header, or the table is
  appended when it does not exist; comments and other keys are kept;
- the file is parsed before (an unparsable file is never touched) and after
  the edit, written atomically, and the first edit keeps the original as
  containers.conf.motiongraph-orig.

Usage: configure-podman.py [--check] [--file PATH]
  --check  only report; exit 1 if a change would be made
  --file   another path (tests use a temporary file)
Exit codes: 0 done or nothing to do, 1 --check found work, 2 error.
"""

import argparse
import os
import re
import sys
import tempfile
import tomllib

DEFAULT_FILE = "/etc/containers/containers.conf"
WANTED = (
    # (table, key, value, TOML text of the value)
    ("containers", "default_ulimits", ["nofile=16384:16384", "nproc=8192:8192"],
     '["nofile=16384:16384", "nproc=8192:8192"]'),
    ("engine", "runtime", "runc", '"runc"'),
)
MARK = "# added by motiongraph deploy/container/configure-podman.py"


def plan(text, warn=True):
    """Returns [(table, key, toml_value)] still missing; warns on conflicts."""
    data = tomllib.loads(text)
    todo = []
    for table, key, value, toml_value in WANTED:
        section = data.get(table, {})
        if key not in section:
            todo.append((table, key, toml_value))
        elif section[key] != value and warn:
            print("configure-podman: warning: [%s] %s = %r is kept (motiongraph "
                  "expects %s; podman may fail on this host without it)"
                  % (table, key, section[key], toml_value), file=sys.stderr)
    return todo


def apply(text, todo):
    lines = text.splitlines(keepends=True)
    if lines and not lines[-1].endswith("\n"):
        lines[-1] += "\n"
    for table, key, toml_value in todo:
        entry = "%s = %s  %s\n" % (key, toml_value, MARK)
        header = re.compile(r"^\s*\[\s*%s\s*\]\s*(#.*)?$" % re.escape(table))
        at = next((i for i, l in enumerate(lines) if header.match(l)), None)
        if at is None:
            if lines and lines[-1].strip():
                lines.append("\n")
            lines += ["[%s]\n" % table, entry]
        else:
            lines.insert(at + 1, entry)
    return "".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--file", default=DEFAULT_FILE)
    args = parser.parse_args()

    text = ""
    if os.path.exists(args.file):
        with open(args.file, encoding="utf-8") as f:
            text = f.read()
    try:
        todo = plan(text)
    except tomllib.TOMLDecodeError as e:
        print("configure-podman: %s is not valid TOML (%s); not touching it"
              % (args.file, e), file=sys.stderr)
        return 2
    if not todo:
        print("configure-podman: %s already configured" % args.file)
        return 0
    names = ", ".join("[%s] %s" % (t, k) for t, k, _ in todo)
    if args.check:
        print("configure-podman: %s lacks %s" % (args.file, names))
        return 1

    new_text = apply(text, todo)
    if plan(new_text, warn=False):  # Parses the result too.
        print("configure-podman: internal error: edit did not take", file=sys.stderr)
        return 2
    directory = os.path.dirname(os.path.abspath(args.file))
    os.makedirs(directory, exist_ok=True)
    backup = args.file + ".motiongraph-orig"
    if text and not os.path.exists(backup):
        with open(backup, "w", encoding="utf-8") as f:
            f.write(text)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".containers.conf.")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(new_text)
    os.chmod(tmp, 0o644)
    os.replace(tmp, args.file)
    print("configure-podman: added %s to %s" % (names, args.file))
    return 0


if __name__ == "__main__":
    sys.exit(main())
