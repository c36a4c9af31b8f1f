#!/bin/sh
# make demo: validate the main case and evaluate the order-n right-hand side on it.
set -eu
B=${1:-build}
case_file=cases/beam_static.yaml
echo "== boomdyn check $case_file"
"$B/boomdyn" check "$case_file"
N=$("$B/boomdyn" check "$case_file" | awk -F': ' '/^bodies N/{print $2}')
echo "== boomdyn accel $case_file (a bent state, order-n and dense)"
state=$(awk -v n="$N" 'BEGIN{for(i=1;i<=n;i++) printf "0.01 "; for(i=1;i<=n;i++) printf "0 "; print ""}')
echo "$state" | "$B/boomdyn" accel "$case_file" --method ordern > /tmp/boomdyn_demo_o.$$
echo "$state" | "$B/boomdyn" accel "$case_file" --method dense > /tmp/boomdyn_demo_d.$$
paste /tmp/boomdyn_demo_o.$$ /tmp/boomdyn_demo_d.$$ | awk '{printf "u%d'"'"' = %-24s (dense %s)\n", NR, $1, $2}'
rm -f /tmp/boomdyn_demo_o.$$ /tmp/boomdyn_demo_d.$$
