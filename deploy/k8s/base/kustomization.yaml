# The S-AvE fleet, a kustomize base (docs/deploy.md): planner replicas with a data-dir
# volume each behind a headless Service, a simulator, their configuration, and the
# network policy. The Secrets save-tls and save-tokens are the operator's to create
# (kubectl create secret ..., see docs/deploy.md); nothing secret is in this tree.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: save
    includeSelectors: false
resources:
  - planner.yaml
  - sim.yaml
  - network-policy.yaml
configMapGenerator:
  - name: save-config
    files:
      - config/planner.yaml
      - config/sim.yaml
images:
  - name: save-planner
    newTag: latest
  - name: save-sim
    newTag: latest
