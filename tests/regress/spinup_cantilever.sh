#!/bin/sh
# The spin-up cantilever (cases/spinup_cantilever.yaml): the largest tip
# deflection converges as 1/n^2 with the default distributed mass and as 1/n
# with the paper's lumped particles, to the same limit 0.57375 m (README,
# Convergence: Richardson of 160 and 320 links at rtol 1e-10, 0.573751 m).
# `auto` picks bdf2-pgmres for this stiff, undamped, fixed-length beam at 20
# links and more, Adams at 10.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
ref=0.573751
tipmax() { sed -n 's/.*"max_tip_deflection": {"value": \([^,]*\),.*/\1/p' "$1/summary.json"; }
for mm in distributed lumped; do
  for n in 10 20 40; do
    L=$(awk -v n=$n 'BEGIN{printf "%.17g", 10/n}')
    "$BD" run cases/spinup_cantilever.yaml --set beam.links=$n --set beam.segment_length=$L \
      --set beam.mass_model=$mm --set run.solver=bdf2-pgmres --set run.output_interval=0.1 -o "$d/$mm$n" --quiet
  done
  f1=$(tipmax "$d/${mm}10"); f2=$(tipmax "$d/${mm}20"); f3=$(tipmax "$d/${mm}40")
  p=$(awk -v a="$f1" -v b="$f2" -v c="$f3" 'BEGIN{printf "%.3f", log((a-b)/(b-c))/log(2)}')
  e=$(awk -v c="$f3" -v r="$ref" 'BEGIN{printf "%.3e", (c-r)/r}')
  echo "$mm: largest tip deflection $f1, $f2, $f3 m at 10, 20, 40 links; observed order $p; error at 40 links $e"
  eval "p_$mm=$p; e_$mm=$e"
done
awk -v p="$p_distributed" 'BEGIN{exit !(p > 1.8 && p < 2.3)}' || fail "distributed: order $p_distributed, expected 2"
awk -v p="$p_lumped" 'BEGIN{exit !(p > 0.7 && p < 1.3)}' || fail "lumped: order $p_lumped, expected 1"
awk -v e="$e_distributed" 'BEGIN{exit !(e < 3e-4 && e > -3e-4)}' || fail "distributed, 40 links: error $e_distributed"
for n in 10 40; do
  L=$(awk -v n=$n 'BEGIN{printf "%.17g", 10/n}')
  s=$("$BD" check cases/spinup_cantilever.yaml --set beam.links=$n --set beam.segment_length=$L | sed -n 's/.*solver: //p')
  echo "auto at $n links: $s"
  want=bdf2-pgmres; [ $n -eq 10 ] && want=adams
  [ "$s" = "$want" ] || fail "auto at $n links: $s, expected $want"
done
# solvers that cannot handle this beam are refused with a reason (exit 2),
# not run: ESDIRK3(2) fails its error test here, unpreconditioned GMRES fails,
# Adams and BDF 1-5 at rtol 1e-8 (the default) stall at the fastest mode
for s in esdirk3-pgmres bdf-gmres adams bdf-pgmres bdf-dense; do
  set +e
  "$BD" check cases/spinup_cantilever.yaml --set beam.links=80 --set beam.segment_length=0.125 \
    --set run.solver=$s > /dev/null 2> "$d/err"; rc=$?
  set -e
  [ "$rc" -eq 2 ] && grep -q "run.solver: $s" "$d/err" || fail "$s on the stiff cantilever: exit $rc, $(cat "$d/err")"
  echo "refused: $(cat "$d/err" | cut -c1-120)..."
done
# and the ones that do handle it are not refused: bdf-pgmres at rtol 1e-6
"$BD" check cases/spinup_cantilever.yaml --set beam.links=80 --set beam.segment_length=0.125 \
  --set run.solver=bdf-pgmres --set run.rtol=1e-6 > /dev/null || fail "bdf-pgmres at rtol 1e-6 refused"
echo "spinup_cantilever: OK"
