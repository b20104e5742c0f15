# The reverse proxy in front of cbtreq: nginx from Debian 12, configured by nginx.conf.template
# (what it refuses, and why, is written there). Runs as an unprivileged user on a read-only
# root filesystem; everything it writes goes to /tmp.
FROM debian:12-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends nginx curl \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10002 --no-create-home cbtreq-proxy
COPY docker/proxy/nginx.conf.template /etc/cbtreq-proxy/nginx.conf.template
COPY docker/proxy/entrypoint.sh /usr/local/bin/cbtreq-proxy
USER 10002
ENV CBTREQ_UPSTREAM=cbtreq:8081 PROXY_LISTEN=8080
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["sh", "-c", "curl -fsS -o /dev/null http://127.0.0.1:${PROXY_LISTEN##*:}/readyz"]
ENTRYPOINT ["/usr/local/bin/cbtreq-proxy"]
