# Who may reach the servers: their APIs only from pods labelled save-client: "true" (the
# robots' bridges, the sweeps, an operator's shell); the plaintext health ports from
# anywhere (the kubelet's probes, which reveal only SERVING or NOT_SERVING). The servers
# themselves open no connections.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: save-servers
spec:
  podSelector:
    matchExpressions:
      - key: app.kubernetes.io/name
        operator: In
        values: ["save-planner", "save-sim"]
  policyTypes: ["Ingress", "Egress"]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              save-client: "true"
      ports:
        - port: 50051
          protocol: TCP
        - port: 50052
          protocol: TCP
    - ports:
        - port: 50061
          protocol: TCP
        - port: 50062
          protocol: TCP
  egress: []
