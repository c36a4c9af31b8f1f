#!/bin/sh
# Law profile replays a deployment: the WISP retraction of Eq. (21)
# (cases/wisp_retraction.yaml) sampled every 1 s from its closed form (l, l',
# l'' at each time; the last sample where l reaches 5 m) runs as the same
# motion.  The quintic interpolant reproduces Eq. (21)'s l(t), a quartic, to
# round-off (5.7e-14 m), so the runs differ by the solver alone; a quintic
# profile's knots are not solver restarts (a restart at each of them cost
# 6.4e-8 m here).  Measured: tip deflection at 133 m 25.1545768379656 m in
# both, apart by 0 at the printed digits; events and the stop time agree to
# 1.3e-11 s.  Bounds: 2e-7 m, 1e-9 s.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_retraction.yaml -o "$d/eq21" --quiet
# Eq. (21): l' = -v_max (1 - ((T - t)/T)^3), l = 150 - F(t); stop at l = 5 m
awk 'function F(t,  y) { y = (T - t) / T; return vm * (t - (T - (T - t) * y * y * y) / 4) }
function R(t,  y) { y = (T - t) / T; return -vm * (1 - y * y * y) }
function A(t,  y) { y = (T - t) / T; return -3 * vm * y * y / T }
function list(key, k,  i) {
  printf "  %s: [", key
  for (i = 0; i < n; i++)
    printf "%s%.17g", i ? ", " : "", k == 0 ? tt[i] : k == 1 ? (i == n - 1 ? l1 : l0 - F(tt[i])) : k == 2 ? R(tt[i]) : A(tt[i])
  print "]"
}
BEGIN {
  vm = 0.26666; T = 750; l0 = 150; l1 = 5
  a = 0; b = T
  for (i = 0; i < 200; i++) { m = (a + b) / 2; if (m <= a || m >= b) break; if (F(m) >= l0 - l1) b = m; else a = m }
  n = 0
  for (t = 0; t < b - 1e-3; t++) tt[n++] = t
  tt[n++] = b
}
/^deployment:/ { skip = 1; print; print "  law: profile"; list("times", 0); list("lengths", 1); list("rates", 2); list("accels", 3); next }
skip && /^[a-z]/ { skip = 0 }
!skip' cases/wisp_retraction.yaml > "$d/profile.yaml"
"$BD" check "$d/profile.yaml" | grep -q '^deployment: profile, retract from 150 m to 5 m$' || fail "check: not a profile retraction 150 -> 5 m"
"$BD" run "$d/profile.yaml" -o "$d/prof" --quiet
# col_at (lib.sh) to 15 digits: the runs differ in the 9th
col_at15() {
  awk -F, -v key="$2" -v x="$3" -v name="$4" '
    NR==1 { for (i=1;i<=NF;i++) { if ($i==key) k=i; if ($i==name) c=i }; next }
    { if (NR>2 && (pk-x)*($k-x) <= 0 && pk != $k) { f=(x-pk)/($k-pk); printf "%.15g\n", pc+f*($c-pc); exit }
      pk=$k; pc=$c }' "$1"
}
y0=$(col_at15 "$d/eq21/history.csv" length 133 tip_y)
y1=$(col_at15 "$d/prof/history.csv" length 133 tip_y)
dy=$(awk -v a="$y0" -v b="$y1" 'BEGIN { x = a - b; printf "%.3g\n", x < 0 ? -x : x }')
echo "tip deflection at 133 m: eq21 $y0 m, profile $y1 m, apart by $dy m"
[ -n "$y0" ] && [ -n "$y1" ] && awk -v x="$dy" 'BEGIN { exit !(x + 0 <= 2e-7) }' || fail "the profile's tip deflection at 133 m is $dy m from Eq. (21)'s (bound 2e-7 m)"
n0=$(grep -c ',retraction,' "$d/eq21/events.csv"); n1=$(grep -c ',retraction,' "$d/prof/events.csv")
[ "$n0" -eq 28 ] && [ "$n1" -eq 28 ] || fail "retraction events: eq21 $n0, profile $n1 (expected 28)"
grep -q ',stop,1,1,5,' "$d/prof/events.csv" || fail "no stop event at 5 m (the last rate is nonzero)"
de=$(paste -d, "$d/eq21/events.csv" "$d/prof/events.csv" | awk -F, 'NR > 1 { x = $1 - $9; if (x < 0) x = -x; if ($2 != $10) x = 1e9; if (x > m) m = x } END { printf "%.3g\n", m }')
echo "events (28 retractions, the stop): times apart by at most $de s"
awk -v x="$de" 'BEGIN { exit !(x + 0 <= 1e-9) }' || fail "event times differ by $de s"
