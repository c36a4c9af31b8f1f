#!/bin/sh
# The paper's Fig. 3 layout for the oscillating-base case: tip deflection
# (relative to the base, tip_y of history.csv) against time, the present
# theory (order-n chain) solid, the modal model of Ref. 10 dashed.
#
#   scripts/fig3.sh [--bin BOOMDYN] [--case CASE.yaml] [--out DIR]
#   scripts/fig3.sh --stats ORDERN_DIR MODAL_DIR
#
# The first form runs the case (default cases/oscillating_base.yaml) with
# --method ordern and --method modal into DIR/ordern and DIR/modal (default
# out/fig3), prints the comparison table and writes DIR/fig3.png, and
# DIR/fig3_frequency.png: the first natural frequency of each model along the
# run (`boomdyn modes --t`, every 0.05 s) against the 1 Hz of the base.
# --stats prints the table for two finished runs: per window, the tip
# amplitude of each (max |tip_y|); over the hold (after the extrusion stops),
# each run's mean frequency from its zero crossings, and its amplitude and
# phase lag at 1 Hz from a least-squares fit of a cos + b sin + c
# (= A cos(2 pi t - phi), phi = atan2(b, a)), and the modal response's lag
# behind the order-n one (negative: the modal response leads).
set -eu
me=fig3.sh
die() { echo "$me: $*" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
# the binary: the one that ran us, the source tree's build/, an installed
# PREFIX/bin beside PREFIX/share/boomdyn/scripts, or PATH
find_bin() {
  for c in "${BOOMDYN_BIN:-}" "$here/../build/boomdyn" "$here/../../../bin/boomdyn" "$(command -v boomdyn || true)"; do
    [ -n "$c" ] && [ -x "$c" ] && { echo "$c"; return; }
  done
  echo build/boomdyn
}
# a shipped case: ./cases/NAME, else the source tree's or the installed cases/
case_of() { for c in "cases/$1" "$here/../cases/$1"; do [ -f "$c" ] && { echo "$c"; return; }; done; echo "cases/$1"; }

stats() { # ORDERN_DIR MODAL_DIR
  for f in "$1/history.csv" "$2/history.csv"; do [ -f "$f" ] || die "$f not found"; done
  # the end of the extrusion: the first row at the final length
  tstop=$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="length") c=i; next} {l[NR]=$c; t[NR]=$1; n=NR}
    END{for(i=2;i<=n;i++) if(l[i]>=l[n]-1e-9){print t[i]; exit}}' "$1/history.csv")
  tend=$(awk -F, 'END{print $1}' "$1/history.csv")
  echo "extrusion ends at t = $tstop s; run ends at t = $tend s"
  printf "%-14s %12s %12s\n" "window (s)" "order-n (mm)" "modal (mm)"
  for w in "0 5" "5 10" "10 15" "15 $tstop" "$tstop $(awk -v a="$tstop" 'BEGIN{print a+5}')" "$(awk -v a="$tstop" 'BEGIN{print a+5}') $tend"; do
    set -- "$1" "$2" $w
    a=$(amax "$1/history.csv" "$3" "$4"); b=$(amax "$2/history.csv" "$3" "$4")
    printf "%-14s %12.3f %12.3f\n" "$3-$4" "$a" "$b"
    set -- "$1" "$2"
  done
  for k in 1 2; do
    eval "d=\${$k}"
    fit "$d/history.csv" "$tstop" "$tend"
  done | awk -v ts="$tstop" '{f[NR]=$1; A[NR]=$2; p[NR]=$3}
    END{printf "hold (t > %s s): order-n %.4f Hz, 1-Hz amplitude %.3f mm; modal %.4f Hz, %.3f mm; modal lags order-n by %+.0f deg\n",
        ts, f[1], A[1], f[2], A[2], (p[2]-p[1] > 180 ? p[2]-p[1]-360 : (p[2]-p[1] < -180 ? p[2]-p[1]+360 : p[2]-p[1]))}'
}
amax() { awk -F, -v t0="$2" -v t1="$3" 'NR==1{for(i=1;i<=NF;i++) if($i=="tip_y") c=i; next}
  $1>=t0 && $1<=t1 {v=$c<0?-$c:$c; if(v>m)m=v} END{printf "%.6f\n", 1000*m}' "$1"; }
# mean zero-crossing frequency; amplitude (mm) and phase (deg) of the 1-Hz fit
fit() { awk -F, -v t0="$2" -v t1="$3" 'NR==1{for(i=1;i<=NF;i++) if($i=="tip_y") c=i; next}
  $1>=t0 && $1<=t1 { t=$1; y=$c; n++; T[n]=t; Y[n]=y; sy+=y }
  END { pi=atan2(0,-1); my=sy/n
    for (i=2;i<=n;i++) if ((Y[i-1]-my)*(Y[i]-my) < 0) { tz=T[i-1]+(T[i]-T[i-1])*(my-Y[i-1])/(Y[i]-Y[i-1]); z++; if(z==1) z1=tz; zl=tz }
    # least squares y ~ a cos(2 pi t) + b sin(2 pi t) + c (normal equations, 3x3)
    for (i=1;i<=n;i++) { co=cos(2*pi*T[i]); si=sin(2*pi*T[i]); x[1]=co; x[2]=si; x[3]=1
      for (r=1;r<=3;r++) { B[r]+=x[r]*Y[i]; for (s=1;s<=3;s++) A[r,s]+=x[r]*x[s] } }
    for (r=1;r<=3;r++) for (s=r+1;s<=3;s++) { f=A[s,r]/A[r,r]; for (k=r;k<=3;k++) A[s,k]-=f*A[r,k]; B[s]-=f*B[r] }
    for (r=3;r>=1;r--) { v=B[r]; for (k=r+1;k<=3;k++) v-=A[r,k]*X[k]; X[r]=v/A[r,r] }
    printf "%.6f %.6f %.3f\n", (z-1)/(2*(zl-z1)), 1000*sqrt(X[1]^2+X[2]^2), atan2(X[2],X[1])*180/pi }' "$1"; }

if [ "${1:-}" = "--stats" ]; then
  [ $# -eq 3 ] || die "usage: $me --stats ORDERN_DIR MODAL_DIR"
  stats "$2" "$3"
  exit 0
fi
bin=$(find_bin) case=$(case_of oscillating_base.yaml) out=out/fig3
while [ $# -gt 0 ]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --case) case=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (scripts/fig3.sh [--bin B] [--case C] [--out DIR] | --stats D1 D2)" ;;
  esac
done
"$bin" run "$case" -o "$out/ordern" --quiet
"$bin" run "$case" -o "$out/modal" --method modal --quiet
stats "$out/ordern" "$out/modal" | tee "$out/fig3.txt"
command -v gnuplot >/dev/null 2>&1 || die "gnuplot not found: run scripts/deps.sh (Debian package gnuplot-nox)"
gnuplot <<GP
set terminal pngcairo size 1000,500 noenhanced font "DejaVu Sans,13" linewidth 1.5
set output "$out/fig3.png.tmp"
set datafile separator ","
set key top left
set grid
set xlabel "time (s)"
set ylabel "tip deflection relative to the base (mm)"
set title "Extrusion from a base oscillating at 1 Hz, 1.27 mm (Fig. 3 layout)"
plot "$out/ordern/history.csv" using 1:(1000*column("tip_y")) with lines lw 1.5 lc rgb "black" dt 1 title "present theory (order-n chain)", \
     "$out/modal/history.csv"  using 1:(1000*column("tip_y")) with lines lw 1.5 lc rgb "black" dt 2 title "modal model of Ref. 10 (3 modes)"
GP
mv "$out/fig3.png.tmp" "$out/fig3.png"
echo "$out/fig3.png"
# first natural frequency along the run, both models
tend=$(awk -F, 'END{print $1}' "$out/ordern/history.csv")
awk -v t1="$tend" 'BEGIN{for (t=0; t<=t1+1e-9; t+=0.05) printf "%.2f\n", t}' | while read -r t; do
  printf "%s %s %s\n" "$t" "$("$bin" modes "$case" --t "$t" --count 1)" "$("$bin" modes "$case" --t "$t" --count 1 --method modal)"
done > "$out/frequency.dat"
gnuplot <<GP
set terminal pngcairo size 1000,500 noenhanced font "DejaVu Sans,13" linewidth 1.5
set output "$out/fig3_frequency.png.tmp"
set key top right
set grid
set xlabel "time (s)"
set ylabel "first natural frequency (Hz)"
set title "boomdyn modes --t: base motion frozen at each instant"
plot "$out/frequency.dat" using 1:2 with lines lw 1.5 lc rgb "black" dt 1 title "order-n chain (Eq. 18 springs)", \
     "$out/frequency.dat" using 1:3 with lines lw 1.5 lc rgb "black" dt 2 title "modal model (3 modes)", \
     1 with lines lw 1 lc rgb "red" dt 3 title "base, 1 Hz"
GP
mv "$out/fig3_frequency.png.tmp" "$out/fig3_frequency.png"
echo "$out/fig3_frequency.png"
