#!/bin/sh
# The WISP retraction's loads with the default model (distributed mass,
# smooth root, undamped; docs/theory.md 5.4, 6.1), while the beam is 50 m or
# longer (the case stopped at t = 561.5 s, length 50.13 m):
# - the largest axial force at L = 2.5 m is within 1% of L = 5 m's, and the
#   largest base force within 0.5% (0.07%: the peak at t = 109 s, l = 144 m;
#   under the birth law, whose link cycle rang the beam's modes, the peak near
#   553 s read 1.85 N against 2.02 N, and the root moment 46.3 against
#   50.6 N m; now 42.1 against 43.6 N m: docs/theory.md 5.4, "The retraction
#   law").  Before the retraction
#   was made the time reverse of a birth (the dying joint's compliance handed
#   to the new root joint, the remaining links keeping their directions), every
#   event kicked the root joints by about eps M, the kicks piled up in the
#   chain's fast modes and the stiffening dying joint amplified them: 1.86 N
#   of axial force and 4.44 N of base force at L = 2.5 m against 1.354 N and
#   1.97 N at L = 5 m (and 5.8, 13.4 N of axial force at 1.25, 0.625 m);
# - every retraction's remap residual is round-off, the energy balance holds,
#   and the tip at 133 m is within 0.5% of the converged 25.63 m.
# README (Convergence, the WISP retraction) has the table at L = 5 ... 0.625 m.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
sed -e 's/^  hold: 50/  t_end: 561.5/' cases/wisp_retraction.yaml > "$d/rx50.yaml"
grep -q '^  t_end: 561.5' "$d/rx50.yaml" || fail "could not stop the case at 561.5 s"
SM="--set beam.mass_model=distributed --set beam.root_segment=smooth --set run.vtk_interval=0"
"$BD" run "$d/rx50.yaml" $SM -o "$d/r5" --quiet
"$BD" run "$d/rx50.yaml" $SM --set beam.segment_length=2.5 -o "$d/r25" --quiet

val() { sed -n "s/.*\"$2\": {\"value\": \([^,]*\),.*/\1/p" "$1/summary.json"; }
a5=$(val "$d/r5" max_axial_force); a25=$(val "$d/r25" max_axial_force)
f5=$(val "$d/r5" max_base_force); f25=$(val "$d/r25" max_base_force)
m5=$(val "$d/r5" max_root_moment); m25=$(val "$d/r25" max_root_moment)
echo "length >= 50 m: largest axial force $a5 N (L = 5 m), $a25 N (L = 2.5 m)"
echo "                largest base force $f5 N, $f25 N; root moment $m5 N m, $m25 N m"
within "$a25" "$a5" 0.01 || fail "axial force: $a25 N at L = 2.5 m against $a5 N at 5 m (over 1%)"
within "$f25" "$f5" 0.005 || fail "base force: $f25 N at L = 2.5 m against $f5 N at 5 m (over 0.5%)"
within "$m25" "$m5" 0.05 || fail "root moment: $m25 N m at L = 2.5 m against $m5 N m at 5 m (over 5%)"

for r in r5 r25; do
  rp=$(sed -n 's/.*"max_remap_residual_pos": \([^,]*\),.*/\1/p' "$d/$r/summary.json")
  rv=$(sed -n 's/.*"max_remap_residual_vel": \([^,]*\),.*/\1/p' "$d/$r/summary.json")
  eb=$(sed -n 's/.*"energy_balance_rel": \([^,]*\),.*/\1/p' "$d/$r/summary.json")
  echo "$r: remap residuals $rp m, $rv m/s; energy balance $eb"
  awk -v a="$rp" -v b="$rv" 'BEGIN{exit !(a < 1e-12 && b < 1e-12)}' || fail "$r: remap residuals $rp m, $rv m/s"
  awk -v e="$eb" 'BEGIN{exit !(e < 1e-9)}' || fail "$r: energy balance $eb"
  # no warning but the one that says how Eq. 21 stops (at speed, by design)
  w=$(grep -o '"warnings": \[.*\]' "$d/$r/summary.json" | sed 's/"warnings": //; s/"deployment: [^"]*"//g; s/[][ ,]//g')
  [ -z "$w" ] || fail "$r: warnings $(grep warnings "$d/$r/summary.json")"
done
y25=$(col_at "$d/r25/history.csv" length 133 tip_y)
echo "tip at 133 m, L = 2.5 m: $y25 m (converged 25.63 m)"
within "$y25" 25.63 0.005 || fail "tip $y25 m not within 0.5% of 25.63 m"
echo "retract_loads: OK"
