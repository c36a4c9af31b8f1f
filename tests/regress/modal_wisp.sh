#!/bin/sh
# Premature linearization: the WISP extrusion (base spinning at
# 1 deg/s) with the modal model of Ref. 10, which keeps the centrifugal
# softening -w^2 v and drops the centrifugal stiffening.  At 130.5 m its
# first frequency falls below the non-spinning one and its tip deflection is
# about twice the order-n chain's (which has the stiffening).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
c=cases/wisp_extrusion.yaml
"$BD" run $c -o "$d/o" --quiet
"$BD" run $c -o "$d/m" --quiet --method modal
t=$(col_at "$d/o/history.csv" length 130.5 t)
yo=$(col_at "$d/o/history.csv" length 130.5 tip_y); ym=$(col_at "$d/m/history.csv" length 130.5 tip_y)
fo=$("$BD" modes $c --t "$t" --count 1); fm=$("$BD" modes $c --t "$t" --count 1 --method modal)
fo0=$("$BD" modes $c --t "$t" --count 1 --set 'base.rotation.omega=[0,0,0]')
fm0=$("$BD" modes $c --t "$t" --count 1 --method modal --set 'base.rotation.omega=[0,0,0]')
echo "at 130.5 m (t = $t s): tip y order-n $yo m, modal $ym m"
echo "  first frequency spinning / not: order-n $fo / $fo0 Hz, modal $fm / $fm0 Hz"
awk -v a="$fo" -v b="$fo0" 'BEGIN{exit !(a > 1.02*b)}' || fail "order-n: no centrifugal stiffening"
awk -v a="$fm" -v b="$fm0" 'BEGIN{exit !(a < 0.8*b)}' || fail "modal: no centrifugal softening"
within "$fm0" "$fo0" 0.05 || fail "without spin the two models should agree within 5%"
awk -v a="$ym" -v b="$yo" 'BEGIN{exit !(a*b > 0 && a/b > 1.5)}' || fail "modal deflection not well above the order-n one"
# far outside the linear model's range (the tip deflects by more than the
# length at the end), the run says so; the order-n run does not
grep -q '"--method modal: the tip deflects by' "$d/m/summary.json" || fail "modal: no small-deflection warning in summary.json"
if grep -q 'the modal model.s small-deflection' "$d/o/summary.json"; then fail "order-n run warned as modal"; fi
echo "  the modal run warns that its small-deflection assumption does not hold"
