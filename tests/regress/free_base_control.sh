#!/bin/sh
# A controller plugin on a free base (docs/theory.md 13.10):
#  - a constant commanded torque T about b3 (tests/plugins/probe_controller.c)
#    on a flexible planar beam: the system's H about its mass centre grows as
#    H0 + T t (history.csv angmom_z), and the system's energy (total_energy +
#    base_energy) changes by the work of B's loads (base_work); the same run
#    with base.torque instead of the plugin follows it; spatial too;
#  - the view's B state at an output time is the row's (base_angle,
#    base_rate, base_x, base_y): the probe writes what it saw;
#  - a PD spin hold (examples/spinhold_controller.c) on a rigid boom that
#    deploys 2 -> 6 m: H' = -k_w (H / I_G(t) - w_set), I_G of B, the rod and
#    the tip about the moving mass centre, integrated here (RK4) and compared
#    with the run's spin (the joints' Rayleigh damping, inside the system,
#    takes the torque's start out of the stiff joint modes); it settles at w_set within the bound the same
#    first-order response gives;
#  - without --allow-plugin the case is refused (exit 2); the thruster and a
#    feedback deployment on a free base are refused (exit 2).
set -eu
. tests/regress/lib.sh
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
BDIR=$(dirname "$BD")

# ---- a constant torque about b3
cat > "$tmp/t.yaml" <<EOF
name: fb_torque
beam:
  model: planar
  segment_length: 1
  links: 4
  rho: 0.5
  EI: 200
  tip:
    mass: 1
base:
  dynamics: free
  mass: 50
  inertia: [5, 5, 8]
  com: [-0.3, 0.2, 0]
  initial:
    omega: [0, 0, 0.2]
control:
  plugin:
    path: $BDIR/tests/libprobe_controller.so
    symbol: base_probe
    params: [0.5]
run:
  t_end: 10
  output_interval: 0.5
  rtol: 1.0e-10
  atol: 1.0e-12
EOF
set +e
"$BD" run "$tmp/t.yaml" -o "$tmp/no" > /dev/null 2> "$tmp/err"; rc=$?
set -e
[ $rc -eq 2 ] || fail "a plugin without --allow-plugin: exit $rc, expected 2"
grep -q 'give --allow-plugin' "$tmp/err" || fail "the refusal does not say --allow-plugin: $(cat "$tmp/err")"
[ -e "$tmp/no/history.csv" ] && fail "a refused plugin run wrote history.csv"

BOOMDYN_PROBE="$tmp/probe.csv" "$BD" run "$tmp/t.yaml" -o "$tmp/t" --allow-plugin > /dev/null 2>&1 || fail "torque run"
# H - H0 - T t, and E - E0 - base_work (E = total_energy + base_energy), over the rows
balance() { awk -F, -v T=0.5 -v hz="$2" 'NR==1{for(i=1;i<=NF;i++)c[$i]=i; next}
  {E=$c["total_energy"]+$c["base_energy"]; H=$c[hz]; if(NR==2){E0=E; H0=H}
   dh=H-H0-T*$1; de=E-E0-$c["base_work"]; if(dh<0)dh=-dh; if(de<0)de=-de; if(dh>mh)mh=dh; if(de>me)me=de
   if($c["base_work"]>W)W=$c["base_work"]; if(H-H0>G)G=H-H0; if($c["cmd_torque_z"]!=T)bad=1}
  END{printf "%.3e %.3e %.6g %.6g %d\n", mh, me, G, W, bad}' "$1"; }
set -- $(balance "$tmp/t/history.csv" angmom_z)
echo "planar, constant torque 0.5 N m about b3 for 10 s: H - H0 grew by $3 N m s, max |H - H0 - T t| = $1; base_work $4 J, max |E - E0 - base_work| = $2 J"
awk -v h="$1" -v e="$2" -v g="$3" -v w="$4" -v b="$5" 'BEGIN{exit !(h <= 1e-9 && e <= 1e-9 && g > 4.99 && w > 0.5 && b == 0)}' ||
  fail "planar torque: H off by $1, energy off by $2 (growth $3, work $4, command column bad $5)"

# the command is a load on B as base.torque is: the same run with base.torque [0, 0, 0.5] and no plugin
sed -e '/^control:/,/params/d' -e 's/^  com: \[-0.3, 0.2, 0\]/  com: [-0.3, 0.2, 0]\n  torque: [0, 0, 0.5]/' "$tmp/t.yaml" > "$tmp/tb.yaml"
"$BD" run "$tmp/tb.yaml" -o "$tmp/tb" > /dev/null 2>&1 || fail "base.torque run"
d=$(paste -d, "$tmp/t/history.csv" "$tmp/tb/history.csv" | awk -F, 'NR==1{for(i=1;i<=NF;i++){if($i=="tip_y"){if(!a)a=i; else b=i}; if($i=="base_rate"){if(!p)p=i; else q=i}}; next}
  {d=$a-$b; if(d<0)d=-d; if(d>m)m=d; d=$p-$q; if(d<0)d=-d; if(d>m)m=d} END{printf "%.3e\n", m}')
echo "the commanded torque against base.torque: max |tip_y, base_rate difference| over the rows = $d"
awk -v d="$d" 'BEGIN{exit !(d <= 1e-9)}' || fail "the commanded torque and base.torque differ by $d"
[ "$(wc -l < "$tmp/t/history.csv")" -eq "$(wc -l < "$tmp/tb/history.csv")" ] || fail "the two runs have different rows"

# the view's B state at the output time 2.5 s is that row's
row=$(awk -F, 'NR==1{for(i=1;i<=NF;i++)c[$i]=i; next} $1==2.5{print $c["base_angle"], $c["base_rate"], $c["base_x"], $c["base_y"]}' "$tmp/t/history.csv")
[ -n "$row" ] || fail "no history row at t = 2.5"
view=$(awk -F, '$1==2.5 && $2==1 {print $3, $9, $10, $11; exit}' "$tmp/probe.csv")
[ -n "$view" ] || fail "the controller was not called at t = 2.5 on a planar free base"
d=$(echo "$row $view" | awk '{m=0; for(i=1;i<=4;i++){d=$i-$(i+4); if(d<0)d=-d; s=$i<0?-$i:$i; if(s<1)s=1; if(d/s>m)m=d/s}; printf "%.3e\n", m}')
echo "the view's B state at t = 2.5 s (angle, rate, O) against history.csv's row: $d (relative, 12 digits printed)"
awk -v d="$d" 'BEGIN{exit !(d <= 1e-11)}' || fail "the view's B state differs from the row by $d: row $row, view $view"

sed -e 's/model: planar/model: spatial/' "$tmp/t.yaml" > "$tmp/ts.yaml"
BOOMDYN_PROBE="$tmp/probe_s.csv" "$BD" run "$tmp/ts.yaml" -o "$tmp/ts" --allow-plugin > /dev/null 2>&1 || fail "spatial torque run"
set -- $(balance "$tmp/ts/history.csv" angmom_z)
echo "spatial, the same: max |H_z - H0 - T t| = $1, max |E - E0 - base_work| = $2 J"
awk -v h="$1" -v e="$2" -v b="$5" 'BEGIN{exit !(h <= 1e-9 && e <= 1e-9 && b == 0)}' || fail "spatial torque: H off by $1, energy off by $2"
grep -q ',2,1,' "$tmp/probe_s.csv" || fail "the spatial view's free_base is not 2 with a unit quaternion at the start"

# accel with the base's state: the command in both solves, order-n = dense, and it acts
sed 's/params: \[0.5\]/params: [20]/' "$tmp/ts.yaml" > "$tmp/t20.yaml"
N=$("$BD" check "$tmp/t20.yaml" --allow-plugin | awk -F': ' '/^bodies N/{print $2}')
awk -v n="$N" 'BEGIN{srand(5); for(i=0;i<2*n;i++) printf "%.17g\n", 0.2*rand()-0.1;
  print 0.9; print 0.1; print -0.2; print 0.3; print 0; print 0; print 0; print 0.01; print -0.02; print 0.05; print 0.1; print 0; print -0.1}' > "$tmp/y"
"$BD" accel "$tmp/t20.yaml" --allow-plugin < "$tmp/y" > "$tmp/ao" || fail "accel ordern with the command"
"$BD" accel "$tmp/t20.yaml" --allow-plugin --method dense < "$tmp/y" > "$tmp/ad" || fail "accel dense with the command"
sed 's/params: \[0.5\]/params: [0]/' "$tmp/ts.yaml" > "$tmp/t0.yaml"
"$BD" accel "$tmp/t0.yaml" --allow-plugin < "$tmp/y" > "$tmp/a0" || fail "accel without the command"
r=$(maxrel "$tmp/ao" "$tmp/ad"); r0=$(maxrel "$tmp/a0" "$tmp/ao")
echo "accel, spatial, commanded torque 20 N m: order-n vs dense $r (the command changes the accelerations by $r0)"
awk -v r="$r" -v r0="$r0" 'BEGIN{exit !(r <= 1e-10 && r0 >= 1e-3)}' || fail "accel with the command: order-n vs dense $r, effect $r0"

# ---- the PD spin hold on a rigid deploying boom
cat > "$tmp/pd.yaml" <<EOF
name: fb_spinhold
beam:
  model: planar
  segment_length: 1
  rho: 0.5
  EI: 1.0e9
  rayleigh_beta: 1.0e-3
  tip:
    mass: 1
base:
  dynamics: free
  mass: 50
  inertia: [5, 5, 8]
  com: [-0.3, 0, 0]
  initial:
    omega: [0, 0, 0.3]
deployment:
  law: profile
  times: [0, 40]
  lengths: [2, 6]
  rates: [0, 0]
  accels: [0, 0]
control:
  plugin:
    path: $BDIR/examples/libspinhold.so
    symbol: spin_hold
    params: [0.5, 20, 0]
run:
  hold: 20
  output_interval: 0.5
  rtol: 1.0e-10
  atol: 1.0e-12
  solver: bdf2-pgmres
EOF
"$BD" run "$tmp/pd.yaml" -o "$tmp/pd" --allow-plugin > /dev/null 2>&1 || fail "spin-hold run"
# the rigid system: B (50 kg at c = -0.3, I_zz 8 about it) less rho (l - 2) at O, the rod on [0, l], 1 kg at l;
# l(t) the quintic profile; H' = -k (H / I_G - w_set), RK4 at 1 ms from H(0) = I_G(0) w0
r=$(awk -F, -v MB=50 -v c=-0.3 -v IB=8 -v rho=0.5 -v mt=1 -v l0=2 -v l1=6 -v T=40 -v k=20 -v ws=0.5 -v w0=0.3 '
  function IG(t,  s, l, M, S, IO) { s=t/T; if(s>1)s=1; l=l0+(l1-l0)*s*s*s*(10-15*s+6*s*s);
    M=MB+rho*l0+mt; S=MB*c+rho*l*l/2+mt*l; IO=IB+MB*c*c+rho*l*l*l/3+mt*l*l; return IO-S*S/M }
  function f(t, H) { return -k*(H/IG(t)-ws) }
  NR==1{for(i=1;i<=NF;i++) if($i=="base_rate")W=i; h=0.001; H=IG(0)*w0; j=0; next}
  { while (j * h < $1 - h / 2) { tm=j*h; a=f(tm,H); b=f(tm+h/2,H+h/2*a); cc=f(tm+h/2,H+h/2*b); d=f(tm+h,H+h*cc);
      H+=h/6*(a+2*b+2*cc+d); j++ }
    tm=j*h
    e=$W-H/IG(tm); if(e<0)e=-e; if(e>m)m=e; w1=$W; t1=$1 }
  END{ tau=IG(T)/k; bound=(ws-w0)*exp(-(t1-T)/tau); printf "%.3e %.9g %.3e %.3g\n", m, w1, bound, tau }' "$tmp/pd/history.csv")
set -- $r
echo "PD spin hold (k_w 20 N m s, w_set 0.5 rad/s from 0.3) while a rigid boom deploys 2 -> 6 m: max |w - w_model| = $1 rad/s; final spin $2 rad/s"
awk -v e="$1" 'BEGIN{exit !(e <= 1e-7)}' || fail "spin hold: the spin departs from the rigid system's response by $1"
# settling: after the deployment the error decays with I_G(40)/k_w (tau $4 s), from at most w_set - w0
awk -v w="$2" -v b="$3" 'BEGIN{d=w-0.5; if(d<0)d=-d; exit !(d <= b)}' || fail "spin hold: final error |$2 - 0.5| over the bound $3"
echo "  final error $(awk -v w="$2" 'BEGIN{d=w-0.5; if(d<0)d=-d; printf "%.3e", d}') rad/s within the first-order bound $3 (tau = $4 s)"

# ---- refusals on a free base
for what in thruster feedback; do
  if [ $what = thruster ]; then
    sed -e '/^control:/,/^run:/{/^run:/!d}' -e 's/^run:/control:\n  thruster: {kp: 1, kd: 1}\nrun:/' "$tmp/pd.yaml" > "$tmp/r.yaml"
  else
    sed -e '/^deployment:/,/^control:/{/^control:/!d}' -e 's/^control:/deployment:\n  law: feedback\n  start_length: 2\ncontrol:/' \
        -e 's/^  hold: 20/  t_end: 10/' "$tmp/pd.yaml" > "$tmp/r.yaml"
  fi
  set +e
  "$BD" run "$tmp/r.yaml" -o "$tmp/r" --allow-plugin > /dev/null 2> "$tmp/err"; rc=$?
  set -e
  [ $rc -eq 2 ] || fail "$what on a free base: exit $rc, expected 2 ($(cat "$tmp/err"))"
  grep -q 'not with a free base' "$tmp/err" || fail "$what on a free base: $(cat "$tmp/err")"
done
echo "free base control: ok"
