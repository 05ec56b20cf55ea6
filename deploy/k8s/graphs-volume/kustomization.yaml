# Graphs from the motiongraph-graphs volume instead of the image: the image can then be built
# with --mocap none. The server serves exactly the files on the volume (--build=none, which
# wins over the base's --build=default-if-data: no built-in default graph, so an empty volume
# fails loudly instead of serving nothing).
---
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../base
  - pvc.yaml
patches:
  - target:
      group: apps
      version: v1
      kind: Deployment
      name: motiongraph-server
    patch: |-
      - op: add
        path: /spec/template/spec/containers/0/args/-
        value: --build=none
      - op: add
        path: /spec/template/spec/volumes/-
        value:
          name: graphs
          persistentVolumeClaim:
            claimName: motiongraph-graphs
            readOnly: true
      - op: add
        path: /spec/template/spec/containers/0/volumeMounts/-
        value:
          name: graphs
          mountPath: /srv/motiongraph/graphs
          readOnly: true
