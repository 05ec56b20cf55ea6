# motiongraph-server replicas. Each pod is stateless: it loads the graph files read-only at
# start (baked into the image at /srv/motiongraph/graphs; see graphs-volume/ for a volume
# instead) and serves any request alone, so pods are interchangeable and scale horizontally.
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: motiongraph-server
  namespace: motiongraph
  labels:
    app.kubernetes.io/name: motiongraph-server
    app.kubernetes.io/part-of: motiongraph
spec:
  # The HorizontalPodAutoscaler (hpa.yaml) owns the count after the first apply.
  replicas: 2
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: motiongraph-server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      # A new pod is SERVING before an old one starts draining.
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: motiongraph-server
        app.kubernetes.io/part-of: motiongraph
      # Prometheus' kubernetes_sd "pod" role conventionally keeps pods with these annotations
      # and scrapes http://POD:9464/metrics (README, "Operating the server").
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9464"
        prometheus.io/path: /metrics
    spec:
      # preStop sleep (5 s) + drain (drain-timeout-s, 20 s) + margin.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      affinity:
        podAntiAffinity:
          # Replicas on different nodes when there are enough nodes.
          preferredDuringSchedulingIgnoredDuringExecution:
            - weight: 100
              podAffinityTerm:
                topologyKey: kubernetes.io/hostname
                labelSelector:
                  matchLabels:
                    app.kubernetes.io/name: motiongraph-server
      containers:
        - name: server
          # Built by deploy/container/build-image.sh. On a real cluster push it to your
          # registry and set the name in kustomization.yaml (images:).
          image: localhost/motiongraph-server:dev
          imagePullPolicy: IfNotPresent
          args:
            - --listen=0.0.0.0:50051
            - --graphs=/srv/motiongraph/graphs
            # walk-run from mocap when the graph files lack it and the mocap is mounted
            # (without mocap it is skipped and logged; a failed build is logged and the other
            # graphs are served).
            - --build=default-if-data
            - --cache-dir=/var/cache/motiongraph
            - --max-streams=$(MG_MAX_STREAMS)
            - --worker-threads=$(MG_WORKER_THREADS)
            - --drain-timeout-s=$(MG_DRAIN_TIMEOUT_S)
            - --max-connection-age-s=$(MG_MAX_CONNECTION_AGE_S)
            # Plain-HTTP Prometheus page on its own port (not the gRPC one).
            - --metrics-listen=0.0.0.0:9464
          env:
            - name: MG_MAX_STREAMS
              valueFrom:
                configMapKeyRef:
                  name: motiongraph-server
                  key: max-streams
            - name: MG_WORKER_THREADS
              valueFrom:
                configMapKeyRef:
                  name: motiongraph-server
                  key: worker-threads
            - name: MG_DRAIN_TIMEOUT_S
              valueFrom:
                configMapKeyRef:
                  name: motiongraph-server
                  key: drain-timeout-s
            - name: MG_MAX_CONNECTION_AGE_S
              valueFrom:
                configMapKeyRef:
                  name: motiongraph-server
                  key: max-connection-age-s
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # Native gRPC probes (grpc.health.v1, Kubernetes >= 1.24): plaintext, no token, which
          # the server allows for health. The server is NOT_SERVING while it loads graphs and
          # while it drains.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            timeoutSeconds: 2
            # Up to 5 minutes to load (or build from mounted mocap) the graphs.
            failureThreshold: 150
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          lifecycle:
            # Stay SERVING while the endpoint removal reaches DNS and proxies; SIGTERM (and the
            # drain) follows.
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          # Measured per replica: 203-222 MiB resident with the baked walk-run graph idle
          # (its 185 MB file is read whole), a build at start from mounted mocap peaks at
          # about 380 MiB; CPU-bound while searching.
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: cache
              mountPath: /var/cache/motiongraph
            - name: tmp
              mountPath: /tmp
      volumes:
        # Graphs built at start from mounted mocap would be cached here (not needed with
        # baked graphs, but the root file system is read-only).
        - name: cache
          emptyDir:
            sizeLimit: 512Mi
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
