# Voluntary disruptions (node drains, cluster upgrades) leave at least one replica serving.
---
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: motiongraph-server
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: motiongraph-server
