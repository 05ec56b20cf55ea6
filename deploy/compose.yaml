# Two motiongraph-server replicas behind a gRPC-aware nginx (deploy/nginx), for podman-compose
# or docker compose. Build the images first (no registry needed):
#
#   deploy/container/build-image.sh --proxy
#   podman-compose -f deploy/compose.yaml up -d        # or: docker compose -f ... up -d
#
# Clients connect to the proxy, which spreads every call over both replicas:
#   /usr/bin/python3 client/python/motiongraph_client.py --server 127.0.0.1:50051 circle ...
#   build/client/motiongraph-client --server 127.0.0.1:50051
# Each replica is also published on its own port (50061, 50062) for client-side round robin
# without the proxy: gRPC target "ipv4:127.0.0.1:50061,127.0.0.1:50062" with the round_robin
# load-balancing policy.
#
# Environment (all optional): MOTIONGRAPH_IMAGE, MOTIONGRAPH_PROXY_IMAGE (image names),
# MOTIONGRAPH_PORT (proxy port on the host, default 50051), MOTIONGRAPH_PORT_A/_B (default
# 50061/50062), MOTIONGRAPH_BIND (host address, default 127.0.0.1: not reachable from other
# machines; set 0.0.0.0 to expose, and consider --tls-cert/--auth-token-file then).
#
# Graphs: the image's baked ones by default. To use others, add to x-server below either
#   volumes: ["/path/to/graphs:/srv/motiongraph/graphs:ro"]        (NAME.mgraph files)
# or, to build them from mocap at start (a few seconds) and cache them in a named volume,
#   volumes: ["/path/to/mocap:/data/mocap:ro", "graph-cache:/var/cache/motiongraph"]
# together with an empty directory over /srv/motiongraph/graphs if the image has baked ones.
---
x-server: &server
  image: ${MOTIONGRAPH_IMAGE:-localhost/motiongraph-server:dev}
  command:
    - --listen=0.0.0.0:50051
    - --graphs=/srv/motiongraph/graphs
    # walk-run from /data/mocap when it is not among the graph files and the mocap is mounted
    # (without mocap it is skipped and logged; a failed build is logged and the other graphs
    # are served).
    - --build=default-if-data
    - --cache-dir=/var/cache/motiongraph
    # 8 s: podman-compose 1.0.3 ignores stop_grace_period and kills after podman's 10 s.
    - --drain-timeout-s=8
    # Long-lived client connections to one replica are closed (GOAWAY) after 5 minutes, so
    # clients doing their own round robin re-resolve and spread again.
    - --max-connection-age-s=300
    # Prometheus metrics inside the container (as the image's default command has them).
    - --metrics-listen=0.0.0.0:9464
  restart: unless-stopped
  # SIGTERM starts the drain; the server exits 0 within --drain-timeout-s (above), inside
  # podman-compose's fixed 10 s; docker compose honours stop_grace_period.
  stop_signal: SIGTERM
  stop_grace_period: 30s
  # Health: the image's HEALTHCHECK (mg-health-probe against the gRPC health service).
  # Nothing is written with baked graphs; graphs built at start go to the tmpfs cache.
  read_only: true
  tmpfs:
    - /tmp
    - /var/cache/motiongraph:mode=1777

services:
  server-a:
    <<: *server
    # server_id in GetServerStats is hostname:pid, so replicas are told apart by name.
    hostname: server-a
    ports:
      - "${MOTIONGRAPH_BIND:-127.0.0.1}:${MOTIONGRAPH_PORT_A:-50061}:50051"
  server-b:
    <<: *server
    hostname: server-b
    ports:
      - "${MOTIONGRAPH_BIND:-127.0.0.1}:${MOTIONGRAPH_PORT_B:-50062}:50051"
  proxy:
    image: ${MOTIONGRAPH_PROXY_IMAGE:-localhost/motiongraph-proxy:dev}
    build:
      context: nginx
    hostname: proxy
    # nginx resolves server-a and server-b when it starts.
    depends_on:
      - server-a
      - server-b
    restart: unless-stopped
    stop_signal: SIGQUIT
    stop_grace_period: 30s
    ports:
      - "${MOTIONGRAPH_BIND:-127.0.0.1}:${MOTIONGRAPH_PORT:-50051}:50051"
