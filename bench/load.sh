#!/usr/bin/env bash
# Load benchmark on loopback, bounded in time: wrk against POST /requirements (the paper's
# example and a 300-node random tree) and against a plain cpp-httplib JSON echo (the floor of
# the HTTP layer), in one run; then the same two documents against a second server with the
# result cache on (every request after the first is a hit). Prints a Markdown table.
#   bench/load.sh [BUILD_DIR] [SECONDS]      (needs the Debian package wrk)
# With CBTREQ_REFERENCE=/path/to/an/older/cbtreq, the same two documents against that binary
# too, in the same run (the previous commit's figure beside this one's).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
secs=${2:-10}
command -v wrk >/dev/null || { echo "bench/load.sh needs wrk (apt-get install wrk)"; exit 2; }
tmp=$(mktemp -d)
"$build/bench/cbtreq_gen" random 300 16 1 >"$tmp/tree300.json"
"$build/bench/cbtreq_echo" 18090 & echo_pid=$!
"$build/cbtreq" serve --port 18091 --log-level warn --queue 64 & srv_pid=$!
"$build/cbtreq" serve --port 18092 --log-level warn --queue 64 --cache-bytes 67108864 & cached_pid=$!
ref_pid=
if [ -n "${CBTREQ_REFERENCE:-}" ]; then "$CBTREQ_REFERENCE" serve --port 18093 --log-level warn --queue 64 & ref_pid=$!; fi
trap 'kill $echo_pid $srv_pid $cached_pid $ref_pid 2>/dev/null; rm -rf "$tmp"' EXIT
for port in 18091 18092 ${ref_pid:+18093}; do
  for _ in $(seq 1 100); do "$build/cbtreq" probe http://127.0.0.1:$port 2>/dev/null && break; sleep 0.1; done
done
sleep 0.5

run() {  # name url body connections
  local out
  out=$(CBTREQ_BODY=$3 wrk -t2 -c"$4" -d"${secs}s" --latency -s "$root/bench/post.lua" "$2")
  local rps p50 p99 non2xx
  rps=$(echo "$out" | awk '/Requests\/sec/ {print $2}')
  p50=$(echo "$out" | awk '$1=="50%" {print $2}')
  p99=$(echo "$out" | awk '$1=="99%" {print $2}')
  non2xx=$(echo "$out" | awk '/Non-2xx/ {print $5}')
  echo "| $1 | $4 | $rps | $p50 | $p99 | ${non2xx:-0} |"
}
echo "| target | connections | requests/s | p50 | p99 | non-2xx |"
echo "|---|---:|---:|---:|---:|---:|"
run "echo (cpp-httplib floor), paper body" http://127.0.0.1:18090/echo "$root/examples/paper.json" 8
run "echo (cpp-httplib floor), paper body" http://127.0.0.1:18090/echo "$root/examples/paper.json" 16
run "echo (cpp-httplib floor), 300-node body" http://127.0.0.1:18090/echo "$tmp/tree300.json" 16
run "POST /requirements, paper example" http://127.0.0.1:18091/requirements "$root/examples/paper.json" 16
run "POST /requirements, 300-node tree" http://127.0.0.1:18091/requirements "$tmp/tree300.json" 16
run "POST /requirements, paper example, result cache on" http://127.0.0.1:18092/requirements "$root/examples/paper.json" 16
run "POST /requirements, 300-node tree, result cache on" http://127.0.0.1:18092/requirements "$tmp/tree300.json" 16
if [ -n "$ref_pid" ]; then
  run "reference binary: POST /requirements, paper example" http://127.0.0.1:18093/requirements "$root/examples/paper.json" 16
  run "reference binary: POST /requirements, 300-node tree" http://127.0.0.1:18093/requirements "$tmp/tree300.json" 16
fi
