# Graph files (NAME.mgraph) on a shared volume, mounted read-only by every replica. Fill it
# once, e.g. with `motiongraph build ... --out walk-run.mgraph` on any machine and `kubectl cp`
# into a pod that mounts the claim read-write; new graphs appear on the next rollout.
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: motiongraph-graphs
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
spec:
  # Many pods on many nodes read it; nobody writes while serving.
  accessModes: ["ReadOnlyMany"]
  resources:
    requests:
      storage: 1Gi
