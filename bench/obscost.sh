#!/bin/sh
# The cost of the observation (docs/performance.md: at most 15% of a run
# is the goal): a run under callgrind, and
# the share of its instructions (inclusive Ir, bd_run = 100%) that go to
#   step    bd_sim_sample: the loads at every step end, the peaks with their
#           ring and Brent refinement (the passes it makes of its own);
#   energy  bd_power in the right-hand side (the work and dissipation rates
#           the solver integrates; its calls from the ring's y' are in step)
#           and bd_sim_energy (the jumps at events);
#   rows    bd_sim_output_row less the files it writes: the full observation
#           of each output row (kinematics, energies, a pass for the loads),
#           energy balance, spans, references;
#   writes  the files of the rows (history.csv, shapes, frequencies, VTK).
# per step = step + energy (what every solver step costs); with rows = per
# step + rows (it grows with the output rate).  Instruction counts, not time:
# the same on a loaded machine.
#
#   bench/obscost.sh BOOMDYN CASE [--set key=value ...]
#   bench/obscost.sh BOOMDYN        the cases of docs/performance.md (Cost of
#                                   the observation), the controlled one also
#                                   with the tension law and with the plugin
# prints one line a case: Ir of the run, the four shares, per step, with rows.
set -eu
BD=$1
if [ $# -eq 1 ]; then
  d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
  C=cases/tether_retrieval_controlled.yaml
  # the tension law (a retrieval that holds the commanded tension), and the
  # sample plugin of examples/ (tests/regress/control.sh)
  sed -e 's/^    type: rate/    type: tension/' -e 's/^    length_gain: 0.01 .*/    length_gain: 0.02/' \
      -e 's/^    rate_gain: 0.05 .*/    rate_gain: 3/' -e '/accel_limit: 0.002/d' $C > "$d/tension.yaml"
  sed -e '/^control:/,/^run:/{/^run:/!d}' -e "s|^run:|control:\n  plugin:\n    path: $(cd "$(dirname "$BD")" && pwd)/examples/libretrieval.so\n    symbol: retrieval_control\n    params: [47.5, 0.01, 0.05, 0.08, 0.002, 0.05, 2.0, 0.5]\nrun:|" \
      $C > "$d/plugin.yaml"
  for c in cases/wisp_extrusion.yaml cases/wisp_extrusion_converged.yaml cases/wisp_retraction_converged.yaml $C \
           "$d/tension.yaml" "$d/plugin.yaml"; do
    "$0" "$BD" "$c"
  done
  exit 0
fi
C=$2; shift 2
d=$(mktemp -d); [ -n "${KEEP:-}" ] || trap 'rm -rf "$d"' EXIT; [ -z "${KEEP:-}" ] || echo "$d" >&2
valgrind --tool=callgrind --callgrind-out-file="$d/cg.out" "$BD" run "$C" -o "$d/o" --force --quiet --allow-plugin "$@" \
  >/dev/null 2>"$d/vg.err" || { cat "$d/vg.err" >&2; exit 1; }
callgrind_annotate --tree=caller --inclusive=yes --threshold=100 "$d/cg.out" 2>/dev/null > "$d/tree"
# the inclusive cost of F, and of F when called from G (caller tree)
awk -v name="$(basename "$C" .yaml)${*:+ $*}" '
  function num(s) { gsub(/,/, "", s); return s + 0 }
  function fn(s) { sub(/ \[.*/, "", s); sub(/ \([0-9,]*x\)$/, "", s); sub(/.*:/, "", s); return s }
  /^ *[0-9,]+ \([ 0-9.]+%\)  < / { s = $0; sub(/.*  < /, "", s); nc++; cn[nc] = fn(s); cv[nc] = num($1); next }
  /^ *[0-9,]+ \([ 0-9.]+%\)  \* / { s = $0; sub(/.*  \* /, "", s); f = fn(s)
    # annotate may list a function twice (its file by two paths): keep one
    if (num($1) > incl[f]) {
      incl[f] = num($1)
      for (i = 1; i <= nc; i++) from[f, cn[i]] = 0
      for (i = 1; i <= nc; i++) from[f, cn[i]] += cv[i]
    }
    nc = 0; next }
  /^$/ { nc = 0 }
  END {
    T = incl["bd_run"]
    ring = from["bd_sim_rhs", "ring_yd.part.0"] + from["bd_sim_rhs", "ring_yd"]
    rhs = incl["bd_sim_rhs"]
    step = incl["bd_sim_sample"]
    energy = incl["bd_power"] * (rhs > 0 ? 1 - ring / rhs : 1) + incl["bd_sim_energy"]
    w = from["bd_output_row", "bd_sim_output_row"] + from["bd_output_shape", "bd_sim_output_row"] + \
        from["bd_output_vtk", "bd_sim_output_row"] + from["bd_output_frequencies", "bd_sim_output_row"]
    rows = incl["bd_sim_output_row"] - w
    printf "%s: Ir %.0f; step %.1f%%, energy %.1f%%, rows %.1f%%, writes %.1f%%; per step %.1f%%, with rows %.1f%%\n",
      name, T, 100 * step / T, 100 * energy / T, 100 * rows / T, 100 * w / T, 100 * (step + energy) / T,
      100 * (step + energy + rows) / T }' "$d/tree"
