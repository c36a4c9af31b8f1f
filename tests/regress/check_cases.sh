#!/bin/sh
# Every shipped case validates and compiles.
set -eu
. tests/regress/lib.sh
for c in cases/*.yaml; do
  "$BD" check "$c" > /dev/null || fail "$c does not check"
  echo "$c ok"
done
