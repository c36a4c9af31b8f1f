#!/bin/sh
# Closed-loop deployment (docs/theory.md 12).
# 1. cases/tether_retrieval_controlled.yaml retrieves at least 100 m with the
#    tip deflection below 10% of the length at every row, the thrust within
#    its limit, the energy balance closed; without its thruster the same rate
#    law flies off before 15 m is in (as the open-loop Fig. 7 run does).
# 2. The sample controller of examples/ (a plugin) reproduces the built-in
#    law and thruster: the same history.csv, byte for byte.
# 3. Controllers that fail (NaN, a refusal) and one that does not load end
#    the run with exit status 1 and the reason, the rows complete, no
#    temporary file left.
# 4. A restart of the closed-loop run continues it (l, l' in restart.yaml).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
BDIR=$(dirname "$BD")
C=cases/tether_retrieval_controlled.yaml

# 1. the controlled retrieval
"$BD" run $C -o "$d/c" --quiet
grep -q '"exit": "completed"' "$d/c/summary.json" || fail "the controlled retrieval did not complete"
awk -F, 'NR==1{for(i=1;i<=NF;i++) h[$i]=i; next}
  { l=$h["length"]; r=$h["tip_deflection"]/l; if (r>w) {w=r; tw=$1}; if (NR==2 || l<lmin) lmin=l;
    f=$h["thrust"]; if (f>fm) fm=f }
  END { printf "controlled: retrieved %.2f m (150 -> %.2f m); tip deflection at most %.2f%% of the length (t = %g s); thrust at most %.4f N\n", 150-lmin, lmin, 100*w, tw, fm;
        if (150-lmin < 100) { print "FAIL: less than 100 m retrieved"; exit 1 }
        if (w >= 0.10) { print "FAIL: tip deflection reached 10% of the length"; exit 1 }
        if (fm > 0.5*(1+1e-12)) { print "FAIL: thrust above max_force"; exit 1 } }' "$d/c/history.csv"
bal=$(sed -n 's/.*"energy_balance_rel": \([^,]*\),/\1/p' "$d/c/summary.json")
echo "controlled: energy balance $bal"
awk -v b="$bal" 'BEGIN{exit !(b <= 1e-6)}' || fail "energy balance $bal"
grep -q '"control": {"deployment": "rate", "thruster": true' "$d/c/summary.json" || fail "no control section in summary.json"
imp=$(col_last "$d/c/history.csv" impulse)
echo "controlled: thruster impulse $imp N s"
awk -v i="$imp" 'BEGIN{exit !(i > 10 && i < 500)}' || fail "impulse $imp N s"
# the same law without its thruster flies off
sed '/^  thruster:/,/max_force/d' $C > "$d/nothr.yaml"
set +e
"$BD" run "$d/nothr.yaml" -o "$d/n" --quiet 2>/dev/null; rc=$?
set -e
[ $rc -eq 1 ] || fail "without the thruster: exit $rc, expected 1 (the remap cannot match)"
ln=$(col_last "$d/n/history.csv" length); yn=$(col_last "$d/n/history.csv" tip_deflection)
echo "without the thruster: fails at $ln m (retrieved $(awk -v l="$ln" 'BEGIN{print 150-l}') m), tip $yn m off the axis"
awk -v l="$ln" 'BEGIN{exit !(l >= 135 - 1e-9)}' || fail "without the thruster it retrieved more than 15 m"

# 2. the plugin: the same run, byte for byte
sed -e '/^control:/,/^run:/{/^run:/!d}' -e "s|^run:|control:\n  plugin:\n    path: $BDIR/examples/libretrieval.so\n    symbol: retrieval_control\n    params: [47.5, 0.01, 0.05, 0.08, 0.002, 0.05, 2.0, 0.5]\nrun:|" $C > "$d/plugin.yaml"
# a plugin is native code: without --allow-plugin (or BOOMDYN_ALLOW_PLUGIN=1)
# run, accel, modes, converge and sweep refuse (exit 2, the library named, the
# key placed in the file) and load nothing: the test library's ELF constructor
# would create $BD_LOAD_MARK; check says what would be loaded
sed -e "s|$BDIR/examples/libretrieval.so|$BDIR/tests/libbad_controller.so|" -e "s|retrieval_control|nan_after|" "$d/plugin.yaml" > "$d/ctor.yaml"
export BD_LOAD_MARK="$d/loaded"
for cmd in run accel modes; do
  set +e
  case $cmd in
    accel) "$BD" accel "$d/ctor.yaml" < /dev/null > /dev/null 2> "$d/ref.err"; rc=$? ;;
    run) "$BD" run "$d/ctor.yaml" -o "$d/ref" > /dev/null 2> "$d/ref.err"; rc=$? ;;
    *) "$BD" $cmd "$d/ctor.yaml" > /dev/null 2> "$d/ref.err"; rc=$? ;;
  esac
  set -e
  [ "$rc" -eq 2 ] || fail "$cmd without --allow-plugin: exit $rc, expected 2"
  grep -q "ctor.yaml:[0-9]*:[0-9]*: control.plugin.path: loading '$BDIR/tests/libbad_controller.so' would run its code: give --allow-plugin" "$d/ref.err" ||
    fail "$cmd without --allow-plugin: message $(cat "$d/ref.err")"
  [ ! -e "$d/loaded" ] || fail "$cmd without --allow-plugin loaded the library"
done
[ ! -e "$d/ref" ] || fail "a refused run created its folder"
for script in converge sweep; do
  set +e
  if [ $script = converge ]; then "$BD" converge "$d/ctor.yaml" -o "$d/refc" > /dev/null 2> "$d/ref.err"; rc=$?
  else scripts/sweep "$d/ctor.yaml" run.output_interval=1,2 -o "$d/refs" > /dev/null 2> "$d/ref.err"; rc=$?; fi
  set -e
  [ "$rc" -eq 2 ] || fail "$script without --allow-plugin: exit $rc, expected 2"
  grep -q "would run its code: give --allow-plugin" "$d/ref.err" || fail "$script: message $(cat "$d/ref.err")"
  [ ! -e "$d/loaded" ] || fail "$script without --allow-plugin loaded the library"
done
"$BD" check "$d/ctor.yaml" | grep -q "^plugin: $BDIR/tests/libbad_controller.so, symbol nan_after: native code, not loaded" ||
  fail "check does not say what it would load"
[ ! -e "$d/loaded" ] || fail "check without --allow-plugin loaded the library"
"$BD" check "$d/ctor.yaml" --allow-plugin | grep -q '^plugin: .*: loads' || fail "check --allow-plugin"
[ -e "$d/loaded" ] || fail "check --allow-plugin did not load the library"
echo "plugin opt-in: run, accel, modes, converge, sweep refuse without --allow-plugin (exit 2, nothing loaded); check reports"
unset BD_LOAD_MARK
export BOOMDYN_ALLOW_PLUGIN=1 # the rest of this script runs plugins on purpose
# the view is a copy: a controller that writes garbage through v.q, v.u and
# v.param (casting const away) gives the run of one that writes nothing
sed -e "s|symbol: nan_after|symbol: scribble|" "$d/ctor.yaml" > "$d/scribble.yaml"
sed -e "s|symbol: nan_after|symbol: quiet|" "$d/ctor.yaml" > "$d/quiet.yaml"
"$BD" run "$d/scribble.yaml" -o "$d/sc" --quiet --set run.t_end=100
"$BD" run "$d/quiet.yaml" -o "$d/qu" --quiet --set run.t_end=100
cmp "$d/sc/history.csv" "$d/qu/history.csv" || fail "a controller that writes through its view changed the run"
# the plugin ABI: a library that does not state it is refused at load (exit 1)
printf '#include "boomdyn.h"\nint quiet(const bd_control_view *v, bd_control_cmd *c) { (void)v; c->ldd = 0; return 0; }\n' > "$d/noabi.c"
cc -shared -fPIC -Iinclude -o "$d/noabi.so" "$d/noabi.c"
sed -e "s|$BDIR/tests/libbad_controller.so|$d/noabi.so|" "$d/quiet.yaml" > "$d/noabi.yaml"
set +e; "$BD" run "$d/noabi.yaml" -o "$d/na" --quiet 2> "$d/na.err"; rc=$?; set -e
[ "$rc" -eq 1 ] || fail "a plugin without boomdyn_plugin_abi: exit $rc, expected 1"
grep -q "is not a boomdyn plugin: it exports no boomdyn_plugin_abi" "$d/na.err" || fail "no ABI: message $(cat "$d/na.err")"
echo "plugin view: writes through it change nothing; a library without the plugin ABI is refused"
# a symbol that names data (the plugin's ABI constant), not a function: refused at load
sed -e "s|symbol: quiet|symbol: boomdyn_plugin_abi|" "$d/quiet.yaml" > "$d/data.yaml"
set +e; "$BD" run "$d/data.yaml" -o "$d/da" --quiet --set run.t_end=100 2> "$d/da.err"; rc=$?; set -e
[ "$rc" -eq 1 ] && grep -q "'boomdyn_plugin_abi' in '.*' is not a function" "$d/da.err" || fail "a data symbol: exit $rc, $(cat "$d/da.err")"
echo "ok  a symbol that names data is refused"
# a plugin that ends the process: exit(0), abort(), SIGSEGV.  The status is
# never 0, the rows computed so far are kept (complete rows under the final
# names), and summary.json says how the run ended
for sym in exit_after:1 abort_after:134 segv_after:139; do
  f=${sym%%:*} want=${sym#*:}
  sed -e "s|symbol: quiet|symbol: $f|" -e "s|params: \[.*\]|params: [30.5]|" "$d/quiet.yaml" > "$d/$f.yaml"
  set +e; "$BD" run "$d/$f.yaml" -o "$d/$f" --quiet --set run.t_end=100 2> "$d/$f.err"; rc=$?; set -e
  [ "$rc" -eq "$want" ] || fail "$f: exit $rc, expected $want"
  grep -q '"exit": "failed"' "$d/$f/summary.json" || fail "$f: summary.json $(cat "$d/$f/summary.json" 2>&1)"
  grep -q '"reason": "the process' "$d/$f/summary.json" || fail "$f: no reason in summary.json"
  [ -s "$d/$f/history.csv" ] || fail "$f: no history.csv"
  awk -F, 'NR == 1 { n = NF; next } NF != n { bad = 1 } END { exit bad }' "$d/$f/history.csv" || fail "$f: a cut row"
  echo "ok  $f: exit $rc, $(($(wc -l < "$d/$f/history.csv") - 1)) complete rows, summary: $(sed -n 's/.*"reason": "\(.\{0,60\}\).*/\1/p' "$d/$f/summary.json")..."
done

"$BD" run "$d/plugin.yaml" -o "$d/p" --quiet
cmp "$d/c/history.csv" "$d/p/history.csv" || fail "the plugin's run differs from the built-in law's"
cmp "$d/c/events.csv" "$d/p/events.csv" || fail "the plugin's events differ"
echo "plugin examples/retrieval_controller.c: history.csv and events.csv identical to the built-in law's"

# 3. controllers that fail, and one that does not load
for sym in nan_after refuse_after; do
  sed -e "s|examples/libretrieval.so|tests/libbad_controller.so|" -e "s|retrieval_control|$sym|" \
      -e "s|params: \[.*\]|params: [100.5]|" "$d/plugin.yaml" > "$d/$sym.yaml"
  set +e
  "$BD" run "$d/$sym.yaml" -o "$d/$sym" --quiet 2> "$d/$sym.err"; rc=$?
  set -e
  cat "$d/$sym.err"
  [ $rc -eq 1 ] || fail "$sym: exit $rc, expected 1"
  grep -q "t = 100\.5" "$d/$sym.err" || fail "$sym: the message does not give the time"
  case $sym in
    nan_after) grep -q "not finite" "$d/$sym.err" || fail "$sym: no reason" ;;
    refuse_after) grep -q "returned 7: sensor lost" "$d/$sym.err" || fail "$sym: no reason" ;;
  esac
  grep -q '"exit": "failed"' "$d/$sym/summary.json" || fail "$sym: summary.json does not say failed"
  tl=$(col_last "$d/$sym/history.csv" t)
  awk -v t="$tl" 'BEGIN{exit !(t >= 100 && t <= 101)}' || fail "$sym: last row at t = $tl"
  if ls -a "$d/$sym" | grep -q '\.tmp'; then fail "$sym: a temporary file is left"; fi
done
sed "s|$BDIR/examples/libretrieval.so|$d/missing.so|" "$d/plugin.yaml" > "$d/missing.yaml"
set +e
"$BD" run "$d/missing.yaml" -o "$d/m" --quiet 2> "$d/m.err"; rc=$?
set -e
cat "$d/m.err"
[ $rc -eq 1 ] || fail "a plugin that does not load: exit $rc, expected 1"
grep -q "control.plugin.path: cannot load" "$d/m.err" || fail "a plugin that does not load: no reason"

# 3b. a run stuck in a step (a controller that hangs from t = 20 s): a stop
#     signal repeated at once (timeout(1) signals the process, then its group)
#     is one request, and the run stays; a signal 0.5 s or more after the
#     first ends the process at once
sed -e "s|examples/libretrieval.so|tests/libbad_controller.so|" -e "s|retrieval_control|stall_after|" \
    -e "s|params: \[.*\]|params: [20, 30]|" "$d/plugin.yaml" > "$d/stall.yaml"
BD_STALL_MARK="$d/stalled" "$BD" run "$d/stall.yaml" -o "$d/st" --quiet 2> "$d/st.err" &
pid=$!
i=0
while [ $i -lt 600 ] && [ ! -e "$d/stalled" ]; do sleep 0.05; i=$((i + 1)); done
[ -e "$d/stalled" ] || { kill -KILL $pid; fail "the stalling controller never stalled"; }
kill -INT $pid; sleep 0.1; kill -INT $pid; sleep 0.2
kill -0 $pid 2> /dev/null || { r=0; wait $pid || r=$?; fail "a stop signal repeated within 0.1 s ended the run at once (exit $r)"; }
sleep 1; kill -INT $pid
i=0
while [ $i -lt 40 ] && kill -0 $pid 2> /dev/null; do sleep 0.05; i=$((i + 1)); done
if kill -0 $pid 2> /dev/null; then kill -KILL $pid; fail "a second stop signal 1.3 s after the first did not end the stuck run"; fi
set +e; wait $pid; rc=$?; set -e
[ $rc -eq 130 ] || fail "the stuck run ended with exit $rc, expected 130 (SIGINT)"
echo "a stuck run: SIGINT twice within 0.1 s is one stop request (the run went on); SIGINT 1.3 s later ended it (exit $rc)"

# 4. restart: stop at 600 s, continue to the end
"$BD" run $C -o "$d/r1" --quiet --set run.t_end=600
"$BD" run "$d/r1/restart.yaml" -o "$d/r2" --quiet --set run.t_end=1200
a=$(col_last "$d/r2/history.csv" length); b=$(awk -F, '$1==1200' "$d/c/history.csv" | cut -d, -f2)
ya=$(col_last "$d/r2/history.csv" p50_y); yb=$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="p50_y") c=i} $1==1200{print $c}' "$d/c/history.csv")
echo "restart at 600 s: at 1200 s length $a m (uninterrupted $b m), p50_y $ya m ($yb m)"
awk -v a="$a" -v b="$b" -v c="$ya" -v e="$yb" 'BEGIN{d=a-b; if(d<0)d=-d; f=c-e; if(f<0)f=-f; exit !(d <= 1e-6 && f <= 1e-3)}' ||
  fail "the restarted run departs from the uninterrupted one"

# 5. the figure beside the open-loop one
if command -v gnuplot > /dev/null 2>&1; then
  sh scripts/retrieval.sh --bin "$BD" --out "$d/fig" > "$d/fig.txt"
  cat "$d/fig.txt"
  [ -s "$d/fig/retrieval.png" ] || fail "scripts/retrieval.sh drew no figure"
  grep -q "controlled: .* 102.50 m retrieved" "$d/fig.txt" || fail "scripts/retrieval.sh: unexpected summary"
fi

# 6. the closed loop replayed as a prescribed profile (law profile of its
#    recorded l, l', l'' every 0.25 s, the same thruster): the same trajectory
#    to the solver tolerance while the tether does not amplify differences
#    (to 400 s); after that the lightly damped tether grows them (1e-8 m at
#    400 s, 1.7e-5 m at 800 s, 1.4e-4 m at 1200 s), as it grows any
"$BD" run $C -o "$d/rec" --quiet --set run.t_end=1500 --set run.output_interval=0.25
awk -F, 'NR==1{for(i=1;i<=NF;i++) h[$i]=i; next}
  { t[NR]=$1; l[NR]=$h["length"]; v[NR]=$h["length_rate"]; a[NR]=$h["length_accel"]; n=NR }
  END { printf "deployment:\n  law: profile\n  times: ["; for(i=2;i<=n;i++) printf "%s%s", (i>2?",":""), t[i]
        printf "]\n  lengths: ["; for(i=2;i<=n;i++) printf "%s%s", (i>2?",":""), l[i]
        printf "]\n  rates: ["; for(i=2;i<=n;i++) { x=v[i]; if (x>0) x=0; printf "%s%s", (i>2?",":""), x }
        printf "]\n  accels: ["; for(i=2;i<=n;i++) printf "%s%s", (i>2?",":""), a[i]; printf "]\n" }' "$d/rec/history.csv" > "$d/prof_dep.yaml"
{ sed -n '/^name:/,/^deployment:/p' $C | sed '$d'; cat "$d/prof_dep.yaml";
  sed -n '/^control:/,$p' $C | sed '/^  deployment:/,/accel_limit/d'; } > "$d/replay.yaml"
"$BD" run "$d/replay.yaml" -o "$d/rp" --quiet --set run.t_end=1500 --set run.output_interval=0.25
paste -d, "$d/rec/history.csv" "$d/rp/history.csv" | awk -F, 'NR==1{n=NF/2; for(i=1;i<=n;i++) h[$i]=i; next}
  { dl=$h["length"]-$(n+h["length"]); dy=$h["p50_y"]-$(n+h["p50_y"]); dt=$h["tip_y"]-$(n+h["tip_y"]);
    if(dl<0)dl=-dl; if(dy<0)dy=-dy; if(dt<0)dt=-dt; if(dl>ml)ml=dl;
    if ($1 <= 400) { if(dy>my6)my6=dy; if(dt>mt6)mt6=dt } else { if(dy>my)my=dy; if(dt>mt)mt=dt } }
  END { printf "replayed as law profile: length within %.2e m; p50_y within %.2e m, tip_y within %.2e m up to 400 s, then %.2e m, %.2e m by 1500 s\n", ml, my6, mt6, my, mt;
        if (ml > 1e-7 || my6 > 1e-6 || mt6 > 1e-6 || my > 1e-3 || mt > 2e-3) { print "FAIL: the prescribed replay departs from the closed loop"; exit 1 } }'

# 7. the dense formulation under the same control: the same run (200 s)
"$BD" run $C -o "$d/od" --quiet --set run.t_end=200
"$BD" run $C -o "$d/dd" --quiet --set run.t_end=200 --method dense
paste -d, "$d/od/history.csv" "$d/dd/history.csv" | awk -F, 'NR==1{n=NF/2; for(i=1;i<=n;i++) h[$i]=i; next}
  { for (j = 0; j < 3; j++) { k = j==0 ? "length" : j==1 ? "tip_y" : "thrust"; x=$h[k]-$(n+h[k]); if(x<0)x=-x; if(x>m[j])m[j]=x } }
  END { printf "order-n against dense under control, 200 s: length %.1e m, tip_y %.1e m, thrust %.1e N\n", m[0], m[1], m[2];
        if (m[0] > 1e-6 || m[1] > 1e-6 || m[2] > 1e-7) { print "FAIL: order-n and dense runs differ"; exit 1 } }'
