#!/bin/sh
# A run touches nothing outside its folder and deletes nothing it did not
# write (a run folder may be shared or planted with links):
# - a folder with no DIR/.boomdyn mark that holds files named like a run's
#   results (the user's own) is refused, its files intact; --force uses it;
#   one that holds only other files (a log the shell opened there) is used;
# - symbolic links planted in a run folder are not followed: the lock, the
#   mark, vtk/ and plots/ as links are refused (exit 2), the victims intact;
#   case.yaml as a link is replaced by the run's file, its target intact;
# - a restart.yaml run into its own folder (with -o, or by the default
#   out/NAME) is refused, and the results it would continue stay.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
BD=$(cd "$(dirname "$BD")" && pwd)/$(basename "$BD"); root=$(pwd)
C="$root/cases/chain20_release.yaml"
refused() { # dir what [--force]: a run into dir exits 2 with what in its message
  set +e; "$BD" run "$C" --set run.t_end=0.2 -o "$1" --quiet ${3:-} 2> "$d/err"; rc=$?; set -e
  [ "$rc" -eq 2 ] || fail "$2: exit $rc, expected 2"
  grep -q "$2" "$d/err" || fail "$2: message $(cat "$d/err")"
}
# 6. the user's folder
u="$d/mine"; mkdir -p "$u/plots" "$u/vtk"
for f in history.csv summary.json plots/energy.png vtk/beam_00001.vtp notes.txt; do echo mine > "$u/$f"; done
refused "$u" "is not a boomdyn run folder"
for f in history.csv summary.json plots/energy.png vtk/beam_00001.vtp notes.txt; do
  [ "$(cat "$u/$f")" = mine ] || fail "the refused run touched $f"
done
"$BD" run "$C" --set run.t_end=0.2 -o "$u" --quiet --force
[ -f "$u/.boomdyn" ] && grep -q '"case": "chain20_release"' "$u/summary.json" || fail "--force did not run"
[ "$(cat "$u/notes.txt")" = mine ] || fail "--force removed a file boomdyn does not write"
l="$d/logged"; mkdir "$l"; echo log > "$l/run.log"
"$BD" run "$C" --set run.t_end=0.2 -o "$l" --quiet || fail "a folder holding only a log was refused"
[ "$(cat "$l/run.log")" = log ] || fail "the log was touched"
echo "ok  an unmarked folder with results-like files is refused, intact; --force uses it; a log alone is fine"
# 5. links planted in a run folder
r="$d/run"; "$BD" run "$C" --set run.t_end=0.2 -o "$r" --quiet
echo victim > "$d/victim"; mkdir "$d/elsewhere"; echo theirs > "$d/elsewhere/beam_00001.vtp"
ln -s "$d/victim" "$r/.boomdyn.lock"; refused "$r" ".boomdyn.lock is a symbolic link"; rm "$r/.boomdyn.lock"
mv "$r/.boomdyn" "$d/mark"; ln -s "$d/victim" "$r/.boomdyn"; refused "$r" "is not a boomdyn run folder"
refused "$r" ".boomdyn is a symbolic link" --force
rm "$r/.boomdyn"; mv "$d/mark" "$r/.boomdyn"
rm -rf "$r/vtk"; ln -s "$d/elsewhere" "$r/vtk"; refused "$r" "vtk is a symbolic link"; rm "$r/vtk"
mkdir -p "$d/elsewhere/p"; echo theirs > "$d/elsewhere/p/energy.png"; ln -s "$d/elsewhere/p" "$r/plots"
refused "$r" "plots is a symbolic link"; rm "$r/plots"
rm "$r/case.yaml"; ln -s "$d/victim" "$r/case.yaml"
"$BD" run "$C" --set run.t_end=0.2 -o "$r" --quiet
[ -f "$r/case.yaml" ] && [ ! -L "$r/case.yaml" ] || fail "case.yaml is still a link"
[ "$(cat "$d/victim")" = victim ] || fail "the lock, the mark or case.yaml wrote through a link"
[ "$(cat "$d/elsewhere/beam_00001.vtp")" = theirs ] && [ "$(cat "$d/elsewhere/p/energy.png")" = theirs ] ||
  fail "the cleanup removed or changed a file through a link"
# every name the run writes, planted as a link to a file outside: a
# continued run (which keeps the folder's files) refuses the links it would
# read or write through, and nothing outside is touched either way
for f in .history.csv.tmp .summary.json.tmp .restart.yaml.tmp .units.csv.tmp .segments.csv.tmp \
         .history.csv.ckpt .restart_state.csv.tmp; do ln -s "$d/victim" "$r/$f"; done
"$BD" run "$C" --set run.t_end=0.2 -o "$r" --quiet
[ "$(cat "$d/victim")" = victim ] || fail "a run wrote through a link planted as a temporary"
ln -s "$d/victim" "$r/.history.csv.tmp"; ln -s "$d/victim" "$r/.units.csv.tmp"
set +e; "$BD" continue "$r" --t-end 0.4 --quiet 2> "$d/err"; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "symbolic link" "$d/err" || fail "continue through a planted link: exit $rc, $(cat "$d/err")"
[ "$(cat "$d/victim")" = victim ] || fail "continue wrote through a link planted as a temporary"
rm -f "$r/.history.csv.tmp" "$r/.units.csv.tmp"
echo "ok  links in the run folder: refused or replaced, never followed"
# 7. a restart into its own folder
set +e; "$BD" run "$r/restart.yaml" -o "$r" --quiet 2> "$d/err"; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "would delete the results it continues" "$d/err" || fail "restart into its folder: exit $rc, $(cat "$d/err")"
[ -f "$r/history.csv" ] && [ -f "$r/restart.yaml" ] || fail "the refused restart removed results"
mkdir "$d/w"; cd "$d/w"
"$BD" run "$C" --set run.t_end=0.2 --quiet
set +e; "$BD" run out/chain20_release/restart.yaml --quiet 2> "$d/err"; rc=$?; set -e
cd "$root"
[ "$rc" -eq 2 ] || fail "restart into its default folder: exit $rc"
[ -f "$d/w/out/chain20_release/history.csv" ] || fail "the refused default restart removed results"
"$BD" run "$r/restart.yaml" -o "$d/cont" --quiet --set run.t_end=0.4 || fail "a restart into another folder"
echo "ok  a restart into its own folder is refused, the results kept; into another folder it runs"
echo "run_folder: OK"
