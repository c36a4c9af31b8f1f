#!/bin/sh
# cases/spinning_wire_booms.yaml, four wire booms (EI = 0) deployed in pairs
# from a free, torque-free spinning base (docs/theory.md 13.9), through the
# command line:
#  - H about the system's mass centre is conserved: its largest relative
#    drift over every row of history.csv within 20 run.rtol;
#  - the spin over the last 60 s is H / I_final to 0.2%, both computed here
#    from the case's numbers: B's inertia about b3 less the stowed cable that
#    left the exits, plus each cable (rho ((r0 + l)^3 - r0^3) / 3) and probe
#    (m (r0 + l)^2) straight and radial at its final length l, r0 the exit
#    radius (the damped probes still swing by about 3 deg; measured within
#    1.3e-3, -9.9e-5 at the last row); at t = 250 s, with one pair out
#    and the other not yet, H / I of that tree to 0.3% (measured -1.2e-3: the
#    first pair still swings, and its swing rate carries a share of H);
#  - the two pairs stay symmetric: each pair's tips opposite through O, and
#    the system's mass centre where it started, to 1e-9 m;
#  - check prints the four booms; the figures are drawn.
set -eu
. tests/regress/lib.sh
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
c=cases/spinning_wire_booms.yaml
"$BD" check "$c" > "$tmp/check.txt" || fail "$c does not check"
[ "$(grep -c '^boom ' "$tmp/check.txt")" -eq 4 ] || fail "check does not list 4 booms: $(cat "$tmp/check.txt")"
"$BD" run "$c" -o "$tmp/run" --quiet 2> "$tmp/err" || fail "$c: run failed: $(cat "$tmp/err")"
H=$tmp/run/history.csv
for f in history.csv events.csv summary.json case.yaml; do [ -f "$tmp/run/$f" ] || fail "no $f"; done
[ ! -f "$tmp/run/restart.yaml" ] || fail "a tree's run wrote a restart.yaml"
grep -q '"status": "completed"' "$tmp/run/summary.json" || fail "not completed: $(cat "$tmp/run/summary.json")"
[ "$(grep -c ',extrusion,' "$tmp/run/events.csv")" -eq 36 ] || fail "expected 9 extrusions per boom"

# the case's numbers
num() { sed -n "s/^ *$1: *\([-0-9.e]*\) *\$/\1/p" "$c" | head -n 1; }
rtol=$(num rtol)
I3=$(sed -n 's/^ *inertia: \[[^,]*, [^,]*, \([^]]*\)\]/\1/p' "$c")
w0=$(sed -n 's/.*omega: \[0, 0, \([^]]*\)\].*/\1/p' "$c")
rho=$(num rho) mp=$(sed -n 's/.*tip: {mass: \([^}]*\)}.*/\1/p' "$c" | head -n 1)
lens=$(sed -n 's/.*lengths: \[\([^]]*\)\].*/\1/p' "$c" | head -n 1 | tr -d ' ')
l0=${lens%%,*} lf=${lens##*,}
r0=$(sed -n 's/^ *exit: \[\([^,]*\),.*/\1/p' "$c" | head -n 1)
echo "case: I3 $I3 kg m^2, w0 $w0 rad/s, 4 booms of rho $rho kg/m + $mp kg from $l0 m to $lf m at r0 = $r0 m, rtol $rtol"

# H: its largest relative drift over the rows
awk -F, -v tol="$rtol" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "H_z") h = i; next }
  NR == 2 { H0 = $h } { d = ($h - H0) / H0; if (d < 0) d = -d; if (d > m) m = d }
  END { printf "H_z = %.12g kg m^2/s, largest relative drift %.3e (bound %.1e)\n", H0, m, 20 * tol; exit !(m <= 20 * tol) }' "$H" ||
  fail "H not conserved"

# the closed form of the spin at the end
awk -F, -v I3="$I3" -v w0="$w0" -v rho="$rho" -v mp="$mp" -v l0="$l0" -v lf="$lf" -v r0="$r0" '
  function boom(l) { return rho * ((r0 + l) ^ 3 - r0 ^ 3) / 3 + mp * (r0 + l) ^ 2 }
  NR == 1 { for (i = 1; i <= NF; i++) if ($i == "spin_rpm") s = i; next } { w = $s; t[++n] = $1; v[n] = $s }
  $1 == 250 { wm = $s } # the first pair out, the second not yet
  END { pi = 3.14159265358979; I0 = I3 + 4 * boom(l0); I1 = I3 - 4 * rho * (lf - l0) * r0 ^ 2 + 4 * boom(lf)
        Im = I3 - 2 * rho * (lf - l0) * r0 ^ 2 + 2 * boom(lf) + 2 * boom(l0)
        want = I0 * w0 / I1 * 30 / pi; e = (w - want) / want
        wantm = I0 * w0 / Im * 30 / pi; em = (wm - wantm) / wantm
        for (i = 1; i <= n; i++) if (t[i] >= t[n] - 60) { d = (v[i] - want) / want; if (d < 0) d = -d; if (d > el) el = d }
        printf "spin at t = 250 s %.6g rpm, H / I with one pair out %.6g rpm: %+.2e\n", wm, wantm, em
        printf "spin at the end %.6g rpm, H / I_final %.6g rpm (I %.6g -> %.6g kg m^2): %+.2e; over the last 60 s within %.2e\n", w, want, I0, I1, e, el
        exit !(el < 2e-3 && em < 3e-3 && em > -3e-3) }' "$H" || fail "the spin is not H / I"

# symmetry: opposite tips, a fixed mass centre
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
  NR == 2 { cx = $(h["com_x"]); cy = $(h["com_y"]) }
  { for (p = 0; p < 2; p++) { a = p ? "y_plus" : "x_plus"; b = p ? "y_minus" : "x_minus"
      for (q = 0; q < 2; q++) { x = q ? "_tip_y" : "_tip_x"; d = $(h[a x]) + $(h[b x]); if (d < 0) d = -d; if (d > mt) mt = d } }
    d = ($(h["com_x"]) - cx) ^ 2 + ($(h["com_y"]) - cy) ^ 2; if (d > mc) mc = d }
  END { printf "pairs: largest |tip + opposite tip| %.3e m; mass centre moved %.3e m\n", mt, sqrt(mc)
        exit !(mt <= 1e-9 && sqrt(mc) <= 1e-9) }' "$H" || fail "the pairs are not symmetric"

if command -v gnuplot > /dev/null 2>&1; then
  "$BD" plot "$tmp/run" > "$tmp/plots.txt" 2> "$tmp/plot.err" || fail "plot: $(cat "$tmp/plot.err")"
  for p in tree_spin tree_lag tree_tips tree_energy; do
    [ -s "$tmp/run/plots/$p.png" ] || fail "no $p.png"
  done
  echo "figures: $(tr '\n' ' ' < "$tmp/plots.txt")"
fi
