apiVersion: v1
kind: Namespace
metadata:
  name: save-lab
  labels:
    pod-security.kubernetes.io/enforce: restricted
