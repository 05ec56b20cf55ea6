# Must fail validate_k8s.js (tests/deploy: deploy_k8s_rejects_bad_manifests).
# expect: ConfigMap c has no key 'max-streams'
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
          args: [--max-streams=$(N)]
          env:
            - name: N
              valueFrom:
                configMapKeyRef: {name: c, key: max-streams}
---
apiVersion: v1
kind: ConfigMap
metadata:
  name: c
data:
  max-stream: "64"
