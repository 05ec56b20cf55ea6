# Everything of motiongraph lives in its own namespace.
---
apiVersion: v1
kind: Namespace
metadata:
  name: motiongraph
  labels:
    app.kubernetes.io/part-of: motiongraph
