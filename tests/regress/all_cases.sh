#!/bin/sh
# Every file in cases/ runs: each completes (the tether case fails
# by design: it flies off, tests/regress/tether.sh), leaves no temporary file,
# reports no warning (but how its deployment law stops), and its energy balance |E - E0 - W_in + D - J| is at most
# 1e-6 of the run's energy scale at the case's own tolerances.  A case with
# beams: (a tree of booms) has its own summary.json: completed, no warning,
# the same energy bound.
# Except the *_converged cases: they step over the unresolved joint
# modes (BDF2, or Adams at rtol 1e-5), whose energy the integrator dissipates,
# so their balance is off by 1-2% and they carry that warning; they are
# accurate for the tip deflection, checked in converged_cases.sh.  For them
# only the energy-balance warning is allowed and the balance must stay < 5%.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
expect_fail="tether_retrieval"
ls cases/*.yaml | xargs -P 2 -I{} sh -c 'c=$(basename {} .yaml); "$1" run {} -o "$2/$c" --quiet 2> "$2/$c.err"; echo $? > "$2/$c.rc"' sh "$BD" "$d"
bad=0
for f in cases/*.yaml; do
  c=$(basename "$f" .yaml)
  rc=$(cat "$d/$c.rc")
  want=0
  for x in $expect_fail; do [ "$c" = "$x" ] && want=1; done
  j="$d/$c/summary.json"
  bal=$(sed -n 's/.*"energy_balance_rel": \([^,]*\),*/\1/p' "$j" 2>/dev/null)
  wall=$(sed -n 's/.*"wall_time_s": \([^,]*\),*/\1/p' "$j" 2>/dev/null)
  printf '%-32s exit %s (expected %s)  energy balance %-12s wall %s s\n' "$c" "$rc" "$want" "$bal" "$wall"
  [ "$rc" -eq "$want" ] || { echo "  $(cat "$d/$c.err")"; bad=1; }
  ls -a "$d/$c" | grep -q '\.tmp' && { echo "  temporary files left in $c"; bad=1; }
  [ "$want" -eq 1 ] && continue
  if grep -q '^beams:' "$f"; then # a tree of booms: its own summary (status, energy_balance, warnings)
    bal=$(sed -n 's/.*"energy_balance": \([^,]*\),*/\1/p' "$j")
    printf '%-32s tree: energy balance %s\n' "$c" "$bal"
    grep -q '"status": "completed"' "$j" || { echo "  $c did not complete"; bad=1; }
    grep -q '"warnings": \[\]' "$j" || { echo "  $c has warnings: $(grep warnings "$j")"; bad=1; }
    awk -v b="$bal" 'BEGIN{exit !(b != "" && b <= 1e-6)}' || { echo "  $c: energy balance $bal above 1e-6"; bad=1; }
    continue
  fi
  grep -q '"exit": "completed"' "$j" || { echo "  $c did not complete"; bad=1; }
  # the warnings but those that say how a law stops (the paper's Eq. 21 and the
  # constant rate stop at speed, by design: tests/regress/deployment_end.sh)
  w=$(grep -o '"warnings": \[.*\]' "$j" | sed 's/"warnings": //; s/"deployment: [^"]*"//g; s/^\[[ ,]*/[/')
  case $c in
  *_converged)
    [ "$w" = "[]" ] || echo "$w" | grep -q '^\["energy balance off[^"]*"\]$' ||
      { echo "  $c has warnings: $(grep warnings "$j")"; bad=1; }
    awk -v b="$bal" 'BEGIN{exit !(b != "" && b <= 0.05)}' || { echo "  $c: energy balance $bal above 0.05"; bad=1; } ;;
  *)
    [ "$w" = "[]" ] || { echo "  $c has warnings: $(grep warnings "$j")"; bad=1; }
    awk -v b="$bal" 'BEGIN{exit !(b != "" && b <= 1e-6)}' || { echo "  $c: energy balance $bal above 1e-6"; bad=1; } ;;
  esac
  # one tip-deflection definition (the distance from the axis O-b1), beams
  # and chains alike, and no row above the summary's maximum
  mt=$(sed -n 's/.*"max_tip_deflection": {"value": \([^,]*\),.*/\1/p' "$j")
  awk -F, -v mt="$mt" 'NR==1{for(i=1;i<=NF;i++)h[$i]=i; next}
    { y=$(h["tip_y"]); z=$(h["tip_z"]); r=sqrt(y*y+z*z); e=$(h["tip_deflection"])-r; if(e<0)e=-e
      if (e > 1e-9*(1+r)) bad=1; if (r > m) m=r }
    END { exit !(bad==0 && m <= mt*(1+1e-9) + 1e-12) }' "$d/$c/history.csv" \
    || { echo "  $c: tip_deflection is not the distance from the axis, or a row exceeds max_tip_deflection $mt"; bad=1; }
done
[ $bad -eq 0 ] || fail "some shipped case does not run cleanly"
