# Sourced by the scripts that run boomdyn (fig3.sh, retrieval.sh), with
# $here their folder: where the binary and the shipped cases are, in the
# source tree and where `make install` put them.
# shellcheck shell=sh

# the binary: the one that ran us ($BOOMDYN_BIN), the source tree's build/,
# an installed PREFIX/bin beside PREFIX/share/boomdyn/scripts, or PATH
find_bin() {
  for c in "${BOOMDYN_BIN:-}" "$here/../build/boomdyn" "$here/../../../bin/boomdyn" "$(command -v boomdyn || true)"; do
    [ -n "$c" ] && [ -x "$c" ] && { echo "$c"; return; }
  done
  echo build/boomdyn
}
# a shipped case: ./cases/NAME, else the source tree's or the installed cases/
case_of() { for c in "cases/$1" "$here/../cases/$1"; do [ -f "$c" ] && { echo "$c"; return; }; done; echo "cases/$1"; }
