#!/bin/sh
# make bench, part 5: work-precision of each solver on the two WISP
# cases.  For each solver, tolerance and link length L it runs bench_solvers
# (one process per row, rows one after another: wall times are comparable
# within one run of this script only, and are noisy on a shared machine) and
# prints the tip deflection at the paper's read-off length (130.5 m extruding,
# 133 m retracting, at the exact instant), the wall time, the steps, and the
# error against the converged values below.
#
# The converged values are the lumped model's, from the reference runs in the
# docs/validation.md (Convergence): Adams at rtol = atol = 1e-8, L = 5 .. 0.625 m, read off
# at the exact instant by bench_solvers.  The error is therefore solver error
# plus discretization error, against the converged beam, not against the same
# L at a tight tolerance.
#
#   bench/workprec.sh BUILD [LEVELS]     (default LEVELS "5 2.5 1.25 0.625")
# Writes BUILD/workprec.csv and BUILD/workprec.png.  At L < 1.25 m only the
# rows that take seconds run (bdf2-pgmres 1e-3, ESDIRK3(2) 1e-3 and 1e-4); the
# others take minutes each and run with BENCH_LONG=1.  Measured: about 15
# minutes for the default set on this machine under load.
set -eu
B=${1:-build}
LEVELS=${2:-"5 2.5 1.25 0.625"}
REF_EXT=${REF_EXT:--16.344}
REF_RET=${REF_RET:-25.618}
out="$B/workprec.csv"
echo "case,solver,rtol,L,tip_y,wall_s,steps,error_rel" > "$out.tmp"
row() { # case readoff ref solver rtol L
  line=$("$B/bench_solvers" "cases/wisp_$1.yaml" "$2" "$4" "$5" --set beam.segment_length="$6" 2>/dev/null | tail -1) || true
  echo "$line" | awk -v c="$1" -v s="$4" -v r="$5" -v L="$6" -v ref="$3" '
    { tip=$7; wall=$9; steps=$12; fail=($0 ~ /FAILED/) || tip == ""
      d = tip - ref; if (d < 0) d = -d; a = ref < 0 ? -ref : ref
      e = fail ? "nan" : sprintf("%.3e", d / a)
      printf "%s,%s,%s,%s,%s,%s,%s,%s\n", c, s, r, L, fail ? "nan" : tip, wall, steps, e }'
}
for c in "extrusion 130.5 $REF_EXT" "retraction 133 $REF_RET"; do
  set -- $c
  for L in $LEVELS; do
    for st in "adams 1e-8" "adams 1e-5" "bdf5-pgmres 1e-6" "bdf2-pgmres 1e-3" "bdf2-pgmres 1e-4" \
              "ark-esdirk324 1e-3" "ark-esdirk324 1e-4" "ark-esdirk436 1e-4"; do
      set -- $c $st
      # rows that take minutes each (measured): only with BENCH_LONG=1
      if [ "${BENCH_LONG:-0}" != 1 ] && awk -v L="$L" 'BEGIN{exit !(L < 1.25)}'; then
        case "$4 $5" in "ark-esdirk324 1e-3"|"ark-esdirk324 1e-4"|"bdf2-pgmres 1e-3") ;; *) continue ;; esac
      fi
      row "$1" "$2" "$3" "$4" "$5" "$L" | tee -a "$out.tmp"
    done
  done
done
mv "$out.tmp" "$out"
if command -v gnuplot >/dev/null 2>&1; then
  gnuplot <<EOF
set terminal pngcairo size 1100,450 font ',9'
set output '$B/workprec.png'
set datafile separator ','
set logscale xy; set grid; set key outside right
set xlabel 'wall time (s)'; set ylabel '|tip deflection - converged| / converged'
set multiplot layout 1,2
do for [c in "extrusion retraction"] {
  set title sprintf('WISP %s: work against error (each point: one L, one tolerance)', c)
  plot for [s in "adams bdf5-pgmres bdf2-pgmres ark-esdirk324 ark-esdirk436"] '$out' \
    using (strcol(1) eq c && strcol(2) eq s ? \$6 : 1/0):(\$8 > 0 ? \$8 : 1/0) with points pt 7 title s
}
unset multiplot
EOF
fi
echo "wrote $out and $B/workprec.png"
