#!/bin/sh
# Every output has its unit: DIR/units.csv (file,column,unit) has a row for
# every column of every CSV a run writes and for every value of its
# summary.json, on a deploying beam with probes, a controlled tether (thrust
# columns), a spatial beam with run.frequencies, and a chain.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/wisp_extrusion.yaml -o "$d/w" --quiet --set run.output_interval=10 --set run.frequencies=3
"$BD" run cases/tether_retrieval_controlled.yaml -o "$d/t" --quiet
"$BD" run cases/spinup_spatial.yaml -o "$d/s" --quiet --set run.t_end=20
"$BD" run cases/chain20_release.yaml -o "$d/c" --quiet --set run.t_end=0.5
python3 - "$d" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
for r in ("w", "t", "s", "c"):
    u = {}
    for row in csv.DictReader(open(f"{d}/{r}/units.csv")):
        u.setdefault(row["file"], {})[row["column"]] = row["unit"]
    n = 0
    for f in sorted(os.listdir(f"{d}/{r}")):
        if f.endswith(".csv") and f not in ("units.csv", "segments.csv"):
            head = open(f"{d}/{r}/{f}").readline().strip().split(",")
            missing = [c for c in head if c not in u.get(f, {})]
            assert not missing, f"{r}/{f}: no unit for {missing}"
            n += len(head)
    s = json.load(open(f"{d}/{r}/summary.json"))
    def walk(obj, path):
        global n
        if isinstance(obj, dict):
            if path in u["summary.json"]: return  # a unit for the whole object (counts)
            for k, v in obj.items(): walk(v, f"{path}.{k}" if path else k)
        elif isinstance(obj, list):
            for v in obj: walk(v, path)
        elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
            assert path in u["summary.json"], f"{r}/summary.json: no unit for {path}"
            n += 1
    walk(s, "")
    print(f"ok  {r}: {n} columns and summary values, each with its unit")
PY
echo "units: OK"
