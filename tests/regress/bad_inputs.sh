#!/bin/sh
# Every bad case file exits 2 with a message that names the file.
set -eu
. tests/regress/lib.sh
n=0
for c in tests/bad/*.yaml tests/bad/does_not_exist.yaml; do
  set +e
  msg=$("$BD" check "$c" 2>&1 >/dev/null); rc=$?
  set -e
  [ $rc -eq 2 ] || fail "$c: exit $rc, expected 2"
  case "$msg" in *"$c"*) ;; *) fail "$c: message does not name the file: $msg" ;; esac
  echo "$c -> $msg"
  n=$((n+1))
done
[ $n -ge 5 ] || fail "only $n bad inputs"
