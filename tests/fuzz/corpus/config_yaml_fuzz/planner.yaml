log_level: info
server:
  listen: 127.0.0.1:50051
  workers: 4
  max_queued_calls: 256
  stream_idle_timeout_s: 30
  max_message_mib: 64
  shutdown_grace_s: 5
  compute_threads: 0
  tls_cert: c.pem
  tls_key: k.pem
  tls_client_ca: ca.pem
  tokens: t.yaml
  allow_insecure: false
planner:
  max_sessions: 16
  max_scan_points: 2000000
  max_session_memory_mib: 1024
  max_memory_mib: 8192
  data_dir: /var/lib/save
  fsync: true
  snapshot_every: 200
