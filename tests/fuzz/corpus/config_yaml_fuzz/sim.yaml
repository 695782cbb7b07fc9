server:
  listen: 0.0.0.0:50052
simulator:
  worlds_dir: /w
