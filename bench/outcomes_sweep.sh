#!/usr/bin/env bash
# bench/outcomes_sweep.sh NODES CONDITIONS SEED...: the time (wall, cbtreq solve) and the prime
# cubes of R for each seed of `cbtreq_gen random NODES CONDITIONS SEED` under the execution
# semantics, every action may_fail: nominal, robust and possible with max_failures 1, 2,
# unbounded ("err": the problem type of the refusal). Run from the repository root after a build.
set -u
n=$1; c=$2; shift 2
doc=$(mktemp)
trap 'rm -f "$doc"' EXIT
for seed in "$@"; do
  build/bench/cbtreq_gen random $n $c $seed > "$doc"
  line="$n/$c seed $seed:"
  for spec in "nominal -" "robust 1" "robust 2" "robust unbounded" "possible 1" "possible unbounded"; do
    set -- $spec
    mf=""; [ "$2" != "-" ] && mf="--max-failures $2"
    start=$(date +%s.%N)
    out=$(timeout 30 build/cbtreq solve --semantics execution --outcomes $1 $mf --may-fail-all true --timeout-ms 20000 "$doc" 2>/dev/null)
    end=$(date +%s.%N)
    cubes=$(echo "$out" | python3 -c "import json,sys
try:
  d=json.load(sys.stdin); print(len(d['requirements']['dnf']) if 'requirements' in d else d.get('type','?').split(':')[-1])
except Exception as e: print('err')")
    line="$line $1/$2 $(printf '%.2f' $(echo "$end - $start" | bc))s($cubes)"
  done
  echo "$line"
done
