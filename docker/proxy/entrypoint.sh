#!/bin/sh
# Fills in the upstream servers and the listen address, checks the configuration, and runs
# nginx in the foreground (SIGTERM: fast shutdown, SIGQUIT: graceful). CBTREQ_UPSTREAM holds
# one address or several (host:port, separated by spaces or commas): a server line each.
set -eu
upstream=${CBTREQ_UPSTREAM:-cbtreq:8081}
listen=${PROXY_LISTEN:-8080}
servers=$(echo "$upstream" | tr ',' ' ' | tr -s ' ' '\n' | sed -n 's|^\(..*\)$|    server \1 max_fails=1 fail_timeout=5s;|p')
[ -n "$servers" ] || { echo "cbtreq-proxy: CBTREQ_UPSTREAM names no address" >&2; exit 1; }
printf '%s\n' "$servers" > /tmp/servers.conf
sed -e "/@SERVERS@/{r /tmp/servers.conf" -e "d}" -e "s|@LISTEN@|$listen|" /etc/cbtreq-proxy/nginx.conf.template > /tmp/nginx.conf
nginx -t -q -c /tmp/nginx.conf
exec nginx -c /tmp/nginx.conf -g 'daemon off;'
