# The service itself (graphs baked into the image): deploy/k8s and deploy/k8s/graphs-volume
# both build on this directory (kustomize wants an overlay's base beside it, not around it).
---
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - namespace.yaml
  - configmap.yaml
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
