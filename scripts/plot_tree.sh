# The figures of a tree's run (a case with beams:, several booms on one base),
# sourced by plot.sh when history.csv has the tree's columns (spin_rpm and
# NAME_lag_deg): it uses plot.sh's readers (has, cols, stat), gnuplot
# settings (preamble, stack_begin, xaxis, ptitle, run_gp) and variables
# (H, E, tmp, out, name, tmin, tmax, exit_note).  Not run on its own.
#
#   tree_spin.png     (a) B's spin rate, (b) each boom's deployed length, against t
#   tree_lag.png      each boom's lag angle: exit direction to the line exit -> tip, in B
#   tree_tips.png     the tip paths in B's b1-b2 plane, with B's exits (axes to scale)
#   tree_energy.png   (a) the energy, (b) the energy balance residual, against t

booms=$(head -n 1 "$H" | tr -d '\r' | tr ',' '\n' | sed -n 's/^\([A-Za-z0-9_]*\)_lag_deg$/\1/p' | tr '\n' ' ')
[ -n "$booms" ] || die "$H has spin_rpm but no NAME_lag_deg columns: not a tree's history"
colors="#1f5fa8 #c0392b #1e7a46 #d35400 #6c3483 #117a8b #7d6608 #555555"
# colour of the i-th boom (1-based)
bcol() { echo "$colors" | tr ' ' '\n' | sed -n "${1}p"; }
# every second boom dashed: a symmetric pair's lines lie on each other
bdt() { [ $(($1 % 2)) = 1 ] && echo 1 || echo 2; }
# the case's name: summary.json has none for a tree; case.yaml's
[ "$name" != "$(safe_text "$(basename "$dir")")" ] || [ ! -f "$dir/case.yaml" ] ||
  name=$(safe_text "$(sed -n 's/^name: *//p' "$dir/case.yaml" | head -n 1)")
[ -n "$name" ] || name=$(safe_text "$(basename "$dir")")

# the tree's events.csv: t, boom, kind, ...: light lines at every link event
if [ -f "$E" ]; then
  awk -F, 'NR > 1 && $1 != "" { col = $3 == "retraction" ? "#f5d3b0" : "#d3dbe8"
      printf "set arrow from first %.10g, graph 0 to first %.10g, graph 1 nohead back lc rgb \"%s\" lw 1\n", $1 + 0, $1 + 0, col }' "$E" > "$tmp/events.gp"
  nev=$(awk -F, 'NR > 1 && $1 != ""' "$E" | wc -l | tr -d ' ')
else : > "$tmp/events.gp"; nev=0; fi
evkey=""
[ "$nev" -gt 0 ] && evkey=", keyentry with lines lc rgb '#b4c2d8' lw 3 title 'link events ($nev)'"

# one plot line per boom: "file" using 1:2 ... title 'NAME'
per_boom() { # column-suffix what
  _i=0 _pl=""
  for b in $booms; do
    _i=$((_i + 1))
    cols "$H" t "${b}_$1" > "$tmp/$b.$1.dat"
    _pl="$_pl${_pl:+, }\"$tmp/$b.$1.dat\" using 1:2 with lines lw 2 dt $(bdt $_i) lc rgb '$(bcol $_i)' title '$b'"
  done
  echo "$_pl"
}

# ---- tree_spin.png ---------------------------------------------------------------
cols "$H" t spin_rpm > "$tmp/spin.dat"
set -- $(awk 'NF { if (!k++) a = $2; b = $2 } END { printf "%.6g %.6g\n", a, b }' "$tmp/spin.dat")
f=$out/tree_spin.png
{
  preamble $W $HT
  echo "set output \"$tmp/plot.png\""
  cat "$tmp/events.gp"
  stack_begin 2 "$name: spin of the base as the booms deploy$exit_note"
  xaxis 0; ptitle "(a) B's spin rate: $1 rpm at the start, $2 rpm at the end"
  echo 'set ylabel "spin rate (rpm)"; set key top right'
  echo "plot \"$tmp/spin.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'spin rate'$evkey"
  xaxis 1; ptitle "(b) deployed length of each boom"
  echo 'set ylabel "length (m)"; set key bottom right'
  echo "plot $(per_boom length)"
  echo "unset multiplot"
} > "$tmp/spin.gp"
run_gp "$tmp/spin.gp" "$f"

# ---- tree_lag.png ----------------------------------------------------------------
f=$out/tree_lag.png
{
  preamble $W 700
  echo "set output \"$tmp/plot.png\""
  cat "$tmp/events.gp"
  echo "set multiplot layout 1,1 title \"$name: lag of each boom$exit_note\" font \",15\" margins 0.105,0.895,0.11,0.88"
  echo "set xrange [$tmin:$tmax]; set xlabel \"t (s)\"; set ylabel \"lag angle (deg)\"; set key top right"
  echo "set xzeroaxis lt -1 lw 0.8"
  ptitle "the angle in B from the boom's exit direction to the line from its exit to its tip (positive about +b3)"
  echo "plot $(per_boom lag_deg)"
  echo "unset multiplot"
} > "$tmp/lag.gp"
run_gp "$tmp/lag.gp" "$f"

# ---- tree_tips.png ---------------------------------------------------------------
f=$out/tree_tips.png
_i=0 pl=""
for b in $booms; do
  _i=$((_i + 1))
  cols "$H" "${b}_tip_x" "${b}_tip_y" > "$tmp/$b.tip.dat"
  awk 'NF' "$tmp/$b.tip.dat" | tail -n 1 > "$tmp/$b.tip1.dat"
  pl="$pl${pl:+, }\"$tmp/$b.tip.dat\" using 1:2 with lines lw 2 dt $(bdt $_i) lc rgb '$(bcol $_i)' title '$b', \"$tmp/$b.tip1.dat\" using 1:2 with points pt 7 ps 1.6 lc rgb '$(bcol $_i)' notitle"
done
{
  preamble 1000 1000
  echo "set output \"$tmp/plot.png\""
  echo "set title \"$name: paths of the tips in B (dots: at t = $(fmt "$tmax" %.4g) s)$exit_note\" font \",15\""
  echo "set size ratio -1; set xlabel \"b1 (m)\"; set ylabel \"b2 (m)\"; set key outside right top"
  echo "set xzeroaxis lt -1 lw 0.6; set yzeroaxis lt -1 lw 0.6; set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05"
  echo "plot $pl"
} > "$tmp/tips.gp"
run_gp "$tmp/tips.gp" "$f"

# ---- tree_energy.png -------------------------------------------------------------
f=$out/tree_energy.png
cols "$H" t energy > "$tmp/energy.dat"
# the residual in units of a power of ten, so that its tick labels stay short
set -- $(stat energy_balance)
be=$(awk -v a="$4" 'BEGIN { e = a > 0 ? int(log(a) / log(10)) : 0; if (a > 0 && a < 1) e--; print e }')
cols "$H" t energy_balance | awk -v e="$be" 'NF { printf "%s %.10g\n", $1, $2 / 10 ^ e; next } { print }' > "$tmp/bal.dat"
wpl=""
if has work_in; then
  cols "$H" t work_in > "$tmp/work.dat"
  wpl=", \"$tmp/work.dat\" using 1:2 with lines lw 2 dt 2 lc rgb '#1e7a46' title 'work done on the system (deployers, loads)'"
fi
{
  preamble $W $HT
  echo "set output \"$tmp/plot.png\""
  cat "$tmp/events.gp"
  stack_begin 2 "$name: energy$exit_note"
  xaxis 0; ptitle "(a) energy of the base and the booms (kinetic + strain) and the work done on them"
  echo 'set ylabel "energy (J)"; set key bottom right'
  echo "plot \"$tmp/energy.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'energy'$wpl"
  xaxis 1; ptitle "(b) energy balance residual (relative; the solver's error in the energy)"
  echo "set ylabel \"residual (1e$be)\"; set key top left"
  echo "plot \"$tmp/bal.dat\" using 1:2 with lines lw 2 lc rgb '#c0392b' title 'energy balance'"
  echo "unset multiplot"
} > "$tmp/energy.gp"
run_gp "$tmp/energy.gp" "$f"
