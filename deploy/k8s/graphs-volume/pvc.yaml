# Graph files (NAME.mgraph, e.g. from `motiongraph build ... --out walk-run.mgraph` on any
# machine) on a shared volume, mounted read-only by every replica; new graphs appear on the
# next rollout. A ReadOnlyMany claim cannot be mounted read-write, so the volume behind it is
# filled outside this claim: a PersistentVolume your storage pre-populates (an NFS export, a
# disk made from an image), or, where the storage class offers ReadWriteMany, change
# accessModes to it and `kubectl cp` the files into a pod that mounts the claim read-write.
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
