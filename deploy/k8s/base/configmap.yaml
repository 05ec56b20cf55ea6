# Server settings that operators tune without editing the Deployment. The Deployment passes
# each key to motiongraph-server as a flag ($(VAR) expansion in args); a change takes effect
# on the next rollout (kubectl -n motiongraph rollout restart deployment/motiongraph-server).
---
apiVersion: v1
kind: ConfigMap
metadata:
  name: motiongraph-server
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
data:
  # Concurrent Synthesize/RandomWalk streams per replica; beyond it RESOURCE_EXHAUSTED.
  max-streams: "64"
  # Search threads (0 = 4 per core of the node, at least 4; set it to match the CPU limit).
  worker-threads: "8"
  # On SIGTERM, running streams get this long; keep it below terminationGracePeriodSeconds.
  drain-timeout-s: "20"
  # Clients of the headless Service (round_robin over pod IPs) only learn about new pods when
  # they re-resolve, which gRPC does when a connection closes. Closing every connection after
  # 5 minutes (GOAWAY, then a grace period for running calls) makes clients spread over pods
  # that the HorizontalPodAutoscaler added.
  max-connection-age-s: "300"
