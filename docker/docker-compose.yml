# docker-compose -f docker/docker-compose.yml up -d   then
# curl --json @examples/paper.json http://127.0.0.1:8080/requirements
# The proxy (nginx, docker/proxy/) is the only published port; cbtreq listens on the internal
# network only. README, "Security model", says what each of them defends against.
# Replicas: up -d --scale cbtreq=N runs N of them behind the proxy, which starts once they are
# healthy and spreads requests over all (it resolves the name "cbtreq" to every replica when it
# starts: after changing N on a running deployment, restart the proxy).
version: "3.8"
services:
  cbtreq:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      network: host
    image: cbtreq:latest
    networks:
      - internal
    environment:
      CBTREQ_HOST: 0.0.0.0
      CBTREQ_PORT: "8081"
      CBTREQ_PORT_FILE: /tmp/cbtreq.port  # the health check's probe reads the port bound here
      CBTREQ_THREADS: "2"
      CBTREQ_QUEUE: "16"
      CBTREQ_MAX_BODY_BYTES: "1048576"
      CBTREQ_MAX_TIMEOUT_MS: "60000"
      CBTREQ_CACHE_BYTES: "0"  # result cache off; e.g. "67108864" keeps 64 MiB of repeated answers
      CBTREQ_LOG_FORMAT: json
      CBTREQ_LOG_LEVEL: info
    healthcheck:
      test: ["CMD", "cbtreq", "probe"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 5s
    restart: unless-stopped
    read_only: true
    tmpfs:
      - /tmp
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    stop_grace_period: 40s
    deploy:
      resources:
        limits:
          cpus: "2.0"
          memory: 1g
  proxy:
    build:
      context: ..
      dockerfile: docker/proxy/Dockerfile
      network: host
    image: cbtreq-proxy:latest
    depends_on:
      cbtreq:
        condition: service_healthy
    ports:
      - "8080:8080"
    networks:
      - internal
      - public
    environment:
      CBTREQ_UPSTREAM: cbtreq:8081
      PROXY_LISTEN: "8080"
    restart: unless-stopped
    read_only: true
    tmpfs:
      - /tmp
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    stop_grace_period: 45s
    deploy:
      resources:
        limits:
          cpus: "1.0"
          memory: 256m
networks:
  internal:
    internal: true
  public: {}
