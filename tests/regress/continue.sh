#!/bin/sh
# boomdyn continue DIR: a run goes on in its own folder.  (1) The spun-up
# cantilever run to 8 s and continued to 20 s has the rows of the run to
# 20 s, to within that run's own solver error (its difference from a run at
# 100 times tighter tolerances), maxima over the whole run (the tip's from
# the first segment, the axial force's from the second), the counts of both
# and a segments.csv with both.  (2) A WISP extrusion killed with kill -9
# goes on from its last checkpoint: the same rows and events as the run that
# was not killed, each once.  (3) A folder with no run, and an end time not
# beyond the restart, are refused with exit 2.  (4) A free base continued
# mid-deployment, spatial and planar (below).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
c=cases/spinup_cantilever.yaml
"$BD" run $c -o "$d/full" --quiet
"$BD" run $c -o "$d/tight" --quiet --set run.rtol=1e-10 --set run.atol=1e-12
"$BD" run $c -o "$d/seg" --quiet --set run.t_end=8
"$BD" continue "$d/seg" --t-end 20 --quiet
python3 - "$d" <<'PY'
import csv, json, sys
d = sys.argv[1]
rows = {k: list(csv.DictReader(open(f"{d}/{k}/history.csv"))) for k in ("full", "tight", "seg")}
assert len(rows["seg"]) == len(rows["full"]), (len(rows["seg"]), len(rows["full"]))
ts = [float(r["t"]) for r in rows["seg"]]
assert all(b > a for a, b in zip(ts, ts[1:])), "times not increasing"
def dev(a, b, k): return max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b))
for k in ("tip_y", "root_moment", "axial_force", "work_in"):
    e, own = dev(rows["seg"], rows["full"], k), dev(rows["full"], rows["tight"], k)
    assert e <= 3 * own + 1e-12, f"{k}: continued vs uninterrupted {e:.3g}, the run's own solver error {own:.3g}"
    print(f"ok  {k}: continued run within {e:.2g} of the uninterrupted one (its solver error {own:.2g})")
s, f = (json.load(open(f"{d}/{k}/summary.json")) for k in ("seg", "full"))
assert s["segments"] == 2 and s["t_start"] == f["t_start"] and s["exit"] == "completed", s
for k in ("max_tip_deflection", "max_axial_force"):
    assert abs(s[k]["t"] - f[k]["t"]) < 1e-2 and abs(s[k]["value"] / f[k]["value"] - 1) < 1e-5, (k, s[k], f[k])
assert s["max_tip_deflection"]["t"] < 8 < s["max_axial_force"]["t"]
assert abs(s["energy_initial"] - f["energy_initial"]) < 1e-9 * abs(f["energy_initial"]) + 1e-12
assert s["energy_balance_rel"] < 1e-6, s["energy_balance_rel"]
seg = list(csv.DictReader(open(f"{d}/seg/segments.csv")))
assert [r["segment"] for r in seg] == ["1", "2"] and seg[1]["t_start"] == "8" and seg[1]["t_end"] == "20", seg
print(f"ok  maxima over both segments (tip at {s['max_tip_deflection']['t']:.3f} s, axial force at "
      f"{s['max_axial_force']['t']:.3f} s), energy balance {s['energy_balance_rel']:.2g}, segments.csv")
PY
# (2) killed, then continued from the checkpoint
w=cases/wisp_extrusion_converged.yaml
ws="--set run.vtk_interval=10 --set run.output_interval=0.5"
# shellcheck disable=SC2086
"$BD" run $w -o "$d/wfull" --quiet $ws
t0=$(date +%s.%N)
# shellcheck disable=SC2086
"$BD" run $w -o "$d/wk" --quiet $ws --set run.checkpoint_interval=0.02 &
pid=$!
span=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{print b-a}')
while kill -0 $pid 2> /dev/null && ! grep -qs '"t_reached": [3-9][0-9][0-9]' "$d/wk/summary.json"; do sleep 0.02; done
kill -9 $pid 2> /dev/null || true
wait $pid 2> /dev/null || true
grep -q '"exit": "running"' "$d/wk/summary.json" || fail "the run was not killed mid-way (it ended first)"
tk=$(sed -n 's/.*"t_reached": \([^,]*\),*/\1/p' "$d/wk/summary.json")
"$BD" continue "$d/wk" --quiet
python3 - "$d" "$tk" <<'PY'
import csv, json, sys
d, tk = sys.argv[1], float(sys.argv[2])
for f in ("history.csv", "events.csv"):
    a = list(csv.DictReader(open(f"{d}/wk/{f}"))); b = list(csv.DictReader(open(f"{d}/wfull/{f}")))
    assert len(a) == len(b), f"{f}: {len(a)} rows continued, {len(b)} in the run not killed"
    ts = [float(r["t"]) for r in a]
    assert all(y >= x for x, y in zip(ts, ts[1:])), f"{f}: times go back"
    assert [r["kind"] for r in a] == [r["kind"] for r in b] if f == "events.csv" else True
e = max(abs(float(x["tip_y"]) - float(y["tip_y"])) for x, y in zip(
    csv.DictReader(open(f"{d}/wk/history.csv")), csv.DictReader(open(f"{d}/wfull/history.csv"))))
s = json.load(open(f"{d}/wk/summary.json"))
assert s["exit"] == "completed" and s["segments"] == 2, s["exit"]
seg = list(csv.DictReader(open(f"{d}/wk/segments.csv")))
assert seg[0]["exit"].startswith("killed"), seg
print(f"ok  killed at its checkpoint t = {tk:g} s, continued: every row and event once, tip within {e:.2g} m")
PY
# (3) refusals
mkdir "$d/empty"
rc=0; "$BD" continue "$d/empty" 2> "$d/e" || rc=$?
[ $rc -eq 2 ] || fail "continue in a folder with no run: exit $rc: $(cat "$d/e")"
rc=0; "$BD" continue "$d/seg" --t-end 20 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q "give --t-end" "$d/e" || fail "continue to the end it has: exit $rc: $(cat "$d/e")"
echo "ok  a folder with no run, and an end time not beyond the restart, are refused (exit 2)"
# (4) a free base (base.dynamics: free): restart.yaml carries B's state
# (base.initial.state) and summary.json what the momentum drifts and the event
# maxima count from.  The CubeSat's boom, spatial and planar, stopped at 25 s
# mid-deployment and continued to 50 s: the rows of the uninterrupted run to
# within 3 times that run's own solver error (its difference from a run at
# 100 times tighter tolerances), the first row's momenta, drifts and event
# maxima over the whole run.
c=cases/smallsat_boom.yaml
for v in spatial planar; do
  if [ $v = spatial ]; then o=""; else o="--set beam.model=planar"; fi
  # shellcheck disable=SC2086
  "$BD" run $c $o -o "$d/fb_$v" --quiet --set run.t_end=50
  # shellcheck disable=SC2086
  "$BD" run $c $o -o "$d/fbt_$v" --quiet --set run.t_end=50 --set run.rtol=1e-12 --set run.atol=1e-14
  # shellcheck disable=SC2086
  "$BD" run $c $o -o "$d/fbs_$v" --quiet --set run.t_end=25
  grep -q '^  initial: {state: \[' "$d/fbs_$v/restart.yaml" || fail "$v free base: restart.yaml has no base.initial.state"
  grep -q 'omega' "$d/fbs_$v/restart.yaml" && fail "$v free base: restart.yaml keeps base.initial.omega beside the state"
  "$BD" continue "$d/fbs_$v" --t-end 50 --quiet
  python3 - "$d" "$v" <<'PY'
import csv, json, sys
d, v = sys.argv[1:]
R = {k: list(csv.DictReader(open(f"{d}/{k}_{v}/history.csv"))) for k in ("fb", "fbt", "fbs")}
assert len(R["fbs"]) == len(R["fb"]), (len(R["fbs"]), len(R["fb"]))
assert [r["t"] for r in R["fbs"]] == [r["t"] for r in R["fb"]], "the continued run's times differ"
def dev(a, b, k): return max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b))
base = ("base_q1", "base_q2", "base_q3", "base_wx", "base_wz", "base_x") if v == "spatial" else ("base_angle", "base_rate", "base_x")
for k in ("tip_y",) + base:
    e, own = dev(R["fbs"], R["fb"], k), dev(R["fb"], R["fbt"], k)
    assert e <= 3 * own + 1e-14, f"{v} {k}: continued vs uninterrupted {e:.3g}, the run's own solver error {own:.3g}"
    print(f"ok  {v} free base {k}: continued within {e:.2g} of the uninterrupted run (its solver error {own:.2g})")
s, f = (json.load(open(f"{d}/{k}_{v}/summary.json"))["free_base"] for k in ("fbs", "fb"))
assert s["angmom_initial"] == f["angmom_initial"] and s["momentum_initial"] == f["momentum_initial"], (s, f)
assert s["spin_rpm_initial"] == f["spin_rpm_initial"]
for k in ("angmom_drift_rel", "momentum_drift_rel"):
    assert s[k] >= f[k] * 0.3 and s[k] < 1e-8, (k, s[k], f[k])  # the first segment's deviations are kept
for k in ("event_max_dv", "event_max_dw", "angle_final"):
    assert abs(s[k] - f[k]) <= 1e-6 * abs(f[k]) + 1e-12, (k, s[k], f[k])
own = dev(R["fb"], R["fbt"], "spin_rpm")  # near zero at the end: to the solver error
assert abs(s["spin_rpm_final"] - f["spin_rpm_final"]) <= 3 * own + 1e-14, (s["spin_rpm_final"], f["spin_rpm_final"], own)
print(f"ok  {v} free base: drifts {s['angmom_drift_rel']:.2g} (H) "
      f"{s['momentum_drift_rel']:.2g} (p) over both segments, angle {s['angle_final']:.6g} rad")
PY
done
# base.initial.state beside omega, or of the wrong length: exit 2 naming the key
rc=0; "$BD" check $c --set 'base.initial={state: [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], omega: [0, 0, 1]}' 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q 'base.initial.state: expected either' "$d/e" || fail "state beside omega: exit $rc: $(cat "$d/e")"
rc=0; "$BD" check $c --set 'base.initial={state: [1, 0, 0, 0, 0, 0]}' 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q 'expected a list of 13 numbers' "$d/e" || fail "a 6-number state of a spatial base: exit $rc: $(cat "$d/e")"
rc=0; "$BD" check cases/spinning_wire_booms.yaml --set 'base.initial={state: [1, 0, 0, 0, 0, 0]}' 2> "$d/e" || rc=$?
[ $rc -eq 2 ] && grep -q 'not to a tree of booms' "$d/e" || fail "base.initial.state of a tree: exit $rc: $(cat "$d/e")"
echo "ok  base.initial.state beside omega, of the wrong length, or of a tree, is refused (exit 2)"
echo "continue: OK"
