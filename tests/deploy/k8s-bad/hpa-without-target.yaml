# Must fail validate_k8s.js (tests/deploy: deploy_k8s_rejects_bad_manifests).
# expect: scaleTargetRef Deployment nope is not defined
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: h
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: nope}
  minReplicas: 2
  maxReplicas: 4
