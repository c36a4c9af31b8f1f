#!/bin/sh
# A case of several booms (beams:) through the command line, beyond the
# physics of wire_booms.sh:
#  - what a tree does not take is refused with exit 2 and why: --method
#    dense and modal, accel with a short state, modes, continue, a --set naming no boom, a
#    solver the tree's run has not (at run.solver);
#  - --set by a boom's name equals --set by its index (the same history);
#  - case.yaml, the case as run, reruns to the same history.csv, byte for byte;
#  - a tree whose retracting tether's remap cannot match (the paper's tether
#    retrieval as one of two booms) fails with exit 1, the time and the
#    reason, its files complete up to then;
#  - a spatial tree on a tumbling free base (a boom along b1, one along
#    (0, 0.6, 0.8) rolled by its normal): each tip starts at its exit plus
#    one segment along its direction, and H and p are kept to 1e-9 at rtol 1e-10;
#  - a stop signal ends the run at its next step: exit 128 + the signal,
#    complete files.
set -eu
. tests/regress/lib.sh
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
c=cases/spinning_wire_booms.yaml
refused() { # what, then the command
  _w=$1; shift
  set +e; "$@" > /dev/null 2> "$tmp/msg" < /dev/null; _rc=$?; set -e
  [ $_rc -eq 2 ] || fail "$_w: exit $_rc, expected 2: $(cat "$tmp/msg")"
  grep -q "$c" "$tmp/msg" || fail "$_w: the message does not name the case: $(cat "$tmp/msg")"
  echo "$_w -> $(cat "$tmp/msg")"
}
refused "run --method dense" "$BD" run "$c" -o "$tmp/x" --method dense
refused "run --method modal" "$BD" run "$c" -o "$tmp/x" --method modal
set +e; echo 0.1 | "$BD" accel "$c" > /dev/null 2> "$tmp/msg"; rc=$?; set -e
[ $rc -eq 2 ] || fail "accel with a short state: exit $rc, expected 2"
echo "accel with a short state -> $(cat "$tmp/msg")"
refused "modes" "$BD" modes "$c"
refused "--set beams.nosuch.rho" "$BD" check "$c" --set beams.nosuch.rho=1
refused "run.solver esdirk3-pgmres" "$BD" run "$c" -o "$tmp/x" --set run.solver=esdirk3-pgmres
grep -q 'run.solver: esdirk3-pgmres cannot run a tree' "$tmp/msg" || fail "the solver's refusal is not at run.solver"
rm -rf "$tmp/x" # claimed, then left empty: nothing ran

# by name and by index; the case as run reruns to the same rows
"$BD" run "$c" -o "$tmp/a" --quiet --set beams.y_minus.tip.mass=0.25 || fail "run by name"
"$BD" run "$c" -o "$tmp/b" --quiet --set 'beams[3].tip.mass=0.25' || fail "run by index"
cmp -s "$tmp/a/history.csv" "$tmp/b/history.csv" || fail "--set by name and by index differ"
"$BD" run "$tmp/a/case.yaml" -o "$tmp/c" --quiet || fail "rerun of case.yaml"
cmp -s "$tmp/a/history.csv" "$tmp/c/history.csv" || fail "case.yaml does not rerun to the same history.csv"
echo "--set by name = by index; case.yaml reruns byte for byte"
set +e; "$BD" continue "$tmp/a" > /dev/null 2> "$tmp/msg"; rc=$?; set -e
[ $rc -eq 2 ] && grep -q 'which is not continued' "$tmp/msg" || fail "continue of a tree's folder: exit $rc, expected 2: $(cat "$tmp/msg")"
echo "continue -> $(cat "$tmp/msg")"

# a failing boom
cat > "$tmp/fail.yaml" <<'EOF'
# the paper's tether retrieval (cases/tether_retrieval.yaml) as one boom of two
base: {rotation: {type: constant, omega: [0, 0, 0.0174533]}}
beams:
  - {name: tether, mass_model: lumped, root_segment: paper, segment_length: 5, rho: 0.3644, EI: 0,
     deployment: {law: eq21, mode: retract, start_length: 150, final_length: 5, v_max: 0.13333, t_max: 750}}
  - {name: stub, direction: [-1, 0, 0], segment_length: 1, rho: 0.1, EI: 1, links: 3}
run: {rtol: 1.0e-8, atol: 1.0e-9}
EOF
set +e; "$BD" run "$tmp/fail.yaml" -o "$tmp/f" --quiet 2> "$tmp/err"; rc=$?; set -e
[ $rc -eq 1 ] || fail "the failing tree: exit $rc, expected 1: $(cat "$tmp/err")"
grep -q 'run failed: t = .*boom tether.*remap cannot match' "$tmp/err" || fail "no time and reason: $(cat "$tmp/err")"
grep -q '"status": "failed"' "$tmp/f/summary.json" || fail "summary.json does not say failed"
ls -a "$tmp/f" | grep -q '\.tmp' && fail "temporary files left"
awk -F, 'NR == 1 { n = NF } NF != n { exit 1 }' "$tmp/f/history.csv" || fail "an incomplete row"
echo "failing tree -> exit 1: $(grep "run failed" "$tmp/err")"

# a spatial tree on a free, tumbling base: the booms where their exits and
# directions put them at the start, the system's H kept
cat > "$tmp/sp.yaml" <<'EOF'
base: {dynamics: free, mass: 20, inertia: [0.3, 0.4, 0.2], com: [0.02, -0.01, 0.03], initial: {omega: [0.05, 0.02, 0.1]}}
beams:
  - {name: a, model: spatial, exit: [0.1, 0, 0], direction: [1, 0, 0], segment_length: 0.5, rho: 0.05, EI: 100,
     tip: {mass: 0.1}, deployment: {law: profile, times: [0, 8], lengths: [0.5, 2], rates: [0, 0]}}
  - {name: b, model: spatial, exit: [0, 0, 0.15], direction: [0, 0.6, 0.8], normal: [1, 0, 0], segment_length: 0.5,
     rho: 0.05, EI: 100, deployment: {law: profile, times: [0, 8], lengths: [0.5, 1.5], rates: [0, 0]}}
run: {t_end: 10, output_interval: 0.1, rtol: 1e-10, atol: 1e-12}
EOF
"$BD" run "$tmp/sp.yaml" -o "$tmp/sp" --quiet || fail "the spatial tree did not run"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
  NR == 2 { printf "spatial tree at t = 0: tip a (%s, %s, %s), tip b (%s, %s, %s) m\n", $(h["a_tip_x"]), $(h["a_tip_y"]),
              $(h["a_tip_z"]), $(h["b_tip_x"]), $(h["b_tip_y"]), $(h["b_tip_z"])
            exit !($(h["a_tip_x"]) == 0.6 && $(h["a_tip_y"]) == 0 && $(h["a_tip_z"]) == 0 &&
                   $(h["b_tip_x"]) == 0 && $(h["b_tip_y"]) == 0.3 && $(h["b_tip_z"]) == 0.55) }' "$tmp/sp/history.csv" ||
  fail "the spatial booms do not start at exit + L direction"
hd=$(sed -n 's/.*"H_drift": \([^,]*\),.*/\1/p' "$tmp/sp/summary.json")
pd=$(sed -n 's/.*"p_drift": \([^,]*\),.*/\1/p' "$tmp/sp/summary.json")
# 1e-9 at rtol 1e-10 (through 5 link events and the profiles' ends at t = 8 s, where the
# cubic's l'' jumps: the last step into that corner must see its left-hand limit, or p
# jumps there by about 10 rtol: 3.1e-8 before that was fixed)
awk -v h="$hd" -v p="$pd" 'BEGIN { exit !(h != "" && p != "" && h < 1e-9 && p < 1e-9) }' ||
  fail "spatial tree: H drift $hd, p drift $pd (over 1e-9)"
echo "spatial tree: H drift $hd, p drift $pd"

# a stop signal
"$BD" run "$c" -o "$tmp/s" --quiet --set run.t_end=60000 2> "$tmp/serr" &
pid=$!
wait_rows "$tmp/s" $pid
kill -TERM $pid
set +e; wait $pid; rc=$?; set -e
[ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143: $(cat "$tmp/serr")"
grep -q 'interrupted by SIGTERM' "$tmp/serr" || fail "no interruption message: $(cat "$tmp/serr")"
[ -f "$tmp/s/history.csv" ] && [ -f "$tmp/s/summary.json" ] || fail "no files after the stop"
awk -F, 'NR == 1 { n = NF } NF != n { exit 1 }' "$tmp/s/history.csv" || fail "an incomplete row after the stop"
echo "SIGTERM -> exit 143: $(cat "$tmp/serr")"
