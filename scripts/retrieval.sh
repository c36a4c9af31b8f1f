#!/bin/sh
# The controlled tether retrieval beside the open-loop one:
#
#   scripts/retrieval.sh [--bin BOOMDYN] [--out DIR]
#
# runs cases/tether_retrieval.yaml (the paper's Fig. 7 run, open loop: it
# fails at 135 m, exit 1, as it should) and cases/tether_retrieval_controlled.yaml
# into DIR/open and DIR/controlled (default out/retrieval), prints the
# comparison and draws DIR/retrieval.png: length, tip deflection over length,
# and the controlled run's thrust and l'' against time.
set -eu
me=retrieval.sh
die() { echo "$me: $*" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
. "$here/bdlib.sh" # find_bin, case_of
bin=$(find_bin) out=out/retrieval
while [ $# -gt 0 ]; do
  case $1 in
    --bin) [ $# -ge 2 ] || die "--bin needs a path"; bin=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
[ -x "$bin" ] || die "$bin not found (make builds it)"
command -v gnuplot >/dev/null 2>&1 || die "gnuplot not found: run scripts/deps.sh (Debian package gnuplot-nox)"
mkdir -p "$out"
"$bin" run "$(case_of tether_retrieval.yaml)" -o "$out/open" --quiet 2>/dev/null || true # fails at 135 m: expected
"$bin" run "$(case_of tether_retrieval_controlled.yaml)" -o "$out/controlled" --quiet
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# t, length, tip deflection / length (%), thrust, l''
for k in open controlled; do
  awk -F, 'NR==1{for(i=1;i<=NF;i++) h[$i]=i; next}
    {printf "%s %s %s %s %s\n", $1, $h["length"], 100*$h["tip_deflection"]/$h["length"],
       ("thrust" in h) ? $h["thrust"] : "NaN", $h["length_accel"]}' "$out/$k/history.csv" > "$tmp/$k.dat"
done
awk 'NR==1{l0=$2} {l=$2; t=$1; if($3>w)w=$3} END{printf "open loop:   %7.1f s, %6.2f m retrieved, tip deflection up to %5.1f%% of the length (then the remap fails)\n", t, l0-l, w}' "$tmp/open.dat"
awk 'NR==1{l0=$2} {if($2<lm||NR==1)lm=$2; t=$1; if($3>w)w=$3; if($4>f)f=$4} END{printf "controlled:  %7.1f s, %6.2f m retrieved, tip deflection up to %5.1f%% of the length, thrust up to %.3f N\n", t, l0-lm, w, f}' "$tmp/controlled.dat"
cat > "$tmp/r.gp" <<GP
set terminal pngcairo size 1200,1000 noenhanced font "DejaVu Sans,13" linewidth 1.5
set output "$out/retrieval.png"
set grid lc rgb "#e4e4e4"
set tics out nomirror
set key opaque box lc rgb "#c8c8c8"
set multiplot layout 3,1 title "Tether retrieval (Fig. 7's tether): open loop against rate law + tip thruster" font ",15"
set xrange [0:*]
set ylabel "length (m)"
plot "$tmp/open.dat" u 1:2 w l lw 2 lc rgb "#c0392b" t "open loop, Eq. 21 at 0.13333 m/s (fails at 135 m)", \
     "$tmp/controlled.dat" u 1:2 w l lw 2 lc rgb "#1f618d" t "feedback: rate law at 0.08 m/s, tip thruster"
set ylabel "tip deflection / length (%)"
set logscale y
set format y "%g"
plot "$tmp/open.dat" u 1:(\$3 > 0 ? \$3 : 1/0) w l lw 2 lc rgb "#c0392b" t "open loop", \
     "$tmp/controlled.dat" u 1:(\$3 > 0 ? \$3 : 1/0) w l lw 2 lc rgb "#1f618d" t "feedback", 10 w l dt 2 lc rgb "#555555" t "10%"
unset logscale y
set format y "%g"
set ylabel "thrust (N)"
set y2label "l'' (mm/s^2)"
set y2tics
set xlabel "t (s)"
plot "$tmp/controlled.dat" u 1:4 w l lw 2 lc rgb "#1f618d" t "thrust |F|", \
     "$tmp/controlled.dat" u 1:(1000*\$5) axes x1y2 w l lw 1.5 lc rgb "#7d3c98" t "l''"
unset multiplot
GP
gnuplot "$tmp/r.gp" || { echo "$me: gnuplot failed" >&2; exit 1; }
echo "$out/retrieval.png"
