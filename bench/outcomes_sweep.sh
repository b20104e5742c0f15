#!/usr/bin/env bash
# bench/outcomes_sweep.sh NODES CONDITIONS SHARE SEED...: for each seed of `cbtreq_gen random
# NODES CONDITIONS SEED`, under the execution semantics, the solve time (stats.time_ms, ms),
# method and prime cubes of R: nominal, then robust and possible with max_failures 1, 2 and
# unbounded, and each one's time over nominal's. SHARE: the percentage of actions the generator
# makes may_fail (with post_fail), or `all` (--may-fail-all). A refusal shows its problem type.
# Run from the repository root after a build.
set -u
n=$1; c=$2; share=$3; shift 3
doc=$(mktemp)
trap 'rm -f "$doc"' EXIT
for seed in "$@"; do
  if [ "$share" = all ]; then
    build/bench/cbtreq_gen random "$n" "$c" "$seed" > "$doc"; all="--may-fail-all true"
  else
    build/bench/cbtreq_gen random "$n" "$c" "$seed" "$share" > "$doc"; all=""
  fi
  line="$n/$c seed $seed:"; base=""
  for spec in "nominal -" "robust 1" "robust 2" "robust unbounded" "possible 1" "possible 2" "possible unbounded"; do
    set -- $spec
    mf=""; [ "$2" != "-" ] && mf="--max-failures $2"
    out=$(timeout 60 build/cbtreq solve --semantics execution --outcomes "$1" $mf $all --timeout-ms 30000 "$doc" 2>/dev/null)
    cell=$(echo "$out" | BASE="$base" python3 -c "import json,os,sys
try:
  d=json.load(sys.stdin)
except Exception: print('err'); sys.exit()
if 'requirements' not in d: print(d.get('type','?').split(':')[-1]); sys.exit()
t=d['stats']['time_ms']; b=os.environ['BASE']
ratio='' if not b else ' %.1fx' % (t/max(float(b),0.01))
print('%.1f %s %d%s' % (t, d['stats']['method'], len(d['requirements']['dnf']), ratio))")
    [ "$1" = nominal ] && base=$(echo "$cell" | cut -d' ' -f1 | grep -E '^[0-9.]+$')
    line="$line | $1/$2 $cell"
  done
  echo "$line"
done
