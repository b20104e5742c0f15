#!/bin/sh
# Fills in the upstream and listen address, checks the configuration, and runs nginx in the
# foreground (SIGTERM: fast shutdown, SIGQUIT: graceful).
set -eu
upstream=${CBTREQ_UPSTREAM:-cbtreq:8081}
listen=${PROXY_LISTEN:-8080}
sed -e "s|@UPSTREAM@|$upstream|" -e "s|@LISTEN@|$listen|" /etc/cbtreq-proxy/nginx.conf.template > /tmp/nginx.conf
nginx -t -q -c /tmp/nginx.conf
exec nginx -c /tmp/nginx.conf -g 'daemon off;'
