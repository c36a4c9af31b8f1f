#!/bin/sh
# `boomdyn modes` against closed-form frequencies.
# Fixed cantilever, rho = 0.5 kg/m, EI = 50 N m^2, l = 2 m, tip mass M = 0.5 kg,
# tip rotary inertia J = 0.02 kg m^2.  Euler-Bernoulli frequency equation
# (clamped at 0; at the tip EI W''' + M w^2 W = 0, EI W'' - J w^2 W' = 0, the
# natural boundary conditions of Hamilton's principle with the tip body):
# with W = C1 (cosh bx - cos bx) + C2 (sinh bx - sin bx), lambda = b l,
# m = M/(rho l), j = J/(rho l^3), the 2x2 determinant
#   | (sh - s) + m lambda (ch - c)       (ch + c) + m lambda (sh - s)      |
#   | (ch + c) - j lambda^3 (sh + s)     (sh + s) - j lambda^3 (ch - c)    | = 0
# and w = lambda^2 sqrt(EI / (rho l^4)).  Roots by bisection (awk, below).
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
cat > "$d/cant.yaml" <<'YAML'
name: cantilever_tip_body
beam:
  model: planar
  links: 40
  segment_length: 0.05
  rho: 0.5
  EI: 50
  tip:
    mass: 0.5
    inertia: [0.02, 0.02, 0.02]
run:
  t_end: 1
YAML
awk 'function ch(x){return (exp(x)+exp(-x))/2} function sh(x){return (exp(x)-exp(-x))/2}
  function det(L,  a11,a12,a21,a22) {
    a11 = (sh(L)-sin(L)) + mu*L*(ch(L)-cos(L)); a12 = (ch(L)+cos(L)) + mu*L*(sh(L)-sin(L))
    a21 = (ch(L)+cos(L)) - j*L^3*(sh(L)+sin(L)); a22 = (sh(L)+sin(L)) - j*L^3*(ch(L)-cos(L))
    return (a11*a22 - a12*a21) / ch(L)^2 }
  BEGIN { rho=0.5; EI=50; l=2; M=0.5; J=0.02; mu=M/(rho*l); j=J/(rho*l^3); pi=atan2(0,-1)
    h=1e-3; k=0; p=det(h)
    for (x=2*h; x<10 && k<2; x+=h) { v=det(x); if (p*v<0) { lo=x-h; hi=x
        for (i=0;i<80;i++) { mid=(lo+hi)/2; if (det(lo)*det(mid)<=0) hi=mid; else lo=mid }
        k++; printf "%.12g\n", (lo*lo*sqrt(EI/(rho*l^4)))/(2*pi) }; p=v } }' > "$d/exact"
[ "$(wc -l < "$d/exact")" -eq 2 ] || fail "frequency equation: expected two roots"
"$BD" modes "$d/cant.yaml" --count 2 > "$d/ordern"
"$BD" modes "$d/cant.yaml" --count 1 --method modal > "$d/modal"
paste "$d/exact" "$d/ordern" | awk '{printf "  Euler-Bernoulli %.6f Hz, order-n 40 links %.6f Hz (%+.3f%%)\n", $1, $2, 100*($2-$1)/$1}'
paste "$d/exact" "$d/modal" | awk 'NR==1{printf "  Euler-Bernoulli %.6f Hz, modal 3 modes %.6f Hz (%+.4f%%)\n", $1, $2, 100*($2-$1)/$1}'
for i in 1 2; do
  within "$(sed -n ${i}p "$d/ordern")" "$(sed -n ${i}p "$d/exact")" 0.01 || fail "order-n mode $i not within 1%"
done
within "$(sed -n 1p "$d/modal")" "$(sed -n 1p "$d/exact")" 0.01 || fail "modal mode 1 not within 1%"
# the modal Ritz estimate converges from above: 6 modes to 1e-6
f6=$("$BD" modes "$d/cant.yaml" --count 1 --method modal --set beam.modes=6)
within "$f6" "$(sed -n 1p "$d/exact")" 1e-6 || fail "modal, 6 modes: $f6 Hz not within 1e-6"

# With shear: kappa A G = 500 N (7.5% of the tip-load deflection), rotary
# inertia of the section rho I/A = rho D^2/16 for a 20 mm solid section.
# Timoshenko's frequency equation (kappa A G (V'' - P') + rho w^2 V = 0,
# EI P'' + kappa A G (V' - P) + rho_I w^2 P = 0; clamped V = P = 0; at the tip
# kappa A G (V' - P) = M w^2 V and EI P' = J w^2 P): with V = e^(k x),
# a b K^2 + w^2 (a rho_I + rho b) K + rho w^2 (rho_I w^2 - a) = 0 in K = k^2
# (a = kappa A G, b = EI), one root alpha^2 > 0 and one -beta^2 < 0 below
# the cut-off; V = C1 ch + C2 sh + C3 c + C4 s, P = l1 (C1 sh + C2 ch) +
# l2 (C3 s - C4 c), l1 = (a alpha^2 + rho w^2)/(a alpha),
# l2 = (rho w^2 - a beta^2)/(a beta); the clamp gives C3 = -C1 and
# (C2, C4) = (l2, l1) t; the two tip conditions in (C1, t) give the 2x2
# determinant, its roots by bisection in w.
awk 'function ch(x){return (exp(x)+exp(-x))/2} function sh(x){return (exp(x)-exp(-x))/2}
  function det(w,  w2,A,B,C,D,al,be,l1,l2,k,C1,C2,C3,C4,V,Vp,P,Pp,e1,e2) {
    w2=w*w; A=a*b; B=w2*(a*r+m*b); C=m*w2*(r*w2-a); D=sqrt(B*B-4*A*C)
    al=sqrt((-B+D)/(2*A)); be=sqrt((B+D)/(2*A))
    l1=(a*al*al+m*w2)/(a*al); l2=(m*w2-a*be*be)/(a*be)
    for (k=1;k<=2;k++) { C1=(k==1); C2=(k==2)*l2; C3=-C1; C4=(k==2)*l1
      V=C1*ch(al*l)+C2*sh(al*l)+C3*cos(be*l)+C4*sin(be*l)
      Vp=al*(C1*sh(al*l)+C2*ch(al*l))+be*(-C3*sin(be*l)+C4*cos(be*l))
      P=l1*(C1*sh(al*l)+C2*ch(al*l))+l2*(C3*sin(be*l)-C4*cos(be*l))
      Pp=l1*al*(C1*ch(al*l)+C2*sh(al*l))+l2*be*(C3*cos(be*l)+C4*sin(be*l))
      e1[k]=a*(Vp-P)-M*w2*V; e2[k]=b*Pp-J*w2*P }
    return (e1[1]*e2[2]-e1[2]*e2[1])/ch(al*l)^2 }
  BEGIN { a=500; b=50; m=0.5; r=0.5*0.02^2/16; M=0.5; J=0.02; l=2; pi=atan2(0,-1)
    h=0.01; k=0; p=det(h)
    for (x=2*h; x<100 && k<2; x+=h) { v=det(x); if (p*v<0) { lo=x-h; hi=x
        for (i=0;i<80;i++) { mid=(lo+hi)/2; if (det(lo)*det(mid)<=0) hi=mid; else lo=mid }
        k++; printf "%.12g\n", lo/(2*pi) }; p=v } }' > "$d/timo"
[ "$(wc -l < "$d/timo")" -eq 2 ] || fail "Timoshenko frequency equation: expected two roots"
t1=$(sed -n 1p "$d/timo"); t2=$(sed -n 2p "$d/timo")
sh="--set beam.section.shape=solid --set beam.section.diameter=0.02 --set beam.shear.kappa=1 --set beam.shear.G=500 --set beam.shear.area=1"
# shellcheck disable=SC2086
"$BD" modes "$d/cant.yaml" --count 1 --method modal $sh > "$d/t3"
# shellcheck disable=SC2086
"$BD" modes "$d/cant.yaml" --count 2 --method modal --set beam.modes=6 $sh > "$d/t6"
# shellcheck disable=SC2086
o40=$("$BD" modes "$d/cant.yaml" --count 2 $sh | tr '\n' ' ')
# shellcheck disable=SC2086
o80=$("$BD" modes "$d/cant.yaml" --count 1 $sh --set beam.links=80 --set beam.segment_length=0.025)
o1=${o40%% *}
oex=$(awk -v a="$o1" -v b="$o80" 'BEGIN{printf "%.9g", 2*b-a}')
echo "  Timoshenko: $t1, $t2 Hz; modal 3 modes $(cat "$d/t3"); 6 modes $(tr '\n' ' ' < "$d/t6")"
echo "  order-n with the Eq. 18 root spring: 40 links $o40; 80 links $o80; first extrapolated $oex Hz"
within "$(cat "$d/t3")" "$t1" 0.01 || fail "Timoshenko modal, 3 modes: first not within 1%"
within "$(sed -n 1p "$d/t6")" "$t1" 1e-6 || fail "Timoshenko modal, 6 modes: first not within 1e-6"
within "$(sed -n 2p "$d/t6")" "$t2" 1e-5 || fail "Timoshenko modal, 6 modes: second not within 1e-5"
within "$o1" "$t1" 0.01 || fail "order-n (Eq. 18), 40 links: first not within 1% of Timoshenko"
within "$oex" "$t1" 0.002 || fail "order-n (Eq. 18), extrapolated: first not within 0.2% of Timoshenko"
awk -v a="$t1" -v b="$(sed -n 1p "$d/exact")" 'BEGIN{exit !(a < 0.97*b)}' || fail "shear did not lower the first frequency by 3%"

# Base spin held (centrifugal stiffening): the order-n frequency rises, the
# modal one (premature linearization, no geometric stiffening) falls.
sp="--set base.rotation.type=constant --set base.rotation.omega=[0,0,4]"
# shellcheck disable=SC2086
os=$("$BD" modes "$d/cant.yaml" --count 1 $sp)
# shellcheck disable=SC2086
ms=$("$BD" modes "$d/cant.yaml" --count 1 --method modal $sp)
echo "  spinning at 4 rad/s: order-n $os Hz, modal $ms Hz"
awk -v o="$os" -v m="$ms" -v e="$(sed -n 1p "$d/exact")" 'BEGIN{exit !(o > 1.02*e && m < 0.9*e)}' ||
  fail "spin: expected order-n stiffening and modal softening"

# outside the modal model: exit 2 with a reason
set +e
"$BD" modes cases/chain20_release.yaml --method modal > /dev/null 2> "$d/err"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "planar beam" "$d/err" || fail "modal on a chain: expected exit 2, got $rc"
echo "ok"
