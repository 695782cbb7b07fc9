# S-AvE on one host: the planner and the simulator over TLS with tokens, the planner's
# sessions on a volume, and a one-shot exploration whose files land in a volume.
#
#   deploy/make-secrets                                   # deploy/secrets/: CA, certificate, tokens
#   docker compose -f deploy/compose.yaml up -d planner sim
#   docker compose -f deploy/compose.yaml run --rm explore   # or: up explore
#   (podman-compose takes the same file; docs/deploy.md)
#
# SAVE_BASE_IMAGE picks the base image of the build (default the official Debian
# bookworm); SAVE_WORLD the world the one-shot explores (default prof_office).
services:
  planner:
    image: save-planner:latest
    build:
      context: ..
      dockerfile: deploy/Containerfile
      target: planner
      args:
        BASE: ${SAVE_BASE_IMAGE:-docker.io/library/debian:bookworm}
    command:
      - --data-dir=/var/lib/save/sessions
      - --tls-cert=/run/secrets/server.pem
      - --tls-key=/run/secrets/server.key
      - --tokens=/run/secrets/tokens.yaml
    secrets: [server.pem, server.key, tokens.yaml]
    volumes:
      - planner-data:/var/lib/save
    read_only: true
    tmpfs: [/tmp]
    cap_drop: [ALL]
    security_opt: [no-new-privileges:true]
    ports:
      - "127.0.0.1:50051:50051"
    stop_grace_period: 10s
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "save", "health", "--planner", "127.0.0.1:50061", "--sim", ""]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 30s

  sim:
    image: save-sim:latest
    build:
      context: ..
      dockerfile: deploy/Containerfile
      target: sim
      args:
        BASE: ${SAVE_BASE_IMAGE:-docker.io/library/debian:bookworm}
    command:
      - --tls-cert=/run/secrets/server.pem
      - --tls-key=/run/secrets/server.key
      - --tokens=/run/secrets/tokens.yaml
    secrets: [server.pem, server.key, tokens.yaml]
    read_only: true
    tmpfs: [/tmp]
    cap_drop: [ALL]
    security_opt: [no-new-privileges:true]
    ports:
      - "127.0.0.1:50052:50052"
    stop_grace_period: 10s
    restart: unless-stopped
    healthcheck:
      test: ["CMD", "save", "health", "--planner", "", "--sim", "127.0.0.1:50062"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 10s

  # One exploration against the two servers; its files (summary.json, timeline.csv,
  # decisions.csv, objects.csv, map.ot) go to the `results` volume under /results/WORLD.
  explore:
    image: save:latest
    build:
      context: ..
      dockerfile: deploy/Containerfile
      target: client
      args:
        BASE: ${SAVE_BASE_IMAGE:-docker.io/library/debian:bookworm}
    depends_on:
      planner:
        condition: service_healthy
      sim:
        condition: service_healthy
    command:
      - explore
      - --world=${SAVE_WORLD:-prof_office}
      - --planner=planner:50051
      - --sim=sim:50052
      - --tls-ca=/run/secrets/ca.pem
      - --token-file=/run/secrets/robot-1.token
      - --session=compose-${SAVE_WORLD:-prof_office}
      - --oracle-cache=/results/oracle
      - --out=/results/${SAVE_WORLD:-prof_office}
    secrets: [ca.pem, robot-1.token]
    volumes:
      - results:/results
    read_only: true
    tmpfs: [/tmp]
    cap_drop: [ALL]
    security_opt: [no-new-privileges:true]
    restart: "no"

secrets:
  ca.pem:
    file: ./secrets/ca.pem
  server.pem:
    file: ./secrets/server.pem
  server.key:
    file: ./secrets/server.key
  tokens.yaml:
    file: ./secrets/tokens.yaml
  robot-1.token:
    file: ./secrets/robot-1.token

volumes:
  planner-data:
  results:
