# save-planner in a pod (docs/configuration.md). The image's entrypoint adds
# --listen=0.0.0.0:50051 and --health-listen=0.0.0.0:50061.
server:
  workers: 2                 # the pod's 2 CPUs
  max_queued_calls: 256
  stream_idle_timeout_s: 30
  shutdown_grace_s: 5        # terminationGracePeriodSeconds leaves room for it
  tls_cert: /etc/save/tls/tls.crt
  tls_key: /etc/save/tls/tls.key
  tokens: /etc/save/tokens/tokens.yaml
planner:
  max_sessions: 16
  max_memory_mib: 1536       # the maps of all sessions; the container's limit is 2 GiB
  max_session_memory_mib: 512
  data_dir: /var/lib/save/sessions
  fsync: true
  snapshot_every: 50         # a journal of at most ~50 clouds (~250 MB) per session
