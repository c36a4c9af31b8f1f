#!/bin/sh
# Plot the results of `boomdyn run CASE.yaml -o DIR` with gnuplot (pngcairo).
#
#   scripts/plot.sh DIR [--probe S] [--snapshots t1,t2,...]
#
# Reads DIR/history.csv (required), DIR/events.csv, DIR/shapes.csv and
# DIR/summary.json, writes PNGs into DIR/plots/ and prints their paths, one per
# line, on stdout.  Notes (a figure or panel left out, and why) go to stderr.
#
#   deflection.png  (a) tip deflection, (b) deflection S m from the tip (a probe),
#                   (c) deployed length and links out, against t
#   tip_xyz.png     tip x, y, z against t            (spatial runs only)
#   tip_path3d.png  3-D view of the tip's path in B  (spatial runs only)
#   shapes.png      the beam in B at the snapshot instants (beams only)
#   campbell.png    with run.frequencies: the natural frequencies against the length,
#                   with the base's rotation rate and oscillation frequency (a Campbell diagram)
#   energy.png      kinetic, spring, total energy; the energy balance residual;
#                   drift of the Jacobi integral over the span where it is conserved
#                   (or change of the total energy where it does not apply)
#   control.png     a controlled run: the length and the control law's length
#                   command, l' and l'', and the tip thrust with its impulse
#   moment.png      bending moment along the beam at the worst instant (beams
#                   only), and the root moment against t
#   base.png        a free base (base.dynamics: free): B's spin rate; spatial, its
#                   angular velocity (B basis) and its rotation angle from the start
#                   (with the nutation when the system has angular momentum);
#                   planar, its angle about b3
#   tip_path.png    a planar free-base run: the tip's path in B
#
# A tree's run (a case with beams:, several booms) gets its own figures
# (scripts/plot_tree.sh): tree_spin.png (B's spin rate, the booms' lengths),
# tree_lag.png (each boom's lag angle), tree_tips.png (the tip paths in B),
# tree_energy.png (the energy and its balance).
#
# --probe S         the material point S m from the tip for panel (b); it must be
#                   one of the case's run.probes (default: the first probe)
# --snapshots LIST  the instants for shapes.png: for each time, the nearest
#                   instant stored in shapes.csv (default: all snapshots)
#
# Exit status: 0 done, 2 bad usage or no history.csv, 1 gnuplot failed.
set -eu

me=plot.sh
die() { echo "$me: $*" >&2; exit 2; }
note() { echo "$me: note: $*" >&2; }
usage() { sed -n '2,/^set -eu/p' "$0" | sed -e '/^set -eu/d' -e 's/^# \{0,1\}//'; }

dir="" probe="" snaps=""
while [ $# -gt 0 ]; do
  case $1 in
    --probe) [ $# -ge 2 ] || die "--probe needs a distance S (m)"; probe=$2; shift 2 ;;
    --probe=*) probe=${1#--probe=}; shift ;;
    --snapshots) [ $# -ge 2 ] || die "--snapshots needs a list of times t1,t2,..."; snaps=$2; shift 2 ;;
    --snapshots=*) snaps=${1#--snapshots=}; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (usage: $me DIR [--probe S] [--snapshots t1,t2,...])" ;;
    *) [ -z "$dir" ] || die "only one DIR, got '$dir' and '$1'"; dir=$1; shift ;;
  esac
done
dir=${dir%/}; [ -n "$dir" ] || dir=/
[ -n "$dir" ] || die "usage: $me DIR [--probe S] [--snapshots t1,t2,...]"
[ -d "$dir" ] || die "$dir: no such folder"
H=$dir/history.csv
[ -f "$H" ] || die "$dir has no history.csv: give the folder that 'boomdyn run CASE.yaml -o DIR' wrote"
[ "$(awk 'END{print NR}' "$H")" -ge 2 ] || die "$H has no data rows"
isnum() { awk -v x="$1" 'BEGIN{exit !(x ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/)}'; }
# Text from the run folder (the case's name, a reference's source) is data,
# never gnuplot code: only these characters reach a gnuplot string, the
# others print as '?' (no quote, backquote, backslash, newline, @ or $).
safe_text() { printf '%s' "$1" | LC_ALL=C tr -c 'A-Za-z0-9 _.,:;()+=/%#[]-' '?'; }
if [ -n "$probe" ]; then isnum "$probe" || die "--probe: expected a distance in m, got '$probe'"; fi
if [ -n "$snaps" ]; then
  for s in $(echo "$snaps" | tr ',' ' '); do isnum "$s" || die "--snapshots: expected times in s separated by commas, got '$s'"; done
fi
command -v gnuplot >/dev/null 2>&1 || die "gnuplot not found: run scripts/deps.sh (Debian package gnuplot-nox)"
gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1 || die "this gnuplot has no pngcairo terminal (Debian package gnuplot-nox has it)"

E=$dir/events.csv S=$dir/shapes.csv J=$dir/summary.json
out=$dir/plots
[ ! -L "$out" ] || die "$out is a symbolic link: plot.sh does not follow links in a run folder (remove it)"
mkdir -p "$out"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bdplot.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

# ---- reading the CSV files ---------------------------------------------------
# has COL: history.csv has column COL
has() { head -n 1 "$H" | tr -d '\r' | tr ',' '\n' | grep -qx "$1"; }
# cols FILE COL...: the named columns, space separated, of the rows where all of
# them are filled in; a blank line (a break in gnuplot's lines) wherever a run of
# such rows is interrupted
cols() {
  _cf=$1; shift
  awk -F, -v names="$*" '
    NR == 1 { sub(/\r$/, ""); n = split(names, nm, " ")
              for (j = 1; j <= n; j++) { c[j] = 0; for (i = 1; i <= NF; i++) if ($i == nm[j]) c[j] = i }
              next }
    { sub(/\r$/, ""); ok = 1
      for (j = 1; j <= n; j++) if (!c[j] || $(c[j]) == "") ok = 0
      if (!ok) { if (prev) print ""; prev = 0; next }
      line = $(c[1]); for (j = 2; j <= n; j++) line = line " " $(c[j]); print line; prev = 1 }' "$_cf"
}
# stat COL: "count min max absmax" over the filled-in values of COL
stat() {
  awk -F, -v name="$1" '
    NR == 1 { sub(/\r$/, ""); for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
    c && $c != "" { v = $c + 0; if (!k++) { lo = hi = v }; if (v < lo) lo = v; if (v > hi) hi = v
                    a = v < 0 ? -v : v; if (a > am) am = a }
    END { printf "%d %.10g %.10g %.10g\n", k, lo, hi, am }' "$H"
}
count() { set -- $(stat "$1"); echo "$1"; }
# json KEY: a string or number from summary.json; for an object {"value": V, "t": T}, V
json() {
  [ -f "$J" ] || return 0
  sed -n -e "s/.*\"$1\": *{\"value\": *\([^,}]*\).*/\1/p" -e "s/.*\"$1\": *\"\([^\"]*\)\".*/\1/p" \
         -e "s/.*\"$1\": *\([-0-9.eE+]*\),*$/\1/p" "$J" | head -n 1
}
json_t() { [ -f "$J" ] || return 0; sed -n "s/.*\"$1\": *{\"value\": *[^,]*, *\"t\": *\([^,}]*\).*/\1/p" "$J" | head -n 1; }
# numbers from summary.json enter gnuplot and awk code: only real numbers
jnum() { _v=$(json "$1"); if isnum "$_v"; then printf '%s' "$_v"; fi; }
jnum_t() { _v=$(json_t "$1"); if isnum "$_v"; then printf '%s' "$_v"; fi; }
fmt() { awk -v x="$1" -v f="$2" 'BEGIN{printf f, x}'; }
calc() { awk "BEGIN { printf \"%.10g\", $* }"; }

name=$(safe_text "$(json case)"); [ -n "$name" ] || name=$(safe_text "$(basename "$dir")")
exit_note=""
if [ "$(json exit)" = failed ]; then exit_note=" - run FAILED at t = $(fmt "$(jnum t_reached)" %.4g) s"; fi
set -- $(stat t); tmin=$2 tmax=$3
[ "$tmin" != "$tmax" ] || tmax=$(calc "$tmin + 1")

spatial=0
if has tip_z; then set -- $(stat tip_z); awk -v a="$4" 'BEGIN{exit !(a > 0)}' && spatial=1; fi
beam=0; [ "$(count length)" -gt 0 ] && beam=1
deploying=0 lmax=0 nlinks=""
if [ $beam = 1 ]; then
  set -- $(stat length); lmax=$3; [ "$2" != "$3" ] && deploying=1
  set -- $(stat n); nlinks=$3
fi
# the link length L, from a row of history.csv: (length - d) / n
L=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "length") a = i; if ($i == "n") b = i; if ($i == "d") c = i }; next }
             a && b && c && $b > 0 { printf "%.10g\n", ($a - $c) / $b; exit }' "$H")

# ---- gnuplot, common settings ------------------------------------------------
W=1200 HT=900
preamble() { # width height
  cat <<EOF
set terminal pngcairo size $1,$2 noenhanced font "DejaVu Sans,13" linewidth 1.5
set datafile separator whitespace
set grid lc rgb "#e4e4e4" lw 1
set border lw 1
set key opaque box lc rgb "#c8c8c8" samplen 2.5 spacing 1.1
set tics out nomirror
set mxtics
EOF
}
# light vertical lines at the events, drawn behind the time panels
nev_x=0 nev_r=0
if [ -f "$E" ]; then
  awk -F, 'NR > 1 && $1 != "" { col = $2 == "retraction" ? "#f5d3b0" : "#d3dbe8"
      printf "set arrow from first %.10g, graph 0 to first %.10g, graph 1 nohead back lc rgb \"%s\" lw 1\n", $1 + 0, $1 + 0, col }' "$E" > "$tmp/events.gp"
  nev_x=$(grep -c ',extrusion,' "$E" || true); nev_r=$(grep -c ',retraction,' "$E" || true)
else : > "$tmp/events.gp"; fi
evkey=""
[ "$nev_x" -gt 0 ] && evkey="$evkey, keyentry with lines lc rgb '#b4c2d8' lw 3 title 'extrusion events ($nev_x)'"
[ "$nev_r" -gt 0 ] && evkey="$evkey, keyentry with lines lc rgb '#f0b37a' lw 3 title 'retraction events ($nev_r)'"

run_gp() { # script png: gnuplot writes $tmp/plot.png (no path from the folder in its code), moved to png
  rm -f "$tmp/plot.png"
  if ! gnuplot "$1" 2> "$tmp/gp.err" || ! mv -f "$tmp/plot.png" "$2"; then
    cat "$tmp/gp.err" >&2; echo "$me: gnuplot failed on $2 (script kept in $2.gp)" >&2
    cp "$1" "$2.gp"; exit 1
  fi
  grep -v "^ *$" "$tmp/gp.err" | grep -v "Warning: empty [a-z0-9]* range" | sed "s|^|$me: gnuplot: |" >&2 || true
  echo "$2"
}
# multiplot with stacked panels sharing the time axis
stack_begin() { # npanels title
  echo "set multiplot layout $1,1 title \"$2\" font \",15\" margins 0.105,0.895,0.075,0.92 spacing 0,0.06"
  echo "set xrange [$tmin:$tmax]"
}
# time labels under the last panel only
xaxis() { # is_last
  if [ "$1" = 1 ]; then echo 'set format x "%g"; set xlabel "t (s)"'; else echo 'set format x ""; unset xlabel'; fi
}
ptitle() { echo "set title \"$1\" offset 0,-0.6"; }

# ---- a tree of booms (beams:): its own figures ------------------------------------
if has spin_rpm && head -n 1 "$H" | tr -d '\r' | tr ',' '\n' | grep -q '_lag_deg$'; then
  . "$(dirname "$0")/plot_tree.sh"
  exit 0
fi

# ---- deflection.png ------------------------------------------------------------
cols "$H" t tip_y > "$tmp/tipy.dat"
[ $spatial = 1 ] && cols "$H" t tip_z > "$tmp/tipz.dat"
# the probe for panel (b)
probes=$(head -n 1 "$H" | tr -d '\r' | tr ',' '\n' | sed -n 's/^p\(.*\)_y$/\1/p' | tr '\n' ' ')
pcol=""
if [ -n "$probe" ]; then
  p=$(awk -v x="$probe" 'BEGIN{printf "%g", x + 0}')
  if has "p${p}_y"; then pcol=p$p
  elif [ -n "$probes" ]; then note "no probe at $probe m in $H (probes: ${probes% } m): panel (b) of deflection.png left out; add $probe to the case's run.probes"
  else note "$H has no probes: panel (b) of deflection.png left out; add run.probes: [$probe] to the case"; fi
elif [ -n "$probes" ]; then
  pcol=p${probes%% *}
elif [ $beam = 1 ]; then
  note "no probe in $H: panel (b) of deflection.png left out (to record one, add e.g. run.probes: [$(fmt "$(calc "$lmax / 2")" %g)] to the case)"
fi
if [ -n "$pcol" ]; then
  cols "$H" t "${pcol}_y" > "$tmp/py.dat"
  [ $spatial = 1 ] && cols "$H" t "${pcol}_z" > "$tmp/pz.dat"
  if [ ! -s "$tmp/py.dat" ]; then note "the point ${pcol#p} m from the tip is never outside the base: panel (b) left out"; pcol=""; fi
fi
np=1; [ -n "$pcol" ] && np=$((np + 1)); [ $deploying = 1 ] && np=$((np + 1))
# the case's reference values of the tip (reference: in the case; summary.json
# has each at the instant the run reached it): a diamond at the reference, a
# circle at the run's value
refpl=""
if [ -f "$J" ]; then
  sed -n 's/.*{"quantity": "\(tip_[yz]\)", "at_\([a-z]*\)": \([^,]*\), "value": \([^,]*\), "source": "\([^"]*\)", "computed": \([^,]*\), "t": \([^,]*\),.*/\1 \2 \3 \4 \7 \6 \5/p' "$J" > "$tmp/refs.txt"
  nref=0
  while read -r rq ra rx rv rt rc rs; do
    [ "$rt" = null ] && continue
    isnum "$rt" && isnum "$rv" && isnum "$rc" && isnum "$rx" || continue
    case $rq in tip_y|tip_z) ;; *) continue ;; esac
    case $ra in length|time) ;; *) continue ;; esac
    rs=$(safe_text "$rs"); nref=$((nref + 1))
    echo "$rt $rv" > "$tmp/ref$nref.dat"; echo "$rt $rc" > "$tmp/refc$nref.dat"
    unit=$([ "$ra" = length ] && echo m || echo s)
    refpl="$refpl, \"$tmp/ref$nref.dat\" using 1:2 with points pt 13 ps 2.2 lc rgb '#e67e22' title '$rq: $(fmt "$rv" %.4g) m at $ra $(fmt "$rx" %g) $unit ($rs)', \"$tmp/refc$nref.dat\" using 1:2 with points pt 6 ps 2 lw 2 lc rgb '#e67e22' title 'this run there: $(fmt "$rc" %.4g) m'"
  done < "$tmp/refs.txt"
fi
ttl="$name: transverse deflection in B"
[ $beam = 1 ] && [ $deploying = 0 ] && ttl="$ttl (beam $(fmt "$lmax" %g) m, $nlinks links, fixed length)"
[ $beam = 0 ] && ttl="$name: transverse deflection of body 1 (the tip body) in B"
f=$out/deflection.png
{
  preamble $W $HT
  echo "set output \"$tmp/plot.png\""
  cat "$tmp/events.gp"
  stack_begin $np "$ttl$exit_note"
  i=1
  xaxis $([ $np = 1 ] && echo 1 || echo 0)
  echo "set ylabel \"deflection (m)\"; set key top left; set offsets 0, 0, graph 0.3, 0"
  if [ $beam = 1 ]; then ptitle "(a) tip (particle 1)"; else ptitle "(a) tip body (body 1)"; fi
  if [ $spatial = 1 ]; then
    echo "plot \"$tmp/tipy.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'tip y (in-plane)', \"$tmp/tipz.dat\" using 1:2 with lines lw 2 lc rgb '#c0392b' title 'tip z (out-of-plane)'$refpl"
  else
    echo "plot \"$tmp/tipy.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'tip y'$refpl"
  fi
  if [ -n "$pcol" ]; then
    i=$((i + 1)); xaxis $([ $i = $np ] && echo 1 || echo 0)
    ptitle "(b) material point ${pcol#p} m from the tip (shown once it is outside the base)"
    if [ $spatial = 1 ]; then
      echo "plot \"$tmp/py.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'y (in-plane)', \"$tmp/pz.dat\" using 1:2 with lines lw 2 lc rgb '#c0392b' title 'z (out-of-plane)'"
    else
      echo "plot \"$tmp/py.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'y'"
    fi
  fi
  if [ $deploying = 1 ]; then
    cols "$H" t length n > "$tmp/len.dat"
    nolinks=0 # a --method modal run has no links: the length alone
    if [ ! -s "$tmp/len.dat" ]; then nolinks=1; cols "$H" t length > "$tmp/len.dat"; fi
    i=$((i + 1)); xaxis 1
    ptitle "($( [ $i = 3 ] && echo c || echo b)) deployed length and links out"
    echo 'set ylabel "deployed length l (m)"; set y2label "links out n"'
    # n on the right axis, scaled so that n L lies on the length axis
    ytop=$(calc "$lmax * 1.35")
    echo "set yrange [0:$ytop]; set y2tics; set my2tics"
    [ -n "$L" ] && echo "set y2range [0:$(calc "$ytop / $L")]"
    # extruding, the line runs from bottom left to top right; retracting, from top left down
    if awk 'NF { if (!k++) a = $2; b = $2 } END { exit !(b < a) }' "$tmp/len.dat"; then echo "set key bottom left"; else echo "set key top left"; fi
    if [ $nolinks = 1 ]; then
      echo "unset y2label; unset y2tics; plot \"$tmp/len.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'length l (modal model: no links)'$evkey"
    else
      # the staircase filled (light) behind the length line: the gap between them is d, the rigid segment OA
      echo "plot \"$tmp/len.dat\" using 1:3 axes x1y2 with fillsteps fs solid 0.5 noborder lc rgb '#b9e3c6' notitle, \"$tmp/len.dat\" using 1:3 axes x1y2 with steps lw 1.2 lc rgb '#1e7a46' title 'links out n (right; the shaded steps reach n L)', \"$tmp/len.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'length l = n L + d (left)'$evkey"
    fi
  fi
  echo "unset multiplot"
} > "$tmp/deflection.gp"
run_gp "$tmp/deflection.gp" "$f"

# ---- tip_xyz.png and tip_path3d.png (spatial) -----------------------------------
if [ $spatial = 1 ]; then
  cols "$H" t tip_x tip_y tip_z > "$tmp/tip.dat"
  f=$out/tip_xyz.png
  {
    preamble $W $HT
    echo "set output \"$tmp/plot.png\""
    cat "$tmp/events.gp"
    stack_begin 3 "$name: tip position in B$exit_note"
    echo 'set key off'
    xaxis 0; ptitle "(a) x, along the undeformed axis (foreshortening)"; echo 'set ylabel "tip x (m)"'
    echo "plot \"$tmp/tip.dat\" using 1:2 with lines lw 2 lc rgb '#444444'"
    xaxis 0; ptitle "(b) y, in-plane"; echo 'set ylabel "tip y (m)"'
    echo "plot \"$tmp/tip.dat\" using 1:3 with lines lw 2 lc rgb '#1f5fa8'"
    xaxis 1; ptitle "(c) z, out-of-plane"; echo 'set ylabel "tip z (m)"'
    echo "plot \"$tmp/tip.dat\" using 1:4 with lines lw 2 lc rgb '#c0392b'"
    echo "unset multiplot"
  } > "$tmp/tipxyz.gp"
  run_gp "$tmp/tipxyz.gp" "$f"

  f=$out/tip_path3d.png
  awk 'NF' "$tmp/tip.dat" | head -n 1 > "$tmp/tip0.dat"
  awk 'NF' "$tmp/tip.dat" | tail -n 1 > "$tmp/tip1.dat"
  # the floor of the box, a little under the lowest z: the path's shadow lies on it
  set -- $(awk 'NF { if (!k++) { a = b = $4 } if ($4 < a) a = $4; if ($4 > b) b = $4 } END { s = b - a; if (s <= 0) s = 1; print a - 0.08 * s, b + 0.05 * s }' "$tmp/tip.dat")
  z0=$1 z1=$2
  {
    preamble $W $HT
    echo "set output \"$tmp/plot.png\""
    cat <<EOF
set title "$name: path of the tip in B (colour: time; axes not to scale)$exit_note" font ",15"
set view 62, 36, 0.95, 1
set xlabel "x (m)" offset 0,-1; set ylabel "y (m)" offset 1,-1; set zlabel "z (m)" rotate parallel offset -1,0
set xyplane at $z0
set zrange [$z0:$z1]
set grid x y z lc rgb "#dddddd"
set palette defined (0 "#2c3e91", 0.5 "#1fa187", 1 "#f0c419")
set cblabel "t (s)"; set cbrange [$tmin:$tmax]
set colorbox vertical user origin 0.9,0.25 size 0.022,0.5
set key at screen 0.87, screen 0.93 right top
set tics nomirror
splot "$tmp/tip.dat" using 2:3:4:1 with lines lw 2.5 lc palette title "tip path", \\
      "$tmp/tip.dat" using 2:3:($z0) with lines lw 1 lc rgb "#b8b8b8" title "its shadow on the floor", \\
      "$tmp/tip0.dat" using 2:3:4 with points pt 7 ps 2 lc rgb "#2c3e91" title "start, t = $(fmt "$tmin" %.4g) s", \\
      "$tmp/tip1.dat" using 2:3:4 with points pt 5 ps 2 lc rgb "#d35400" title "end, t = $(fmt "$tmax" %.4g) s"
EOF
  } > "$tmp/path3d.gp"
  run_gp "$tmp/path3d.gp" "$f"
fi

# ---- shapes.png ----------------------------------------------------------------
wt=""
if [ -f "$S" ] && [ "$(wc -l < "$S")" -le 1 ]; then # header only: a --method modal run
  note "$S has no rows (a --method modal run stores no shapes): shapes.png and the moment diagram of moment.png left out"
elif [ -f "$S" ]; then
  # the stored instants (t kind); a snapshot and the worst instant may share a t
  awk -F, 'NR > 1 && (NR == 2 || $1 != p || $2 != q) { print $1, $2; p = $1; q = $2 }' "$S" > "$tmp/instants"
  wt=$(awk '$2 == "worst" { print $1; exit }' "$tmp/instants")
  tt=$(awk '$2 == "tension" { print $1; exit }' "$tmp/instants")
  ft=$(awk '$2 == "failure" { print $1; exit }' "$tmp/instants")
  if [ -n "$snaps" ]; then
    for want in $(echo "$snaps" | tr ',' ' '); do
      got=$(awk -v w="$want" '{ d = $1 - w; if (d < 0) d = -d; if (NR == 1 || d < bd) { bd = d; b = $1 " " $2 } } END { print b }' "$tmp/instants")
      awk -v a="$want" -v b="${got% *}" -v sp="$(calc "$tmax - $tmin")" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d > 1e-4 * sp) }' &&
        note "shapes.csv has no instant at t = $want s; using the nearest stored one, t = $(fmt "${got% *}" %.6g) s"
      echo "$got"
    done | awk '!seen[$1]++' | sort -g > "$tmp/chosen"
  else
    awk '$2 == "snapshot"' "$tmp/instants" > "$tmp/chosen"
    [ -n "$wt" ] && echo "$wt worst" >> "$tmp/chosen"
    [ -n "$tt" ] && echo "$tt tension" >> "$tmp/chosen"
    [ -n "$ft" ] && echo "$ft failure" >> "$tmp/chosen"
  fi
  # one block per instant (x y z), tip -> ... -> root particle -> A -> O
  : > "$tmp/shapes.dat"; idx=0; nsh=0; pl_y="" pl_z=""
  # colours spread over a dark-purple to orange scale, early to late
  colors="#440154 #472d7b #3b528b #2c728e #21918c #28ae80 #5ec962 #addc30 #e0c31c #f88d1f"
  ns=$(grep -c ' snapshot$' "$tmp/chosen" || true)
  while read -r t kind; do
    awk -F, -v t="$t" -v k="$kind" 'NR > 1 && $1 == t && $2 == k { print $5, $6, $7 }' "$S" >> "$tmp/shapes.dat"
    printf '\n\n' >> "$tmp/shapes.dat"
    len=$(awk -F, -v t="$t" -v k="$kind" 'NR > 1 && $1 == t && $2 == k { s = $4 } END { printf "%.4g", s }' "$S")
    if [ "$kind" = worst ]; then
      lt="t = $(fmt "$t" %.4g) s, l = $len m: largest root moment"; st="with lines lw 2.5 dt 2 lc rgb '#000000'"
    elif [ "$kind" = tension ]; then
      lt="t = $(fmt "$t" %.4g) s, l = $len m: largest tension at A"; st="with lines lw 2.5 dt 2 lc rgb '#000000'"
    elif [ "$kind" = failure ]; then
      lt="t = $(fmt "$t" %.4g) s, l = $len m: where the run failed"; st="with linespoints pt 5 ps 0.6 lw 3 lc rgb '#c0392b'"
    else
      nsh=$((nsh + 1)); ci=$(awk -v i="$nsh" -v n="$ns" 'BEGIN { print (n > 1 ? 1 + int((i - 1) * 9 / (n - 1) + 0.5) : 1) }')
      c=$(echo "$colors" | cut -d' ' -f"$ci")
      lt="t = $(fmt "$t" %.4g) s, l = $len m"; st="with linespoints pt 7 ps 0.5 lw 2 lc rgb '$c'"
    fi
    pl_y="$pl_y, \"$tmp/shapes.dat\" index $idx using 1:2 $st title \"$lt\""
    pl_z="$pl_z, \"$tmp/shapes.dat\" index $idx using 1:3 $st title \"$lt\""
    idx=$((idx + 1))
  done < "$tmp/chosen"
  pl_y=${pl_y#, } pl_z=${pl_z#, }
  # Equal scales: the x range fixes metres per pixel, and each panel is as tall
  # as its transverse extent needs (at least 130 px, with the y range widened
  # around the data then).  A planar beam also gets a panel with the transverse
  # scale stretched, when equal scales squeeze it flat.
  set -- $(awk 'NF == 3 { if (!k++) { x0 = x1 = $1; y0 = y1 = $2; z0 = z1 = $3 }
      if ($1 < x0) x0 = $1; if ($1 > x1) x1 = $1; if ($2 < y0) y0 = $2; if ($2 > y1) y1 = $2; if ($3 < z0) z0 = $3; if ($3 > z1) z1 = $3 }
      END { print x0, x1, y0, y1, z0, z1 }' "$tmp/shapes.dat")
  gx0=$1 gx1=$2 gy0=$3 gy1=$4 gz0=$5 gz1=$6
  layout=$(awk -v x0="$gx0" -v x1="$gx1" -v y0="$gy0" -v y1="$gy1" -v z0="$gz0" -v z1="$gz1" -v sp="$spatial" -v nk="$idx" '
    function panel(name, a, b, eq) {  # a y range [a, b] in data units -> pixel height, range
      if (eq) { h = pw * (b - a) / xs; if (h < 130) { m = (a + b) / 2; h = 130; s = xs * h / pw; a = m - s / 2; b = m + s / 2 } }
      else { h = 320; s = b - a; if (s <= 0) s = xs * 0.01; a -= 0.08 * s; b += 0.08 * s }
      np++; P[np, "h"] = h; P[np, "a"] = a; P[np, "b"] = b; P[np, "k"] = (h / (b - a)) / (pw / xs) }
    BEGIN { xs = x1 - x0; if (xs <= 0) xs = 1; xa = x0 - 0.04 * xs; xb = x1 + 0.04 * xs; xs = xb - xa
            pw = 1040; pad = 0.03 * xs
            # the equal-scale panels, at most 620 px tall: else a narrower plot
            ty = (y1 - y0) + 2 * pad; tz = (z1 - z0) + 2 * pad
            big = ty; if (sp && tz > big) big = tz
            if (pw * big / xs > 620) pw = 620 * xs / big
            panel("y", y0 - pad, y1 + pad, 1)
            if (sp) panel("z", z0 - pad, z1 + pad, 1)
            else if (y1 - y0 > 1e-9 * xs && 320 / ((y1 - y0) * 1.16) >= 2.5 * pw / xs) panel("ys", y0, y1, 0)
            rows = int((nk + 1) / 2); keyh = 24 * rows + 30
            top = 60; Hh = top; for (i = 1; i <= np; i++) Hh += 38 + P[i, "h"] + 62; Hh += keyh
            printf "H %d\nX %.8g %.8g\nL %.6f %.6f\nK %.6f %d\n", Hh, xa, xb, (110 + (1040 - pw) / 2) / 1200, (110 + (1040 - pw) / 2 + pw) / 1200, (keyh - 10) / Hh, rows
            y = top
            for (i = 1; i <= np; i++) { y += 38; printf "P %d %.6f %.6f %.10g %.10g %.3g\n", i, 1 - y / Hh, 1 - (y + P[i, "h"]) / Hh, P[i, "a"], P[i, "b"], P[i, "k"]; y += P[i, "h"] + 62 }
          }')
  hh=$(echo "$layout" | awk '$1 == "H" { print $2 }')
  f=$out/shapes.png
  {
    preamble $W "$hh"
    echo "set output \"$tmp/plot.png\""
    echo "$layout" | awk '$1 == "X" { printf "set xrange [%s:%s]\n", $2, $3 } $1 == "L" { printf "set lmargin at screen %s; set rmargin at screen %s\n", $2, $3 }'
    echo "set multiplot title \"$name: shape of the beam in B, from the tip to A and the base point O$exit_note\" font \",15\""
    echo 'set xlabel "x (m)" offset 0,0.4; set key off'
    npan=$(echo "$layout" | grep -c '^P')
    kh=$(echo "$layout" | awk '$1 == "K" { print $2 }'); kr=$(echo "$layout" | awk '$1 == "K" { print $3 }')
    echo "$layout" | awk '$1 == "P"' | while read -r _ i tm bm ya yb kx; do
      echo "set tmargin at screen $tm; set bmargin at screen $bm; set yrange [$ya:$yb]"
      if [ $spatial = 1 ]; then
        if [ "$i" = 1 ]; then echo 'set ylabel "y (m)"'; ptitle "(a) in-plane, x-y, equal scales"; pl=$pl_y
        else echo 'set ylabel "z (m)"'; ptitle "(b) out-of-plane, x-z, equal scales"; pl=$pl_z; fi
      else
        echo 'set ylabel "y (m)"'; pl=$pl_y
        if [ "$i" = 1 ] && [ "$npan" = 1 ]; then ptitle "equal scales"
        elif [ "$i" = 1 ]; then ptitle "(a) equal scales"
        else ptitle "(b) the same, transverse scale stretched $(fmt "$kx" %.2g) times"; fi
      fi
      if [ "$i" = "$npan" ]; then
        echo "set key at screen 0.5, screen $kh center top vertical maxrows $kr Left reverse width 2 font \",12\""
      fi
      echo "plot $pl"
    done
    echo "unset multiplot"
  } > "$tmp/shapes.gp"
  run_gp "$tmp/shapes.gp" "$f"
elif [ $beam = 1 ]; then
  note "$dir has no shapes.csv: shapes.png and the moment diagram of moment.png left out"
fi

# ---- energy.png ----------------------------------------------------------------
cols "$H" t kinetic spring total_energy > "$tmp/energy.dat"
grav=0
if has gravity; then set -- $(stat gravity); awk -v a="$4" 'BEGIN{exit !(a > 0)}' && grav=1; fi
[ $grav = 1 ] && cols "$H" t gravity > "$tmp/grav.dat"
set -- $(stat spring); smax=$4; set -- $(stat total_energy); emax=$4; set -- $(stat kinetic); kmax=$4
big=$(awk -v a="$emax" -v b="$kmax" 'BEGIN { print (a > b ? a : b) }')
spring_right=0; awk -v s="$smax" -v e="$big" 'BEGIN { exit !(s > 0 && s < 0.1 * e) }' && spring_right=1
# the Jacobi integral is conserved only while the spin is constant and n does
# not change: its relative drift over each such stretch of two or more rows,
# from the stretch's first value, as summary.json's jacobi_drift_rel: (J - J0)/|J0|
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "jacobi") j = i; if ($i == "t") c = i }; next }
  function flush() { if (m >= 2) { if (nout++) print ""; for (q = 1; q <= m; q++) print buf[q] } m = 0 }
  j && $j != "" { if (!m) { J0 = $j; d = J0 < 0 ? -J0 : J0; if (d == 0) d = 1 }
                  buf[++m] = sprintf("%s %.10g", $c, ($j - J0) / d); next }
  { flush() } END { flush() }' "$H" > "$tmp/jacobi.dat"
jranges=$(awk 'NF { if (!on) { a = $1; on = 1 } b = $1 } !NF { if (on) s = s (s ? ", " : "") sprintf("%.4g-%.4g s", a, b); on = 0 }
  END { if (on) s = s (s ? ", " : "") sprintf("%.4g-%.4g s", a, b); print s }' "$tmp/jacobi.dat")
# the energy balance residual over the run, relative to summary.json's scale
bal=0 bscale=1
if has energy_residual && has work_in; then
  bal=1
  bscale=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "total_energy") e = i; if ($i == "work_in") w = i; if ($i == "dissipated") d = i }; next }
    { for (k = 1; k <= 3; k++) { c = k == 1 ? e : k == 2 ? w : d; v = $c < 0 ? -$c : $c; if (v > m) m = v } }
    END { printf "%.10g\n", (m > 0 ? m : 1) }' "$H")
  cols "$H" t energy_residual | awk -v s="$bscale" '{ printf "%s %.10g\n", $1, $2 / s }' > "$tmp/balance.dat"
  # a --method modal run leaves the balance columns empty
  [ -s "$tmp/balance.dat" ] || { bal=0; note "$H has no energy balance (a --method modal run): its panel left out of energy.png"; }
fi
npe=2; [ $bal = 1 ] && [ -s "$tmp/jacobi.dat" ] && npe=3
f=$out/energy.png
{
  preamble $W $([ $npe = 3 ] && echo 1100 || echo $HT)
  echo "set output \"$tmp/plot.png\""
  cat "$tmp/events.gp"
  # every panel labels its time axis, and all share the run's span
  stack_begin $npe "$name: energy$exit_note" | sed "s/margins 0.105/margins 0.125/; s/spacing 0,0.06/spacing 0,0.095/"
  xaxis 1
  ptitle "(a) kinetic energy (in the inertial frame N), energy of the hinge springs, their total"
  echo "set ylabel \"energy (J)\"; set key top left; set offsets 0, 0, graph 0.3, 0"
  g=""; [ $grav = 1 ] && g=", \"$tmp/grav.dat\" using 1:2 with lines lw 2 lc rgb '#8e44ad' title 'gravity'"
  if [ $spring_right = 1 ]; then
    echo "set y2label \"spring energy (J)\" textcolor rgb '#2e8b57'; set y2tics textcolor rgb '#2e8b57'; set my2tics; set y2range [0:$(calc "$smax * 1.3")]"
    sp="\"$tmp/energy.dat\" using 1:3 axes x1y2 with lines lw 2 lc rgb '#2e8b57' title 'spring (right axis)'"
  else
    sp="\"$tmp/energy.dat\" using 1:3 with lines lw 2 lc rgb '#2e8b57' title 'spring'"
  fi
  echo "plot \"$tmp/energy.dat\" using 1:4 with lines lw 5 lc rgb '#bbbbbb' title 'total', \"$tmp/energy.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'kinetic', $sp$g"
  echo "unset y2tics; unset y2label; unset my2tics"
  if [ $bal = 1 ]; then
    # (b) the energy balance over the whole run: what is left of
    # E - E0 - W_in + D - J, relative to the energy scale (summary.json)
    xaxis 1
    echo 'set format y "%.1e"'
    ptitle "(b) energy balance: (E - E0 - W_in + D - J) / $(fmt "$bscale" %.3g) J, the solver error in the energy (max $(fmt "$(jnum energy_balance_rel)" %.2g))"
    echo 'set ylabel "residual / energy scale"'
    echo "plot \"$tmp/balance.dat\" using 1:2 with lines lw 2 lc rgb '#7a4f9a' title 'energy residual'"
  fi
  if [ -s "$tmp/jacobi.dat" ]; then
    # (c) the Jacobi integral on the run's time axis, drawn only where it is conserved
    xaxis 1
    echo 'set format y "%.1e"'
    ptitle "($([ $bal = 1 ] && echo c || echo b)) drift of the Jacobi integral J = T - w_B . H_O + V, drawn only where it is conserved: $jranges"
    echo 'set ylabel "(J - J0) / |J0|"'
    echo "plot \"$tmp/jacobi.dat\" using 1:2 with lines lw 2 lc rgb '#c0392b' title 'relative drift from the start of each stretch'"
  elif [ $bal = 0 ]; then
    xaxis 1
    awk 'NF { if (!k++) { E0 = $4; d = E0 < 0 ? -E0 : E0; if (d == 0) d = 1 } printf "%s %.10g\n", $1, ($4 - E0) / d }' "$tmp/energy.dat" > "$tmp/edrift.dat"
    ptitle "(b) change of the total energy: the prescribed motion does work on the beam (no Jacobi integral here)"
    echo 'set ylabel "(E - E0) / |E0|"'
    echo "plot \"$tmp/edrift.dat\" using 1:2 with lines lw 2 lc rgb '#c0392b' title 'relative change of the total energy (|E0| = 1 J if E0 = 0)'"
  fi
  echo "unset multiplot"
} > "$tmp/energy.gp"
run_gp "$tmp/energy.gp" "$f"

# ---- base.png (a free base, base.dynamics: free) ---------------------------------
# B's spin rate, its angular velocity, its attitude angle from the start (and,
# spatial, the nutation); a planar run's tip path in B (spatial: tip_path3d.png)
if has spin_rpm; then
  cols "$H" t spin_rpm > "$tmp/fb_spin.dat"
  if [ $spatial = 1 ] || has base_q0; then
    cols "$H" t base_wx base_wy base_wz > "$tmp/fb_w.dat"
    # the rotation angle of B from its attitude at the start, 2 atan2(|q_v|, |q_0|), and the nutation, in degrees
    cols "$H" t base_q0 base_q1 base_q2 base_q3 nutation |
      awk 'NF { d = 45 / atan2(1, 1); v = sqrt($3 * $3 + $4 * $4 + $5 * $5); printf "%.10g %.10g %.10g\n", $1, 2 * atan2(v, ($2 < 0 ? -$2 : $2)) * d, $6 * d; next } { print "" }' > "$tmp/fb_att.dat"
    np=3 wl="B's angular velocity, B basis"
    # the nutation is b3's angle from H: none where the system started without angular momentum
    nut=", \"$tmp/fb_att.dat\" using 1:3 with lines lw 2 dt 2 lc rgb '#c0392b' title 'nutation (b3 from the angular momentum)'"
    if awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "angmom_x") a = i }; next }
        NR == 2 { exit !(a && $a * $a + $(a + 1) * $(a + 1) + $(a + 2) * $(a + 2) == 0) }' "$H"; then
      nut=""; note "the system starts without angular momentum: no nutation in base.png (b3's angle from H = 0 is undefined)"
    fi
  else
    cols "$H" t base_angle | awk 'NF { printf "%.10g %.10g\n", $1, $2 * 45 / atan2(1, 1); next } { print "" }' > "$tmp/fb_att.dat"
    np=2
  fi
  set -- $(awk 'NF { if (!k++) a = $2; b = $2 } END { printf "%.6g %.6g\n", a, b }' "$tmp/fb_spin.dat")
  a1=$1 a2=$2
  set -- $(awk 'NF { b = $2 } END { printf "%.6g\n", b }' "$tmp/fb_att.dat")
  f=$out/base.png
  {
    preamble $W $HT
    echo "set output \"$tmp/plot.png\""
    cat "$tmp/events.gp"
    stack_begin $np "$name: the free base B$exit_note"
    xaxis 0; ptitle "(a) B's spin rate: $a1 rpm at the start, $a2 rpm at the end"
    echo 'set ylabel "spin rate (rpm)"; set key top right'
    echo "plot \"$tmp/fb_spin.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'spin rate'$evkey"
    if [ $np = 3 ]; then
      xaxis 0; ptitle "(b) $wl"
      echo 'set ylabel "angular velocity (rad/s)"; set key top right'
      echo "plot \"$tmp/fb_w.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'w_x', \"$tmp/fb_w.dat\" using 1:3 with lines lw 2 lc rgb '#c0392b' title 'w_y', \"$tmp/fb_w.dat\" using 1:4 with lines lw 2 lc rgb '#1e7a46' title 'w_z'"
      xaxis 1; ptitle "(c) B's rotation angle from its attitude at the start ($1 deg at the end)$([ -z "$nut" ] || echo ', and the nutation')"
      echo 'set ylabel "angle (deg)"; set key top left'
      echo "plot \"$tmp/fb_att.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'rotation angle of B'$nut"
    else
      xaxis 1; ptitle "(b) B's angle about b3 from the start ($1 deg at the end)"
      echo 'set ylabel "angle (deg)"; set key top left'
      echo "plot \"$tmp/fb_att.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'base angle'"
    fi
    echo "unset multiplot"
  } > "$tmp/base.gp"
  run_gp "$tmp/base.gp" "$f"
  if [ $spatial = 0 ]; then
    cols "$H" tip_x tip_y > "$tmp/fb_tip.dat"
    awk 'NF' "$tmp/fb_tip.dat" | head -n 1 > "$tmp/fb_tip0.dat"
    awk 'NF' "$tmp/fb_tip.dat" | tail -n 1 > "$tmp/fb_tip1.dat"
    f=$out/tip_path.png
    {
      preamble 900 900
      echo "set output \"$tmp/plot.png\""
      echo "set title \"$name: the tip's path in B$exit_note\" font \",15\""
      echo 'set xlabel "tip x, along b1 (m)"; set ylabel "tip y, along b2 (m)"; set key top left'
      echo "plot \"$tmp/fb_tip.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'tip path', \"$tmp/fb_tip0.dat\" using 1:2 with points pt 7 ps 1.6 lc rgb '#1e7a46' title 'start', \"$tmp/fb_tip1.dat\" using 1:2 with points pt 5 ps 1.6 lc rgb '#c0392b' title 'end'"
    } > "$tmp/fbtip.gp"
    run_gp "$tmp/fbtip.gp" "$f"
  fi
fi

# ---- campbell.png (run.frequencies) ---------------------------------------------
FQ=$dir/frequencies.csv
if [ -f "$FQ" ]; then
  nfq=$(head -n 1 "$FQ" | tr ',' '\n' | grep -c '^f[0-9]')
  awk -F, 'NR > 1 { print $2, $4, $5 }' "$FQ" > "$tmp/fq_lines.dat"
  spin=$(awk 'NF { if ($2 > m) m = $2 } END { printf "%.10g\n", m }' "$tmp/fq_lines.dat")
  basef=$(awk 'NF && $3 != "" { b = $3 } END { print b }' "$tmp/fq_lines.dat")
  f=$out/campbell.png
  {
    preamble $W 700
    echo "set output \"$tmp/plot.png\""
    echo "set title \"$name: natural frequencies along the run$exit_note (base motion frozen at each row: boomdyn modes)\" font \",12\""
    echo "set xlabel \"deployed length l (m)\"; set ylabel \"frequency (Hz)\"; set logscale y; set format y \"%g\""
    echo "set key outside right top vertical"
    pl=""
    for i in $(seq 1 "$nfq"); do
      awk -F, -v c=$((5 + i)) 'NR > 1 && $c != "" && $c > 0 { print $2, $c }' "$FQ" > "$tmp/fq$i.dat"
      [ -s "$tmp/fq$i.dat" ] && pl="$pl, \"$tmp/fq$i.dat\" using 1:2 with linespoints pt 7 ps 0.35 lw 1.5 title 'f$i'"
    done
    awk -v s="$spin" 'BEGIN { exit !(s > 0) }' && pl="$pl, \"$tmp/fq_lines.dat\" using 1:2 with lines lw 2.5 dt 2 lc rgb '#c0392b' title 'base rotation rate |w_B|/2pi'"
    [ -n "$basef" ] && pl="$pl, \"$tmp/fq_lines.dat\" using 1:3 with lines lw 2.5 dt 4 lc rgb '#8e44ad' title 'base oscillation $(fmt "$basef" %g) Hz'"
    echo "plot ${pl#, }"
  } > "$tmp/campbell.gp"
  if [ -n "$pl" ] || [ "$nfq" -gt 0 ]; then run_gp "$tmp/campbell.gp" "$f"; fi
fi

# ---- control.png (a controlled run) ----------------------------------------------
if grep -q '"control": {' "$J" 2> /dev/null && has length_accel; then
  cols "$H" t length > "$tmp/c_len.dat"
  cols "$H" t length_rate length_accel > "$tmp/c_rate.dat"
  thr=0; has thrust && [ "$(count thrust)" -gt 0 ] && thr=1
  [ $thr = 1 ] && cols "$H" t thrust impulse > "$tmp/c_thr.dat"
  tgt=""; isnum "$(sed -n 's/.*"target_length": \([^,}]*\).*/\1/p' "$J" | head -n 1)" &&
    tgt=$(sed -n 's/.*"target_length": \([^,}]*\).*/\1/p' "$J" | head -n 1)
  np=2; [ $thr = 1 ] && np=3
  f=$out/control.png
  {
    preamble $W $([ $np = 3 ] && echo 1100 || echo $HT)
    echo "set output \"$tmp/plot.png\""
    cat "$tmp/events.gp"
    stack_begin $np "$name: control$exit_note" | sed "s/spacing 0,0.06/spacing 0,0.095/"
    xaxis 1
    ptitle "(a) deployed length l$([ -n "$tgt" ] && echo " and the length command of the control law")"
    echo "set ylabel \"length (m)\"; set key top right"
    tl=""; [ -n "$tgt" ] && tl=", $tgt with lines dt 2 lw 2 lc rgb '#c0392b' title 'target length $(fmt "$tgt" %.4g) m'"
    echo "plot \"$tmp/c_len.dat\" using 1:2 with lines lw 2.5 lc rgb '#1f5fa8' title 'length l'$tl"
    xaxis 1
    ptitle "(b) rate l' and acceleration l'' of the length (the control input)"
    echo "set ylabel \"l' (m/s)\"; set y2label \"l'' (m/s^2)\" textcolor rgb '#2e8b57'; set y2tics textcolor rgb '#2e8b57'; set key top right"
    echo "plot \"$tmp/c_rate.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title \"l'\", \"$tmp/c_rate.dat\" using 1:3 axes x1y2 with lines lw 1.5 lc rgb '#2e8b57' title \"l'' (right axis)\""
    echo "unset y2tics; unset y2label"
    if [ $thr = 1 ]; then
      xaxis 1
      ptitle "(c) tip thrust |F| and its total impulse"
      echo "set ylabel \"thrust (N)\"; set y2label \"impulse (N s)\" textcolor rgb '#8e44ad'; set y2tics textcolor rgb '#8e44ad'; set key top right"
      echo "plot \"$tmp/c_thr.dat\" using 1:2 with lines lw 2 lc rgb '#c0392b' title '|F|', \"$tmp/c_thr.dat\" using 1:3 axes x1y2 with lines lw 2 lc rgb '#8e44ad' title 'impulse (right axis)'"
      echo "unset y2tics; unset y2label"
    fi
    echo "unset multiplot"
  } > "$tmp/control.gp"
  run_gp "$tmp/control.gp" "$f"
fi

# ---- moment.png ----------------------------------------------------------------
# a beam without bending stiffness (a tether): nothing bends; its load is the
# tension at A, the axial force, drawn instead
tether=0
if [ $beam = 1 ]; then
  set -- $(stat root_moment); awk -v m="$4" 'BEGIN { exit !(m < 1e-9) }' && has axial_force && tether=1
fi
if [ $tether = 1 ]; then
  cols "$H" t axial_force > "$tmp/axial.dat"
  set -- $(stat axial_force); amax=$4; amt=$(jnum_t max_axial_force)
  [ -n "$(jnum max_axial_force)" ] && amax=$(jnum max_axial_force)
  # the largest |axial force| carries the sign of the rows around it
  [ -n "$amt" ] && amax=$(awk -v t="$amt" -v a="$amax" 'NF { d = $1 - t; if (d < 0) d = -d; if (!k++ || d < bd) { bd = d; v = $2 } }
    END { printf "%.10g\n", (v < 0 ? -a : a) }' "$tmp/axial.dat")
  f=$out/moment.png
  {
    preamble $W 600
    echo "set output \"$tmp/plot.png\""
    echo "set multiplot layout 1,1 title \"$name: tension at the root (no bending stiffness)$exit_note\" font \",15\" margins 0.105,0.895,0.12,0.86"
    echo "set xrange [$tmin:$tmax]; set xlabel \"t (s)\"; set ylabel \"axial force at A (N)\"; set key top left"
    cat "$tmp/events.gp"
    echo "set xzeroaxis lt -1 lw 0.8; set offsets 0, 0, graph 0.25, graph 0.05"
    ptitle "the force the deployment mechanism applies to the tether at A along the axis (negative: it holds the tether in, tension)"
    mk=""; [ -n "$amt" ] && isnum "$amax" && echo "$amt $amax" > "$tmp/amax.dat" && mk=", \"$tmp/amax.dat\" using 1:2 with points pt 6 ps 2.2 lw 2 lc rgb '#c0392b' title 'largest |axial force| (over every solver step): $(fmt "$amax" %.4g) N at t = $(fmt "$amt" %.4g) s'"
    echo "plot \"$tmp/axial.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'axial force'$mk$evkey"
    echo "unset multiplot"
  } > "$tmp/moment.gp"
  run_gp "$tmp/moment.gp" "$f"
  exit 0
fi
cols "$H" t root_moment > "$tmp/rootm.dat"
have_diag=0 send=""
if [ -f "$S" ] && [ -n "$wt" ]; then
  # row k's moment acts at the joint at the inner end of link k: at row k+1's s
  awk -F, -v t="$wt" 'NR > 1 && $1 == t && $2 == "worst" { if (pm != "") print $4, pm; pm = $8 }' "$S" > "$tmp/diag.dat"
  # spatial: the in-plane (about b3) and out-of-plane (about b2) moments apart
  awk -F, -v t="$wt" 'NR > 1 && $1 == t && $2 == "worst" { if (pa != "") print $4, pa, pb; pa = $9; pb = $10 }' "$S" > "$tmp/diag2.dat"
  send=$(awk -F, -v t="$wt" 'NR > 1 && $1 == t && $2 == "worst" { s = $4 + 0 } END { printf "%.10g", s }' "$S")
  [ -s "$tmp/diag.dat" ] && have_diag=1
fi
set -- $(stat root_moment); mmax=$4; mt=$(jnum_t max_root_moment)
[ -n "$(jnum max_root_moment)" ] && mmax=$(jnum max_root_moment)
[ -n "$mt" ] || mt=$(awk -v m="$mmax" '$2 == m { print $1; exit }' "$tmp/rootm.dat")
# the root stress per unit moment (c / I, in MPa per N m), for a second axis
cI=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "root_moment") a = i; if ($i == "root_stress") b = i }; next }
  a && b && $a != "" && $b != "" && $a > m { m = $a; r = $b / $a / 1e6 } END { if (r > 0) printf "%.10g\n", r }' "$H")
f=$out/moment.png
{
  preamble $W $HT
  echo "set output \"$tmp/plot.png\""
  if [ $have_diag = 1 ]; then
    echo "set multiplot layout 2,1 title \"$name: bending moment$exit_note\" font \",15\" margins 0.105,0.895,0.075,0.92 spacing 0,0.12"
    if [ $spatial = 1 ]; then yl="|M| (N m)"; else yl="M (N m)"; fi
    ptitle "(a) along the beam at t = $(fmt "$wt" %.4g) s (largest root moment); the last joint is the root hinge at A"
    echo "set xlabel \"distance from the tip s (m)\"; set ylabel \"bending moment $yl\""
    echo "set xrange [0:$send]; set yrange [*<0:0<*]; set key top left; set xzeroaxis lt -1 lw 0.8; set offsets 0, 0, graph 0.15, graph 0.05"
    # the free tip (s = 0) carries no bending moment: a dotted line to it
    awk 'NR == 1 { print 0, 0; print }' "$tmp/diag.dat" > "$tmp/diag0.dat"
    if [ $spatial = 1 ] && awk 'NF == 3 && $2 != "" { k++ } END { exit !(k > 0) }' "$tmp/diag2.dat"; then
      echo "set ylabel \"bending moment (N m)\""
      echo "plot \"$tmp/diag2.dat\" using 1:2 with linespoints pt 7 ps 0.9 lw 2 lc rgb '#1f5fa8' title 'in-plane (about b3)', \"$tmp/diag2.dat\" using 1:3 with linespoints pt 5 ps 0.9 lw 2 lc rgb '#c0392b' title 'out-of-plane (about b2)', \"$tmp/diag.dat\" using 1:2 with lines dt 2 lw 1.5 lc rgb '#555555' title '|M|'"
    else
      echo "plot \"$tmp/diag0.dat\" using 1:2 with lines dt 3 lw 2 lc rgb '#1f5fa8' title 'to the free tip, M = 0', \"$tmp/diag.dat\" using 1:2 with linespoints pt 7 ps 0.9 lw 2 lc rgb '#1f5fa8' title 'at the joints'"
    fi
    echo "unset offsets; set yrange [*:*]"
    echo "unset xzeroaxis"
  else
    echo "set multiplot layout 1,1 title \"$name: bending moment at the root$exit_note\" font \",15\" margins 0.105,0.895,0.09,0.90"
  fi
  echo "set xrange [$tmin:$tmax]; set xlabel \"t (s)\"; set ylabel \"root bending moment (N m)\"; set key top left"
  cat "$tmp/events.gp"
  rnote=""; awk -v m="$mmax" 'BEGIN { exit !(m < 1e-9) }' && rnote=": zero to round-off (no bending stiffness, or no bending)"
  ptitle "($([ $have_diag = 1 ] && echo b || echo a)) at the root hinge, against time$rnote"
  ytop=$(awk -v m="$mmax" 'BEGIN { print (m > 0 ? 1.3 * m : 1) }')
  echo "set yrange [0:$ytop]"
  [ -n "$cI" ] && echo "set y2label \"root bending stress (MPa)\"; set y2tics; set my2tics; set y2range [0:$(calc "$ytop * $cI")]"
  mk=""; [ -n "$mt" ] && isnum "$mmax" && echo "$mt $mmax" > "$tmp/mmax.dat" && mk=", \"$tmp/mmax.dat\" using 1:2 with points pt 6 ps 2.2 lw 2 lc rgb '#c0392b' title 'largest (over every solver step): $(fmt "$mmax" %.4g) N m at t = $(fmt "$mt" %.4g) s'"
  echo "plot \"$tmp/rootm.dat\" using 1:2 with lines lw 2 lc rgb '#1f5fa8' title 'root moment'$mk$evkey"
  echo "unset multiplot"
} > "$tmp/moment.gp"
run_gp "$tmp/moment.gp" "$f"
