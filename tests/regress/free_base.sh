#!/bin/sh
# base.dynamics: free (docs/theory.md 13) through the command line:
#  - torque-free runs conserve the system's H about its mass centre and p
#    (summary.json free_base, rtol 1e-10), through extrusion events;
#  - the rigid-boom limit: EI = 1e9, the spin follows H / I_G(t), I_G of B
#    (its stowed material at O leaving as the boom goes out) and a straight
#    rod with the tip mass, to 1e-6;
#  - the heavy-base limit: B's mass and inertia x 1e2, 1e4, 1e6 tend to the
#    prescribed constant spin, the difference shrinking as 1 / mass;
#  - accel with the base's state: order-n = dense; prescribed cases have no
#    free-base columns; cases/smallsat_boom.yaml turns its satellite.
set -eu
. tests/regress/lib.sh
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
jget() { tr ',{}' '\n\n\n' < "$1" | awk -F': ' -v k="\"$2\"" '$1 ~ k"$" || $1 == k {print $2; exit}'; }

# ---- conservation: a spinning, drifting base extruding a flexible beam
cat > "$tmp/cons.yaml" <<'EOF'
name: free_conservation
beam:
  model: planar
  segment_length: 1
  rho: 0.5
  EI: 200
  tip:
    mass: 0.3
base:
  dynamics: free
  mass: 50
  inertia: [5, 5, 8]
  com: [-0.3, 0.2, 0]
  initial:
    omega: [0, 0, 0.5]
    velocity: [0.1, -0.2, 0]
deployment:
  law: profile
  times: [0, 16]
  lengths: [2, 6]
  rates: [0, 0]
  accels: [0, 0]
run:
  hold: 4
  output_interval: 0.25
  rtol: 1.0e-10
  atol: 1.0e-12
  solver: esdirk3-pgmres
EOF
"$BD" run "$tmp/cons.yaml" -o "$tmp/cons" > /dev/null 2>&1 || fail "conservation run"
for sp in planar spatial; do
  if [ $sp = spatial ]; then
    sed -e 's/model: planar/model: spatial/' -e 's/com: \[-0.3, 0.2, 0\]/com: [-0.3, 0.2, 0.1]/' \
        -e 's/omega: \[0, 0, 0.5\]/omega: [0.03, -0.02, 0.5]/' \
        "$tmp/cons.yaml" > "$tmp/cons_s.yaml"
    "$BD" run "$tmp/cons_s.yaml" -o "$tmp/cons" > /dev/null 2>&1 || fail "conservation run (spatial)"
  fi
  hd=$(jget "$tmp/cons/summary.json" angmom_drift_rel)
  pd=$(jget "$tmp/cons/summary.json" momentum_drift_rel)
  ne=$(jget "$tmp/cons/summary.json" extrusions)
  echo "torque-free $sp extrusion 2 -> 6 m ($ne events), rtol 1e-10: H drift $hd, p drift $pd (relative)"
  [ "$ne" -eq 4 ] || fail "$sp: expected 4 extrusions, got $ne"
  awk -v h="$hd" -v p="$pd" 'BEGIN{exit !(h <= 1e-9 && p <= 1e-9)}' || fail "$sp: momenta drift $hd, $pd > 1e-9"
done

# ---- the rigid-boom limit: w = H / I_G(t)
cat > "$tmp/rigid.yaml" <<'EOF'
name: rigid_limit
beam:
  model: planar
  segment_length: 1
  rho: 0.5
  EI: 1.0e9
  tip:
    mass: 1
base:
  dynamics: free
  mass: 50
  inertia: [5, 5, 8]
  com: [-0.3, 0, 0]
  initial:
    omega: [0, 0, 0.5]
deployment:
  law: profile
  times: [0, 40]
  lengths: [2, 6]
  rates: [0, 0]
  accels: [0, 0]
run:
  hold: 5
  output_interval: 0.5
  rtol: 1.0e-10
  atol: 1.0e-12
  solver: esdirk3-pgmres
EOF
"$BD" run "$tmp/rigid.yaml" -o "$tmp/rigid" > /dev/null 2>&1 || fail "rigid-limit run"
# B: 50 kg at c = -0.3 m (I_zz 8 about it), less rho (l - 2) at O; the rod rho on [0, l]; 1 kg at l
r=$(awk -F, -v MB=50 -v c=-0.3 -v IB=8 -v rho=0.5 -v mt=1 -v l0=2 '
  NR==1{for(i=1;i<=NF;i++){if($i=="length")L=i; if($i=="angmom_z")H=i; if($i=="base_rate")W=i}; next}
  {l=$L; M=MB+rho*l0+mt; S=MB*c+rho*l*l/2+mt*l; IO=IB+MB*c*c+rho*l*l*l/3+mt*l*l; IG=IO-S*S/M;
   e=($H/IG-$W)/$W; if(e<0)e=-e; if(e>m)m=e; if(NR==2)w0=$W; w1=$W}
  END{printf "%.3e %.6g %.6g\n", m, w0, w1}' "$tmp/rigid/history.csv")
set -- $r
echo "rigid boom 2 -> 6 m: spin $2 -> $3 rad/s, max |w - H/I_G(t)| / w = $1"
awk -v e="$1" 'BEGIN{exit !(e <= 1e-6)}' || fail "rigid limit: $1 > 1e-6"
awk -v a="$2" -v b="$3" 'BEGIN{exit !(b < 0.5 * a)}' || fail "rigid limit: the spin should fall as the boom goes out"

# ---- the heavy-base limit against the prescribed spin
cat > "$tmp/presc.yaml" <<'EOF'
name: heavy_prescribed
beam:
  model: planar
  segment_length: 1
  rho: 0.5
  EI: 50
  tip:
    mass: 0.5
base:
  rotation:
    type: constant
    omega: [0, 0, 0.5]
deployment:
  law: profile
  times: [0, 10]
  lengths: [2, 3.5]
  rates: [0, 0]
  accels: [0, 0]
run:
  hold: 2
  output_interval: 0.25
  rtol: 1.0e-10
  atol: 1.0e-12
  solver: esdirk3-pgmres
EOF
"$BD" run "$tmp/presc.yaml" -o "$tmp/p" > /dev/null 2>&1 || fail "prescribed run"
prev=""
for k in 1e2 1e4 1e6; do
  M=$(awk -v k=$k 'BEGIN{print 50*k}'); I1=$(awk -v k=$k 'BEGIN{print 5*k}'); I3=$(awk -v k=$k 'BEGIN{print 8*k}')
  sed -e '/^  rotation:/,/omega: \[0, 0, 0.5\]/d' -e 's/heavy_prescribed/heavy_free/' "$tmp/presc.yaml" |
    awk -v M=$M -v I1=$I1 -v I3=$I3 '{print} /^base:/{print "  dynamics: free"; print "  mass: " M;
      print "  inertia: [" I1 ", " I1 ", " I3 "]"; print "  initial:"; print "    omega: [0, 0, 0.5]"}' > "$tmp/f.yaml"
  "$BD" run "$tmp/f.yaml" -o "$tmp/f$k" > /dev/null 2>&1 || fail "free run x $k"
  d=$(paste -d, "$tmp/p/history.csv" "$tmp/f$k/history.csv" | awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="tip_y"){if(!a)a=i; else b=i}; next}
    {d=$a-$b; if(d<0)d=-d; if(d>m)m=d} END{printf "%.4e\n", m}')
  echo "base mass and inertia x $k: max |tip_y(free) - tip_y(prescribed)| = $d m"
  if [ -n "$prev" ]; then
    awk -v a="$prev" -v b="$d" 'BEGIN{r=a/b; exit !(r > 80 && r < 125)}' || fail "x $k: the difference fell by $prev / $d, not ~100"
  fi
  prev=$d
done

# ---- accel: the base's state after q, u; order-n = dense
c=cases/smallsat_boom.yaml
N=$("$BD" check "$c" --t 30 | awk -F': ' '/^bodies N/{print $2}')
awk -v n="$N" 'BEGIN{srand(5); for(i=0;i<2*n;i++) printf "%.17g\n", 0.2*rand()-0.1;
  print 0.9; print 0.1; print -0.2; print 0.3; print 0; print 0; print 0; print 0.01; print -0.02; print 0.05; print 0.1; print 0; print -0.1}' > "$tmp/y"
"$BD" accel "$c" --t 30 < "$tmp/y" > "$tmp/o" || fail "accel ordern"
"$BD" accel "$c" --t 30 --method dense < "$tmp/y" > "$tmp/d" || fail "accel dense"
[ "$(wc -l < "$tmp/o")" -eq $((N + 6)) ] || fail "accel: expected N + 6 = $((N + 6)) lines"
r=$(maxrel "$tmp/o" "$tmp/d")
echo "accel with the base's state ($c, N = $N): order-n vs dense $r"
awk -v r="$r" 'BEGIN{exit !(r <= 1e-10)}' || fail "accel: order-n vs dense $r"

# ---- the columns: only with a free base
"$BD" run cases/beam_static.yaml -o "$tmp/bs" > /dev/null 2>&1 || fail "beam_static"
head -1 "$tmp/bs/history.csv" | grep -q spin_rpm && fail "a prescribed run has free-base columns"
grep -q free_base "$tmp/bs/summary.json" && fail "a prescribed run has a free_base summary"

# ---- the small satellite turns, its H stays zero
"$BD" run "$c" -o "$tmp/ss" > /dev/null 2>&1 || fail "$c"
a=$(jget "$tmp/ss/summary.json" angle_final); hd=$(jget "$tmp/ss/summary.json" angmom_drift_rel)
echo "$c: the satellite turned by $a rad; H drift $hd (relative to B's own H)"
awk -v a="$a" -v h="$hd" 'BEGIN{exit !(a > 0.02 && a < 0.04 && h <= 1e-8)}' || fail "$c: angle $a, drift $hd"
head -1 "$tmp/ss/history.csv" | grep -q 'base_q0.*spin_rpm.*angmom_z' || fail "$c: free-base columns missing"
echo "free base: ok"
