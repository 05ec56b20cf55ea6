# kubectl apply -k deploy/k8s    (graphs baked into the image)
# kubectl apply -k deploy/k8s/graphs-volume    (graphs from a volume instead)
---
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - base
# On a real cluster, point at your registry:
# images:
#   - name: localhost/motiongraph-server
#     newName: registry.example.com/motiongraph/motiongraph-server
#     newTag: "0.1.0"
