#!/bin/sh
# make demo: run the main case (the paper's WISP extrusion) and print where
# the results are and the headline numbers.
set -eu
B=${1:-build}
case_file=cases/wisp_extrusion.yaml
out=out/wisp_extrusion
echo "== boomdyn run $case_file -o $out"
"$B/boomdyn" run "$case_file" -o "$out"
. tests/regress/lib.sh
y=$(col_at "$out/history.csv" length 130.5 tip_y)
echo
echo "results: $out/history.csv, $out/events.csv, $out/summary.json"
echo "tip deflection when the beam is 130.5 m long: $y m (paper: 16.1 m, lagging the spin)"
awk -F'[:,{} ]+' '/max_tip_deflection/ {printf "largest tip deflection: %.2f m at t = %.1f s (length %.1f m)\n", $4, $6, $8}
  /max_root_moment/ {printf "largest root bending moment: %.2f N m at t = %.1f s\n", $4, $6}
  /max_root_stress/ {printf "largest root bending stress: %.2f MPa\n", $4 / 1e6}
  /max_base_force/ {printf "largest base reaction force: %.3g N at t = %.1f s\n", $4, $6}
  /max_base_moment/ {printf "largest base reaction moment (about O): %.3g N m at t = %.1f s\n", $4, $6}
  /energy_balance_rel/ {printf "energy balance (the solver error in the energy): %.2g\n", $3}
  /wall_time_s/ {printf "wall time: %.2f s\n", $3}' "$out/summary.json"
echo
echo "figures:"
"$B/boomdyn" plot "$out"
