# Must fail validate_k8s.js (tests/deploy: deploy_k8s_rejects_bad_manifests).
# expect: CPU utilization needs requests.cpu on server
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: s
spec:
  replicas: 1
  selector:
    matchLabels: {app: s}
  template:
    metadata:
      labels: {app: s}
    spec:

      containers:
        - name: server
          image: localhost/motiongraph-server:dev
          ports:
            - {name: grpc, containerPort: 50051}
---
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: h
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: s}
  minReplicas: 2
  maxReplicas: 4
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
