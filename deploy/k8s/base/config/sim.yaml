# save-sim in a pod (docs/configuration.md). The image's entrypoint adds
# --listen=0.0.0.0:50052 and --health-listen=0.0.0.0:50062.
server:
  workers: 2
  stream_idle_timeout_s: 30
  shutdown_grace_s: 5
  tls_cert: /etc/save/tls/tls.crt
  tls_key: /etc/save/tls/tls.key
  tokens: /etc/save/tokens/tokens.yaml
