#!/bin/sh
# The smooth root segment (docs/theory.md 5.4) on the undamped WISP extrusion,
# against the paper's model on the same beam:
# - the root moment's content at the event rate v/L in the 100 s before
#   130.5 m is below 5% of its mean with the smooth root, and the paper's
#   model has several times more (its links kick the chain as they come out);
# - an extrusion is a relabelling: each event's energy jump is the kinetic
#   energy of the segment OA that becomes the link, (rho/2)(w^2 L^3/3 + l'^2 L),
#   to the born spring's energy;
# - the tip at 130.5 m is within 1% of the converged -16.344 m at L = 5 m and
#   within 0.2% at L = 2.5 m; the largest root moment, axial force and base
#   force at L = 5 and 2.5 m agree within 2%;
# - the retraction, L = 5 m: the remap moves particles by round-off only and
#   the tip at 133 m is within 1.5% of the converged 25.62 m.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
SM="--set beam.mass_model=distributed --set beam.root_segment=smooth --set run.vtk_interval=0"
"$BD" run cases/wisp_extrusion.yaml $SM -o "$d/s5" --quiet
"$BD" run cases/wisp_extrusion.yaml $SM --set beam.segment_length=2.5 --set run.output_interval=0.1 -o "$d/s25" --quiet
"$BD" run cases/wisp_extrusion.yaml --set beam.segment_length=2.5 --set run.output_interval=0.1 \
  --set run.vtk_interval=0 -o "$d/p25" --quiet
"$BD" run cases/wisp_retraction.yaml $SM -o "$d/r5" --quiet

# amplitude of the root moment at the event rate, relative to its mean, in the
# 100 s before the length first reaches 130.5 m (a DFT at f = mean l' / L)
event_content() { # dir L
  awk -F, -v L="$2" 'NR==1{for(i=1;i<=NF;i++){if($i=="length")cl=i; if($i=="root_moment")cm=i; if($i=="length_rate")cr=i}; next}
    {t[NR]=$1; l[NR]=$cl; m[NR]=$cm; r[NR]=$cr; if(!t1 && $cl>=130.5) t1=$1}
    END{pi=atan2(0,-1); for(i=2;i<=NR;i++) if(t[i]>=t1-100 && t[i]<t1){k++; s+=m[i]; v+=r[i]}
      mean=s/k; f=v/k/L
      for(i=2;i<=NR;i++) if(t[i]>=t1-100 && t[i]<t1){a+=(m[i]-mean)*cos(2*pi*f*t[i]); b+=(m[i]-mean)*sin(2*pi*f*t[i])}
      printf "%.6g %.6g %.6g\n", 2*sqrt(a*a+b*b)/k/mean, mean, f}' "$1/history.csv"
}
set -- $(event_content "$d/s25" 2.5); cs=$1
echo "smooth root, L = 2.5 m: root moment mean $2 N m, content at the event rate $3 Hz: $cs of the mean"
set -- $(event_content "$d/p25" 2.5); cp=$1
echo "paper's model, L = 2.5 m: root moment mean $2 N m, content at the event rate: $cp of the mean"
awk -v c="$cs" 'BEGIN{exit !(c < 0.05)}' || fail "smooth root: event-rate content $cs of the mean (over 5%)"
awk -v a="$cs" -v b="$cp" 'BEGIN{exit !(b > 3 * a)}' || fail "the paper's model should kick more: $cp against $cs"

# energy jump of every extrusion against OA's kinetic energy (w = 1 deg/s,
# rho = 0.3644 kg/m, EI = 4450.6 N m^2, Eq. 20: l' = 0.26666 (1 - (t/750)^3));
# the born spring and joint n's give-back change the spring energy by about
# -M_O^2 eps L / (2 EI): the bound is M^2 eps L / EI with the largest M
mx=$(sed -n 's/.*"max_root_moment": {"value": \([^,]*\),.*/\1/p' "$d/s25/summary.json")
awk -F, -v M="$mx" 'NR>1 && $2=="extrusion"{pi=atan2(0,-1); w=pi/180; L=2.5; rho=0.3644; v=0.26666*(1-($1/750)^3)
    T=rho/2*(w*w*L^3/3+v*v*L); e=$8-T; if(e<0)e=-e; if(e>w_)w_=e; n++}
  END{b=M*M*1e-3*2.5/4450.6
    printf "extrusions: %d, |energy jump - OA'"'"'s kinetic energy| at most %.3e J (bound %.3e J)\n", n, w_, b
    exit !(n==57 && w_<b)}' "$d/s25/events.csv" || fail "an extrusion's energy jump is not OA's kinetic energy"

y5=$(col_at "$d/s5/history.csv" length 130.5 tip_y)
y25=$(col_at "$d/s25/history.csv" length 130.5 tip_y)
echo "tip at 130.5 m: $y5 m (L = 5 m), $y25 m (L = 2.5 m); converged -16.344 m"
within "$y5" -16.344 0.01 || fail "L = 5 m: tip $y5 m not within 1% of -16.344 m"
within "$y25" -16.344 0.002 || fail "L = 2.5 m: tip $y25 m not within 0.2% of -16.344 m"
for q in max_root_moment max_axial_force max_base_force max_base_moment; do
  a=$(sed -n "s/.*\"$q\": {\"value\": \([^,]*\),.*/\1/p" "$d/s5/summary.json")
  b=$(sed -n "s/.*\"$q\": {\"value\": \([^,]*\),.*/\1/p" "$d/s25/summary.json")
  echo "$q: $a (L = 5 m), $b (L = 2.5 m)"
  within "$a" "$b" 0.02 || fail "$q: $a and $b differ by more than 2%"
done
grep -q '"warnings": \[\]' "$d/s25/summary.json" || fail "smooth root at L = 2.5 m: warnings $(grep warnings "$d/s25/summary.json")"

rp=$(sed -n 's/.*"max_remap_residual_pos": \([^,]*\),.*/\1/p' "$d/r5/summary.json")
yr=$(col_at "$d/r5/history.csv" length 133 tip_y)
echo "retraction, L = 5 m: largest remap residual $rp m, tip at 133 m $yr m (converged 25.62 m)"
awk -v r="$rp" 'BEGIN{exit !(r < 1e-12)}' || fail "retraction remap residual $rp m"
within "$yr" 25.62 0.015 || fail "retraction: tip $yr m not within 1.5% of 25.62 m"
echo "smooth_root: OK"
