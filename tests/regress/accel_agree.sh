#!/bin/sh
# `boomdyn accel` through the command line: order-n and dense agree to 1e-10
# relative on random states for every case in cases/ that runs at a fixed chain
# (with control: the thrust and l'' of its law at that state); a tree of
# booms at t = 300 s, with the base's state.
set -eu
. tests/regress/lib.sh
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for c in cases/*.yaml; do
  # a tree of booms (beams:): the state is every boom's q, u and then the
  # base's (check's "state: S numbers"); u' of every boom, a_O and alpha_B
  if grep -q '^beams:' "$c"; then
    S=$("$BD" check "$c" --t 300 | sed -n 's/^state: \([0-9]*\) numbers.*/\1/p')
    [ -n "$S" ] || fail "$c: check printed no state size"
    for seed in 1 2 3; do
      awk -v n="$S" -v s="$seed" 'BEGIN{srand(s); for(i=0;i<n;i++) printf "%.17g\n", 2*rand()-1}' > "$tmp/y"
      "$BD" accel "$c" --t 300 --method ordern < "$tmp/y" > "$tmp/o" || fail "$c: accel ordern"
      "$BD" accel "$c" --t 300 --method dense < "$tmp/y" > "$tmp/d" || fail "$c: accel dense"
      [ "$(wc -l < "$tmp/o")" -eq "$(wc -l < "$tmp/d")" ] && [ -s "$tmp/o" ] || fail "$c: accel line counts"
      r=$(maxrel "$tmp/o" "$tmp/d")
      echo "$c seed $seed: a tree, state of $S numbers at t = 300 s, max relative difference $r"
      awk -v r="$r" 'BEGIN{exit !(r <= 1e-10)}' || fail "$c: order-n vs dense $r > 1e-10"
    done
    continue
  fi
  N=$("$BD" check "$c" | awk -F': ' '/^bodies N/{print $2}')
  [ -n "$N" ] || fail "$c: check printed no body count"
  t=0.7 # a feedback deployment's state is known at its start only
  if "$BD" check "$c" | grep -q '^deployment: feedback'; then t=0; fi
  for seed in 1 2 3; do
    awk -v n="$N" -v s="$seed" 'BEGIN{srand(s); for(i=0;i<2*n;i++) printf "%.17g\n", 2*rand()-1}' > "$tmp/y"
    "$BD" accel "$c" --t $t --method ordern < "$tmp/y" > "$tmp/o" || fail "$c: accel ordern"
    "$BD" accel "$c" --t $t --method dense < "$tmp/y" > "$tmp/d" || fail "$c: accel dense"
    [ "$(wc -l < "$tmp/o")" -eq "$N" ] || fail "$c: expected $N lines"
    r=$(maxrel "$tmp/o" "$tmp/d")
    echo "$c seed $seed: N = $N, max relative difference $r"
    awk -v r="$r" 'BEGIN{exit !(r <= 1e-10)}' || fail "$c: order-n vs dense $r > 1e-10"
  done
done
