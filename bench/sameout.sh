#!/bin/sh
# Are two boomdyn binaries' results the same?  Runs every case of cases/
# (and any further case files given) with both and compares each output
# file byte for byte: history.csv, events.csv, shapes.csv, restart.yaml,
# summary.json (without its wall_time_s line), the VTK frames, and what
# it prints on stderr (without the wall time).  Prints one
# line per case, "same" or the files that differ; exits 1 if any differ.
#
#   bench/sameout.sh OLD_BOOMDYN NEW_BOOMDYN [CASE.yaml ...]
set -u
A=$1; B=$2; shift 2
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
bad=0
for c in cases/*.yaml "$@"; do
  k=$(basename "$c" .yaml)
  "$A" run "$c" -o "$d/a/$k" --force --quiet --allow-plugin >/dev/null 2>"$d/a.err"; ra=$?
  "$B" run "$c" -o "$d/b/$k" --force --quiet --allow-plugin >/dev/null 2>"$d/b.err"; rb=$?
  for x in a b; do
    [ -f "$d/$x/$k/summary.json" ] && sed -i '/"wall_time_s"/d' "$d/$x/$k/summary.json"
    rm -f "$d/$x/$k/.boomdyn" # the folder's mark: the run's date
    sed -i -e 's/in [0-9.]* s wall/in - s wall/' -e "s|$d/$x/||" "$d/$x.err"
  done
  diffs=$(diff -rq "$d/a/$k" "$d/b/$k" 2>&1 | sed "s|$d/[ab]/$k/||g")
  [ $ra -eq $rb ] || diffs="exit $ra against $rb; $diffs"
  cmp -s "$d/a.err" "$d/b.err" || diffs="stderr differs; $diffs"
  if [ -z "$diffs" ]; then echo "$k: same ($(ls "$d/a/$k" | tr '\n' ' '))"; else echo "$k: DIFFERS: $diffs"; bad=1; fi
done
exit $bad
