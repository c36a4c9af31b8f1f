#!/bin/sh
# scripts/plot.sh draws every figure it should, as valid PNGs, for a short
# planar deploying run (order-n and --method modal) and a short spatial run; the spatial-only figures
# (tip_xyz, tip_path3d) appear only for the spatial one.  A folder without
# history.csv gives exit 2.
set -eu
. tests/regress/lib.sh
command -v gnuplot > /dev/null 2>&1 || fail "gnuplot not installed (scripts/deps.sh installs gnuplot-nox)"
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
# a valid PNG: the 8-byte signature, then the IHDR chunk (length 13)
is_png() {
  [ -s "$1" ] || return 1
  [ "$(od -An -tx1 -N16 "$1" | tr -d ' \n')" = 89504e470d0a1a0a0000000d49484452 ]
}
check_plots() { # DIR "expected names" "absent names"
  sh scripts/plot.sh "$1" > "$d/printed" 2> "$d/notes" || { cat "$d/notes"; fail "plot.sh $1 failed"; }
  for f in $2; do
    is_png "$1/plots/$f" || fail "$1/plots/$f missing, empty or not a PNG"
    grep -qx "$1/plots/$f" "$d/printed" || fail "plot.sh did not print $1/plots/$f"
  done
  for f in $3; do
    [ ! -e "$1/plots/$f" ] || fail "$1/plots/$f should not be drawn for this run"
  done
  n=$(wc -l < "$d/printed"); e=$(echo $2 | wc -w)
  [ "$n" -eq "$e" ] || fail "plot.sh printed $n paths, expected $e"
  echo "$1: $(ls "$1/plots" | tr '\n' ' ')"
}
common="deflection.png shapes.png energy.png moment.png"
spatial="tip_xyz.png tip_path3d.png"
# planar: the WISP extrusion to 40 m (7 extrusions), a probe 20 m from the tip
"$BD" run cases/wisp_extrusion.yaml --set deployment.final_length=40 --set 'run.probes=[20]' -o "$d/planar" --quiet
check_plots "$d/planar" "$common" "$spatial base.png tip_path.png"
# spatial: the Eq. 26 spin-up for 300 s
"$BD" run cases/spinup_spatial.yaml --set run.t_end=300 -o "$d/spatial" --quiet
check_plots "$d/spatial" "$common $spatial" "base.png tip_path.png"
# a --method modal run (no links, no shapes): deflection, energy, moment only
"$BD" run cases/wisp_extrusion.yaml --set deployment.final_length=40 --set 'run.probes=[20]' --method modal -o "$d/modal" --quiet
check_plots "$d/modal" "deflection.png energy.png moment.png" "shapes.png $spatial"
# a free base (base.dynamics: free), spatial and planar: base.png (B's spin
# rate, angular velocity, rotation angle), and a planar run's tip path in B;
# not a tree's figures
"$BD" run cases/smallsat_boom.yaml --set run.t_end=40 -o "$d/fb3" --quiet
check_plots "$d/fb3" "$common $spatial base.png" "tip_path.png tree_spin.png"
"$BD" run cases/smallsat_boom.yaml --set run.t_end=40 --set beam.model=planar -o "$d/fb2" --quiet
check_plots "$d/fb2" "$common base.png tip_path.png" "$spatial tree_spin.png"
for f in fb3/plots/base.png fb2/plots/base.png fb2/plots/tip_path.png; do
  [ "$(wc -c < "$d/$f")" -gt 20000 ] || fail "$f: under 20 kB, no curves drawn?"
done
echo "free base: base.png drawn (spatial and planar), tip_path.png (planar)"
# options: a probe and snapshot times
sh scripts/plot.sh "$d/planar" --probe 20 --snapshots 50,100 > /dev/null 2>&1 || fail "plot.sh --probe 20 --snapshots 50,100 failed"
is_png "$d/planar/plots/shapes.png" || fail "shapes.png with --snapshots is not a PNG"
# no history.csv: exit 2 and a message
mkdir "$d/empty"
set +e; sh scripts/plot.sh "$d/empty" > /dev/null 2> "$d/err"; rc=$?; set -e
[ "$rc" -eq 2 ] || fail "plot.sh on a folder without history.csv: exit $rc, expected 2"
grep -q 'history.csv' "$d/err" || fail "plot.sh without history.csv: no message naming history.csv"
echo "no history.csv: exit 2: $(cat "$d/err")"
# a failed tether run: its shape at the failure and at the largest tension are
# kept (a tether does not bend: no "largest root moment"), and all figures draw
set +e
"$BD" run cases/tether_retrieval.yaml -o "$d/tether" --quiet 2>/dev/null
set -e
for k in failure tension; do
  grep -q ",$k," "$d/tether/shapes.csv" || fail "the tether's shapes.csv has no '$k' shape"
done
grep -q ',worst,' "$d/tether/shapes.csv" && fail "a tether got a 'largest root moment' shape"
"$BD" plot "$d/tether" > "$d/tether.log" 2>&1 || { cat "$d/tether.log"; fail "plot of the failed tether run"; }
grep -q 'tension at the root' "$d/tether/plots/moment.png.gp" 2>/dev/null && fail "gnuplot script left behind"
echo "failed tether run: shapes at the failure and at the largest tension, figures drawn"
# run.snapshots sets how many evenly spaced shapes go to shapes.csv
for k in 3 0; do
  "$BD" run cases/wisp_extrusion.yaml --set run.snapshots=$k --set run.output_interval=5 --set run.vtk_interval=0 \
    -o "$d/sn$k" --quiet
  got=$(awk -F, '$2 == "snapshot" { print $1 }' "$d/sn$k/shapes.csv" | sort -u | wc -l)
  [ "$got" -eq $k ] || fail "run.snapshots=$k: $got snapshot instants in shapes.csv"
done
echo "run.snapshots: 3 and 0 snapshots as asked"
# a controlled run gets the control figure: its length panel draws the
# control law's target length, and the thrust with its impulse
"$BD" run cases/tether_retrieval_controlled.yaml --set run.t_end=300 -o "$d/ctl" --quiet
check_plots "$d/ctl" "deflection.png shapes.png energy.png control.png moment.png" "$spatial"
sh scripts/plot.sh "$d/ctl" > /dev/null 2>&1
grep -q '"target_length": 47.5' "$d/ctl/summary.json" || fail "summary.json has no target_length for the rate law"
echo "controlled run: control.png drawn"
# a spatial run's shapes.csv has the in-plane and out-of-plane moments apart,
# and their magnitude is the moment column
awk -F, 'NR > 1 && $2 == "worst" && $9 != "" { m = sqrt($9 * $9 + $10 * $10); e = m - $8; if (e < 0) e = -e
  if (e > 1e-9 * (1 + $8)) bad = 1; k++ } END { exit !(k > 0 && !bad) }' "$d/spatial/shapes.csv" \
  || fail "spatial shapes.csv: moment_inplane, moment_outofplane missing or not matching |M|"
echo "spatial shapes: in-plane and out-of-plane moments apart, |M| their magnitude"
