# Scales on CPU: a synthesis is CPU-bound search on read-only graphs, and every replica is
# stateless, so more pods mean proportionally more streams. 70 % of the CPU request leaves
# room for bursts while a new pod starts (it is ready within seconds: the graphs are baked).
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: motiongraph-server
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: motiongraph-server
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 0
      policies:
        - type: Pods
          value: 2
          periodSeconds: 30
    # Streams last seconds to minutes; scale down slowly so draining pods are rare.
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
