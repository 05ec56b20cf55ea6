# Must fail validate_k8s.js (tests/deploy: deploy_k8s_rejects_bad_manifests).
# expect: readinessProbe/grpc must have required property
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
          readinessProbe:
            grpc: {}
