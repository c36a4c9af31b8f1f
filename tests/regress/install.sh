#!/bin/sh
# make install PREFIX=...: the binary, the library, the header,
# the man page, the plot scripts and boomdyn.pc; a small program
# (examples/embed.c: order-n against dense at a state, a run's energy balance)
# builds against the installed library with
# `pkg-config --cflags --libs boomdyn` and runs; the installed binary finds
# its plot script; the man page renders.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
B=$(dirname "$BD")
make -s install PREFIX="$d/usr" BUILD="$B" > "$d/log" 2>&1 || { cat "$d/log"; fail "make install"; }
for f in bin/boomdyn lib/libboomdyn.a include/boomdyn.h share/man/man1/boomdyn.1 lib/pkgconfig/boomdyn.pc \
         share/boomdyn/scripts/plot.sh share/boomdyn/scripts/converge share/boomdyn/scripts/sweep \
         share/boomdyn/scripts/sweep.sbatch share/boomdyn/scripts/fig3.sh share/boomdyn/scripts/retrieval.sh \
         share/boomdyn/examples/retrieval_controller.c share/boomdyn/examples/embed.c; do
  [ -e "$d/usr/$f" ] || fail "make install did not install $f"
done
export PKG_CONFIG_PATH="$d/usr/lib/pkgconfig"
cflags=$(pkg-config --cflags boomdyn); libs=$(pkg-config --libs boomdyn)
echo "pkg-config: $cflags $libs"
cc -std=c11 -Wall -Wextra -Wpedantic -Werror examples/embed.c $cflags $libs -o "$d/embed" || fail "embed.c does not build against the installed library"
"$d/embed" || fail "the embedded program failed its checks"
"$d/usr/bin/boomdyn" --version | grep -q "boomdyn " || fail "the installed binary does not run"
"$d/usr/bin/boomdyn" run cases/beam_static.yaml -o "$d/run" --quiet
"$d/usr/bin/boomdyn" plot "$d/run" > "$d/plot.log" 2>&1 || { cat "$d/plot.log"; fail "the installed boomdyn plot"; }
ls "$d/run/plots/"*.png > /dev/null || fail "no figures from the installed plot"
MANWIDTH=80 man -l "$d/usr/share/man/man1/boomdyn.1" 2> "$d/man.err" | grep -q "EXIT STATUS" || { cat "$d/man.err"; fail "the man page does not render"; }
[ ! -s "$d/man.err" ] || { cat "$d/man.err"; fail "man warns on boomdyn.1"; }
[ "$(ls "$d/usr/share/boomdyn/cases/"*.yaml | wc -l)" -eq "$(ls cases/*.yaml | wc -l)" ] || fail "make install did not install every case"
# everything installed works from another folder, with the installed binary only
src=$PWD
mkdir "$d/elsewhere"
(
  cd "$d/elsewhere"
  PATH="$d/usr/bin:/usr/bin:/bin"; export PATH
  s="$d/usr/share/boomdyn"
  "$s/scripts/retrieval.sh" --out r > r.log 2>&1 || { cat r.log; fail "the installed retrieval.sh"; }
  [ -s r/retrieval.png ] || fail "the installed retrieval.sh drew no figure"
  boomdyn sweep "$s/cases/beam_static.yaml" run.t_end=0.5,1 -o sw > sw.log 2>&1 || { cat sw.log; fail "boomdyn sweep, installed"; }
  [ "$(wc -l < sw/summary.csv)" -eq 3 ] || fail "boomdyn sweep, installed: summary.csv has not two rows"
  "$s/scripts/fig3.sh" --help > /dev/null || fail "the installed fig3.sh --help"
  # a controller plugin built with the documented line against the installed header
  cc -fPIC -shared $(pkg-config --cflags boomdyn) "$s/examples/retrieval_controller.c" -o libctl.so -lm ||
    fail "the documented plugin compile line"
  [ -s libctl.so ] || fail "no plugin library"
) || exit 1
cd "$src"
echo "installed, embedded, plotted, man page renders; retrieval.sh, boomdyn sweep and a plugin build from another folder"
