#!/usr/bin/env bash
# make bench, part 6: time to accuracy.  For each case a handful of runs
# (model, link length, solver, tolerance), each a `boomdyn run` as a user
# types it, timed as a whole process (start-up and files included): the
# best of REPS wall times for runs under 2 s (one run above), and the CPU
# time (user + system) of that run.  Each run's headline quantities are
# compared with a reference refined or extrapolated over the link length
# (never the same L at a tighter tolerance):
#
#   cantilever  spin-up cantilever, fixed length: the largest tip deflection
#               (0.5738 m at t = 6.76 s) and tip_y at t = 15 s (1.3 mm: the
#               spin-up is over and the beam nearly straight).  Reference
#               computed here: `boomdyn converge` at 40, 80, 160 links,
#               bdf2-pgmres at rtol 1e-10, Richardson with the observed order.
#   extrusion   WISP extrusion: tip y at 130.5 m, the largest root moment.
#   retraction  WISP retraction: tip y at 133 m.
#   tether      controlled tether retrieval: the largest tension at the reel
#               (max_axial_force: what sizes the reel and the tether) and the
#               largest tip excursion (max_tip_deflection).
# The references of the last three take 10 min to an hour: constants here,
# each from the command in ref_long with its date; `bench/timeacc.sh BUILD
# --reference` runs those commands again and prints the values.
#
#   bench/timeacc.sh BUILD [--reference]
# Writes BUILD/timeacc/timeacc.csv (every run) and BUILD/timeacc/table.md
# (each quantity and target 1%, 0.1%: the fastest run within it).
set -euo pipefail
B=${1:-build}
BD=$B/boomdyn
out=$B/timeacc
REPS=${TIMEACC_REPS:-5}
mkdir -p "$out/runs"
export BOOMDYN_BIN=$BD

# reference of quantity Q from a converge study: the extrapolated value
# and as its uncertainty the larger of the study's discretization estimate
# and the solver error at the finest level (its rtol / 10 run)
conv_ref() {
  awk -F, -v q="$2" '$1 == q { v = $5; e = $6; if ($8 != "") s = $8 }
    END { print v, (s + 0 > e + 0 ? s : e) }' "$1/converge.csv"
}

# ---- the long references (--reference) -------------------------------------
# Each a converge study of the default model (distributed mass, smooth root)
# at three link lengths; the solver's error at the finest level is the
# study's own (its rtol / 10 run).
ref_long() {
  local R=$out/ref D=(--set beam.mass_model=distributed --set beam.root_segment=smooth --set run.vtk_interval=0)
  mkdir -p "$R"
  # the extrusion: the converged case's bdf2-pgmres at rtol 1e-7, rows every
  # 0.1 s; the retraction and the tether: Adams at the cases' rtol (1e-11,
  # 1e-10), rows every 1 s (the linear read-off between rows: 1e-4 m).
  ./scripts/converge cases/wisp_extrusion_converged.yaml --levels 3 -j 1 -o "$R/extrusion" "${D[@]}" \
    --set beam.segment_length=1.25
  # (at 0.625 m the run stops on run.max_steps at t = 731.8 s, after the stop
  # at speed and long after its read-off: converge says so and goes on)
  ./scripts/converge cases/wisp_retraction.yaml --levels 3 -j 1 -o "$R/retraction" "${D[@]}" \
    --set beam.segment_length=2.5 || true
  ./scripts/converge cases/tether_retrieval_controlled.yaml --levels 3 -j 1 -o "$R/tether" "${D[@]}" \
    --set beam.segment_length=1.25
  echo "REF_EXT_TIP=\"$(conv_ref "$R/extrusion" tip_y_at_length_130.5)\""
  echo "REF_EXT_MOMENT=\"$(conv_ref "$R/extrusion" max_root_moment)\""
  echo "REF_RET_TIP=\"$(conv_ref "$R/retraction" tip_y_at_length_133)\""
  echo "REF_TETHER_T=\"$(conv_ref "$R/tether" max_axial_force)\""
  echo "REF_TETHER_TIP=\"$(conv_ref "$R/tether" max_tip_deflection)\""
}
if [ "${2:-}" = --reference ]; then ref_long; exit 0; fi

# ---- the references --------------------------------------------------------
# "value uncertainty".  Cantilever: computed now (about 20 s).  The others:
# from ref_long, run on 2026-12-18 (see docs/performance.md, Time to
# accuracy); override with REF_... in the environment.
echo "timeacc: reference of the cantilever (boomdyn converge, 40-160 links)" >&2
./scripts/converge cases/spinup_cantilever.yaml --levels 3 -j 2 -o "$out/ref_cantilever" \
  --set beam.links=40 --set beam.segment_length=0.25 --set run.solver=bdf2-pgmres \
  --set run.rtol=1e-10 --set run.atol=1e-12 --set run.output_interval=1 --set run.vtk_interval=0 \
  > "$out/ref_cantilever.txt" 2> "$out/ref_cantilever.log"
REF_CANT_MAX=$(conv_ref "$out/ref_cantilever" max_tip_deflection)
REF_CANT_T15=$(conv_ref "$out/ref_cantilever" tip_y_at_time_15)
# ref_long's studies, run on 2026-12-18 (their levels one by one; the
# rtol / 10 runs of the WISP studies not run, as they take an hour here):
#   extrusion tip y at 130.5 m, L = 1.25, 0.625, 0.3125 m: -16.33970,
#     -16.35602, -16.35829 m, order 2.85; uncertainty: the study's 3.7e-4
#     m, above the solver error at 0.625 m against Adams at rtol 1e-10
#     (-16.35588 m: 1.4e-4 m);
#   extrusion largest root moment: 19.2765, 19.0310, 19.0009 N m, order
#     3.03; uncertainty: the solver error at 0.625 m against Adams at rtol
#     1e-10 (19.0688 N m: 0.038 N m), above the study's 0.0042 N m;
#   retraction tip y at 133 m, L = 2.5, 1.25, 0.625 m: 25.56201, 25.61892,
#     25.63748 m, order 1.62 (the 0.625 m run stops at t = 731.8 s, after
#     the stop at speed, on run.max_steps: after its read-off);
#     with the retraction law (docs/theory.md 5.4), at rtol 1e-8: 25.5913,
#     25.6333, 25.6424 m, order 2.2, Richardson 25.6449 m: inside +- 0.009;
#   tether, L = 1.25, 0.625, 0.3125 m: largest tension 1.39138, 1.39135,
#     1.39156 N (not asymptotic: the finest, +- the largest difference);
#     largest tip excursion 1.78881, 1.72622, 1.68897 m, order 0.75.
REF_EXT_TIP=${REF_EXT_TIP:-"-16.35866 0.00037"}
REF_EXT_MOMENT=${REF_EXT_MOMENT:-"18.99669 0.038"}
REF_RET_TIP=${REF_RET_TIP:-"25.64647 0.00899"}
REF_TETHER_T=${REF_TETHER_T:-"1.391561 0.000208"}
REF_TETHER_TIP=${REF_TETHER_TIP:-"1.6342 0.0548"}

# ---- one timed run -----------------------------------------------------------
# timed DIR CASE [--set ...]: sets $wall, $cpu (s): the fastest of the repeats
TIMEFORMAT='%3R %3U %3S'
timed() {
  local d=$1 case=$2 t w r=0
  shift 2
  wall=""; cpu=""
  rm -rf "$d" "$d.log"
  while :; do
    t=$( { time "$BD" run "$case" "$@" -o "$d" --quiet 2>>"$d.log" >/dev/null; } 2>&1 ) || { wall=nan; cpu=nan; return 0; }
    w=${t%% *}
    if [ -z "$wall" ] || awk -v a="$w" -v b="$wall" 'BEGIN{exit !(a < b)}'; then
      wall=$w; cpu=$(echo "$t" | awk '{printf "%.3f", $2 + $3}')
    fi
    r=$((r + 1))
    [ $r -lt "$REPS" ] && awk -v w="$w" 'BEGIN{exit !(w < 2)}' || break
  done
}
# summary.json: the value of a maximum, a string
sj() { sed -n 's/^ *"'"$2"'": {"value": \([^,}]*\).*/\1/p' "$1/summary.json"; }
sjs() { sed -n 's/^ *"'"$2"'": "\([^"]*\)".*/\1/p' "$1/summary.json"; }
at() { # DIR KEY X: tip_y where column KEY first crosses X (linear between rows)
  awk -F, -v key="$2" -v x="$3" '
    NR==1 { for (i=1;i<=NF;i++) { if ($i==key) k=i; if ($i=="tip_y") c=i }; next }
    $1 == x && key == "t" { print $c; found=1; exit }
    { if (NR>2 && (pk-x)*($k-x) <= 0 && pk != $k) { f=(x-pk)/($k-pk); printf "%.10g\n", pc+f*($c-pc); found=1; exit }
      pk=$k; pc=$c }
    END { if (!found) print "nan" }' "$1/history.csv"
}

csv=$out/timeacc.csv
echo "case,quantity,model,root,L,links,solver,rtol,atol,rows_s,wall_s,cpu_s,value,reference,ref_uncertainty,error_rel,defaults" > "$csv.tmp"

# cand KIND CASE MODEL ROOT L LINKS SOLVER RTOL ATOL ROWS: one run; "default"
# (or "-" for LINKS) leaves the case's value (for the cantilever: the
# built-in default).  One csv row per headline quantity of KIND.
n=0
cand() {
  local kind=$1 case=$2 model=$3 root=$4 L=$5 links=$6 solver=$7 rtol=$8 atol=$9 rows=${10}
  local dflt=0 # the cantilever with the built-in defaults but the links
  [ "$case" = "$C" ] && [ "$model$root$solver$rtol$atol$rows" = defaultdefaultdefaultdefaultdefaultdefault ] && dflt=1
  local sets=(--set "beam.segment_length=$L" --set run.vtk_interval=0)
  [ "$model" = default ] || sets+=(--set "beam.mass_model=$model")
  [ "$root" = default ] || sets+=(--set "beam.root_segment=$root")
  [ "$links" = - ] || sets+=(--set "beam.links=$links")
  [ "$solver" = default ] || sets+=(--set "run.solver=$solver")
  [ "$rtol" = default ] || sets+=(--set "run.rtol=$rtol")
  [ "$atol" = default ] || sets+=(--set "run.atol=$atol")
  [ "$rows" = default ] || sets+=(--set "run.output_interval=$rows")
  n=$((n + 1))
  local d=$out/runs/$n-$kind
  timed "$d" "$case" "${sets[@]}"
  local slv=nan; [ -f "$d/summary.json" ] && slv=$(sjs "$d" solver)
  [ "$solver" = default ] && slv="$slv (auto)"
  # what the run was: the model and tolerances as boomdyn check reads them
  local chk
  chk=$("$BD" check "$case" "${sets[@]}")
  model=$(echo "$chk" | sed -n 's/^mass model: \([a-z]*\); root segment: \([a-z]*\).*/\1/p')
  root=$(echo "$chk" | sed -n 's/^mass model: \([a-z]*\); root segment: \([a-z]*\).*/\2/p')
  rtol=$(echo "$chk" | sed -n 's/^tolerances: rtol \([^ ]*\) atol .*/\1/p')
  atol=$(echo "$chk" | sed -n 's/^tolerances: rtol [^ ]* atol \([^ ]*\)$/\1/p')
  [ "$rows" = default ] && rows=$(sed -n 's/^ *output_interval: *\([^ #]*\).*/\1/p' "$case" | head -1) && rows=${rows:-1}
  grep -q '"exit": "completed"' "$d/summary.json" 2>/dev/null || { wall=nan; cpu=nan; }
  [ "$links" = - ] && links="<= $(awk -v L="$L" 'BEGIN{printf "%d", 150 / L + 0.5}')" # the WISP and tether cases: 150 m at most
  row() { # QUANTITY VALUE REF UNC
    awk -v v="$2" -v ref="$3" -v u="$4" -v w="$wall" 'BEGIN {
      if (v == "" || v == "nan" || w == "nan") print "nan"
      else { d = v - ref; printf "%.3e\n", (d < 0 ? -d : d) / (ref < 0 ? -ref : ref) } }' |
    { read -r e; echo "$kind,$1,$model,$root,$L,$links,$slv,$rtol,$atol,$rows,$wall,$cpu,$2,$3,$4,$e,$dflt"; } | tee -a "$csv.tmp" >&2
  }
  case $kind in
    cantilever) row max_tip_deflection "$(sj "$d" max_tip_deflection)" $REF_CANT_MAX
                row tip_y_at_15s "$(at "$d" t 15)" $REF_CANT_T15 ;;
    extrusion) row tip_y_at_130.5m "$(at "$d" length 130.5)" $REF_EXT_TIP
               row max_root_moment "$(sj "$d" max_root_moment)" $REF_EXT_MOMENT ;;
    retraction) row tip_y_at_133m "$(at "$d" length 133)" $REF_RET_TIP ;;
    tether) row max_axial_force "$(sj "$d" max_axial_force)" $REF_TETHER_T
            row max_tip_deflection "$(sj "$d" max_tip_deflection)" $REF_TETHER_TIP ;;
  esac
}

# ---- the runs ------------------------------------------------------------------
# The cantilever with the built-in defaults: the case without its rtol, atol
# and output_interval (they are the defaults 1e-8, 1e-10 and 1 s but for
# the rows, every 0.01 s in the case).
C=$out/spinup_defaults.yaml
sed -e '/^ *rtol:/d' -e '/^ *atol:/d' -e '/^ *output_interval:/d' cases/spinup_cantilever.yaml > "$C"
echo "timeacc: runs (best of $REPS walls below 2 s)" >&2
for N in 6 8 10 14 20 28 40; do
  cand cantilever "$C" default default "$(awk -v n=$N 'BEGIN{printf "%.17g", 10 / n}')" $N default default default default
done
cand cantilever cases/spinup_cantilever.yaml default default 0.5 20 default default default default # rows every 0.01 s
for t in "1e-5 1e-7" "1e-6 1e-8"; do
  for N in 10 20 28; do
    cand cantilever "$C" default default "$(awk -v n=$N 'BEGIN{printf "%.17g", 10 / n}')" $N default $t default
  done
done
for N in 40 80; do
  cand cantilever "$C" lumped paper "$(awk -v n=$N 'BEGIN{printf "%.17g", 10 / n}')" $N default default default default
done
# the WISP cases (the paper's model in the case files), rows every 1 s
E=cases/wisp_extrusion.yaml
cand extrusion $E default default 5 - default default default 1
cand extrusion $E distributed smooth 5 - default default default 1
cand extrusion $E distributed smooth 5 - bdf2-pgmres 1e-7 1e-7 1
cand extrusion $E distributed smooth 2.5 - bdf2-pgmres 1e-7 1e-7 1
cand extrusion $E distributed smooth 2.5 - bdf2-pgmres 1e-5 1e-5 1
cand extrusion $E distributed smooth 2.5 - esdirk3-pgmres 1e-5 1e-5 1
cand extrusion $E distributed smooth 1.25 - esdirk3-pgmres 1e-5 1e-5 1
cand extrusion $E distributed smooth 1.25 - bdf2-pgmres 1e-7 1e-7 1
cand extrusion $E distributed smooth 0.625 - bdf2-pgmres 1e-7 1e-7 1
R=cases/wisp_retraction.yaml
cand retraction $R default default 5 - default default default 1
cand retraction $R default default 2.5 - adams 1e-5 1e-5 1 # as wisp_retraction_converged.yaml
cand retraction $R distributed smooth 5 - default default default 1
cand retraction $R distributed smooth 5 - adams 1e-6 1e-6 1
cand retraction $R distributed smooth 2.5 - esdirk3-pgmres 1e-5 1e-5 1
cand retraction $R distributed smooth 1.25 - esdirk3-pgmres 1e-5 1e-5 1
T=cases/tether_retrieval_controlled.yaml
cand tether $T default default 5 - default default default default
cand tether $T distributed smooth 5 - default default default default
cand tether $T distributed smooth 5 - default 1e-6 1e-7 default
cand tether $T distributed smooth 5 - default 1e-5 1e-6 default
cand tether $T distributed smooth 2.5 - default 1e-6 1e-7 default
mv "$csv.tmp" "$csv"

# ---- the table ---------------------------------------------------------------
# For each quantity and target: the run of least CPU time within it (the
# wall time follows the machine's load: on 2 CPUs at load 8 it is 5-8x).  A
# target is decided only where the reference's uncertainty is at most half
# of it; else the row says so.
awk -F, -v date="$(date -u +%Y-%m-%d)" -v reps="$REPS" '
  NR == 1 { next }
  { k = $1 " " $2; if (!(k in seen)) { seen[k] = 1; keys[++nk] = k; ref[k] = $14; unc[k] = $15 }
    nr[k]++; R[k, nr[k]] = $0 }
  END {
    print "| case | quantity | reference | target | model (mass, root) | L (m), links | solver | rtol, atol | rows (s) | wall (s) | CPU (s) | error |"
    print "|---|---|---|---|---|---|---|---|---|---|---|---|"
    for (i = 1; i <= nk; i++) {
      k = keys[i]
      nd = 0
      for (j = 1; j <= nr[k]; j++) { split(R[k, j], f, ","); nd += f[17] }
      for (t = 1; t <= (nd ? 4 : 2); t++) {
        # targets 1%, 0.1%; then the same among the runs with the defaults
        tg = t % 2 ? 0.01 : 0.001; best = 0; bw = 1e30
        for (j = 1; j <= nr[k]; j++) {
          split(R[k, j], f, ",")
          if (t > 2 && !f[17]) continue
          if (f[16] != "nan" && f[16] + 0 <= tg && f[12] + 0 < bw) { bw = f[12] + 0; best = j }
        }
        split(k, kq, " "); r = ref[k] + 0; u = unc[k] + 0; ur = u / (r < 0 ? -r : r)
        head = sprintf("| %s | %s | %.6g +- %.2g | %g%%%s |", kq[1], kq[2], r, u, 100 * tg, t > 2 ? ", defaults" : "")
        if (ur > tg / 2) { printf "%s reference uncertain (%.2g%%): not decided | | | | | | | |\n", head, 100 * ur; continue }
        if (!best) { print head " not reached by these runs | | | | | | | |"; continue }
        split(R[k, best], f, ",")
        printf "%s %s, %s | %.4g, %s | %s | %s, %s | %s | %s | %s | %.2g%% |\n", head, f[3], f[4], f[5], f[6], f[7], f[8], f[9], f[10], f[11], f[12], 100 * f[16]
      }
    }
  }' "$csv" > "$out/table.md"
cat "$out/table.md"
echo "timeacc: wrote $csv and $out/table.md ($(date -u), load $(cut -d" " -f1-3 /proc/loadavg))" >&2
