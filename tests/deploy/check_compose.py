#!/usr/bin/python3
"""Static checks that deploy/compose.yaml and deploy/nginx/nginx.conf agree (no containers).

- every upstream `server NAME:PORT` in nginx.conf is a compose service, and every compose
  service running the motiongraph-server image is an upstream (a replica added to one file
  but not the other would silently get no traffic, or break nginx's start);
- replicas listen on 0.0.0.0 inside the container, on the port nginx uses, and have distinct
  hostnames (server_id = hostname:pid tells them apart);
- the drain fits: stop_grace_period exceeds the server's --drain-timeout-s;
- the proxy waits for the replicas (depends_on) and long streams are not cut
  (grpc_read_timeout of at least 10 minutes);
- ports are published on ${MOTIONGRAPH_BIND:-127.0.0.1}, never on all interfaces by default.

  check_compose.py COMPOSE_FILE NGINX_CONF
Exit 0 when all hold; else each problem is printed and the exit status is 1.
"""

import re
import sys

import yaml


def seconds(text):
    match = re.fullmatch(r"(\d+)(ms|s|m|h)?", str(text))
    if not match:
        raise ValueError("not a duration: %r" % text)
    value, unit = int(match.group(1)), match.group(2) or "s"
    return value * {"ms": 0.001, "s": 1, "m": 60, "h": 3600}[unit]


def main(compose_file, nginx_file):
    with open(compose_file, encoding="utf-8") as f:
        compose = yaml.safe_load(f)
    with open(nginx_file, encoding="utf-8") as f:
        nginx = re.sub(r"#.*", "", f.read())
    problems = []
    services = compose.get("services", {})
    upstreams = re.findall(r"^\s*server\s+([\w.-]+):(\d+)", nginx, re.M)
    replicas = {n: s for n, s in services.items() if "motiongraph-server" in str(s.get("image", ""))}

    if len(replicas) < 2:
        problems.append("compose: fewer than two motiongraph-server replicas: %s" % sorted(replicas))
    for name, port in upstreams:
        if name not in services:
            problems.append("nginx upstream %s:%s is not a compose service" % (name, port))
    for name, service in replicas.items():
        if name not in [u[0] for u in upstreams]:
            problems.append("compose replica %s is not an nginx upstream" % name)
        command = [str(c) for c in service.get("command", [])]
        listen = [c.split("=", 1)[1] for c in command if c.startswith("--listen=")]
        ports = [p for n, p in upstreams if n == name]
        if not listen or not listen[0].startswith("0.0.0.0:"):
            problems.append("%s: --listen must be 0.0.0.0:PORT inside the container" % name)
        elif ports and listen[0].split(":")[1] != ports[0]:
            problems.append("%s listens on %s, nginx sends to port %s" % (name, listen[0], ports[0]))
        drain = [float(c.split("=", 1)[1]) for c in command if c.startswith("--drain-timeout-s=")]
        grace = seconds(service.get("stop_grace_period", "10s"))
        if grace <= (drain[0] if drain else 20):
            problems.append("%s: stop_grace_period %s s does not exceed the drain (%s s)"
                            % (name, grace, drain[0] if drain else 20))
        if service.get("stop_signal", "SIGTERM") != "SIGTERM":
            problems.append("%s: stop_signal must be SIGTERM (the server drains on it)" % name)
    hostnames = [s.get("hostname") for s in replicas.values()]
    if None in hostnames or len(set(hostnames)) != len(hostnames):
        problems.append("replicas need distinct hostnames (server_id = hostname:pid): %s" % hostnames)

    proxies = [n for n, s in services.items() if "proxy" in str(s.get("image", ""))]
    if not proxies:
        problems.append("compose: no proxy service")
    for name in proxies:
        needs = services[name].get("depends_on", [])
        for replica in replicas:
            if replica not in needs:
                problems.append("%s does not depend_on %s (nginx resolves it at start)" % (name, replica))
    read = re.search(r"grpc_read_timeout\s+(\w+);", nginx)
    if not read or seconds(read.group(1)) < 600:
        problems.append("nginx: grpc_read_timeout missing or under 10 minutes (long streams)")
    if "grpc_pass" not in nginx or not re.search(r"listen\s+\d+\s+http2", nginx):
        problems.append("nginx: needs `listen PORT http2` and grpc_pass")

    for name, service in services.items():
        for port in service.get("ports", []):
            if not str(port).startswith("${MOTIONGRAPH_BIND:-127.0.0.1}:"):
                problems.append("%s publishes %s: bind it to ${MOTIONGRAPH_BIND:-127.0.0.1}" % (name, port))

    for p in problems:
        print("error: " + p)
    print("%s %s + %s: %d replica(s), %d upstream(s), %d problem(s)"
          % ("FAIL" if problems else "ok  ", compose_file, nginx_file, len(replicas),
             len(upstreams), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[-2].strip())
    sys.exit(main(sys.argv[1], sys.argv[2]))
