# Two Services over the same pods.
#
# motiongraph-server-headless (clusterIP: None): DNS returns every ready pod's IP, so gRPC
# clients balance per call themselves with
#   target  dns:///motiongraph-server-headless.motiongraph.svc.cluster.local:50051
#   service config {"loadBalancingConfig": [{"round_robin": {}}]}
# This is the recommended way in: kube-proxy balances connections, not calls, and a gRPC
# channel keeps one connection for its whole life.
#
# motiongraph-server (ClusterIP): for clients that cannot do round_robin; each channel then
# sticks to one pod until the server's max connection age closes the connection. It also
# names the metrics port (9464, plain HTTP GET /metrics) for a Prometheus that discovers
# endpoints (kubernetes_sd "endpoints" role, or a prometheus-operator ServiceMonitor with
# `port: metrics`); the pods carry prometheus.io/* annotations for the "pod" role.
---
apiVersion: v1
kind: Service
metadata:
  name: motiongraph-server-headless
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
spec:
  clusterIP: None
  # Only pods whose gRPC health is SERVING (readiness) are in DNS.
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: motiongraph-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
---
apiVersion: v1
kind: Service
metadata:
  name: motiongraph-server
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: motiongraph-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
      appProtocol: http
