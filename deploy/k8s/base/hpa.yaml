# Scales on CPU: a synthesis is CPU-bound search on read-only graphs, and every replica is
# stateless, so more pods mean proportionally more streams. 70 % of the CPU request leaves
# room for bursts while a new pod starts (it is ready within seconds: the graphs are baked).
#
# With a Prometheus adapter (prometheus-adapter exposing the pods' /metrics as the custom
# metrics API), the HPA can also scale on streams per pod; add to `metrics:`
#   - type: Pods
#     pods:
#       metric:
#         name: motiongraph_active_streams
#       target:
#         type: AverageValue
#         averageValue: "32"    # half of --max-streams
# It is left out here because without an adapter that metric does not exist and the HPA
# would stop scaling down.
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
