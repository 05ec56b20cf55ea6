# Must fail validate_k8s.js (tests/deploy: deploy_k8s_rejects_bad_manifests).
# expect: must exceed preStop 5 s + --drain-timeout-s 20 s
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
      terminationGracePeriodSeconds: 20
      containers:
        - name: server
          image: localhost/motiongraph-server:dev
          ports:
            - {name: grpc, containerPort: 50051}
          args: [--drain-timeout-s=20]
          lifecycle:
            preStop:
              exec: {command: [/bin/sleep, "5"]}
