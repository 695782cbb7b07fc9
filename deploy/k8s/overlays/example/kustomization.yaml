# An example overlay: the base in namespace `save-lab`, four planner replicas (one per
# group of robots), the images from the lab's registry, and more room per replica.
# Render with `kubectl kustomize deploy/k8s/overlays/example`.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: save-lab
resources:
  - namespace.yaml
  - ../../base
replicas:
  - name: save-planner
    count: 4
images:
  - name: save-planner
    newName: registry.example/save-planner
    newTag: "0.1.0"
  - name: save-sim
    newName: registry.example/save-sim
    newTag: "0.1.0"
patches:
  - target:
      kind: StatefulSet
      name: save-planner
    patch: |-
      - op: replace
        path: /spec/volumeClaimTemplates/0/spec/resources/requests/storage
        value: 20Gi
