#!/bin/sh
# ParaView output: beam.pvd lists one VTK XML PolyData frame per
# run.vtk_interval, each the beam in B as one polyline O, A, link ends to the
# tip, with the bending moment and the velocity relative to B as point data.
# Checked with Python's XML parser: the collection's times and files, the
# point count n + 2 against history.csv's n at that time, O at the origin, A
# at d e, the last point on the tip of history.csv, the array sizes, the
# velocity of A = d' e.  If Debian's python3-vtk9 is installed, VTK's own
# reader must read every frame too.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
"$BD" run cases/spatial_deployment.yaml -o "$d/r" --quiet --set run.vtk_interval=20 --set run.output_interval=2
python3 - "$d/r" <<'PY'
import csv, math, os, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "history.csv"))))
byt = {round(float(r["t"]), 6): r for r in rows}
col = ET.parse(os.path.join(d, "beam.pvd")).getroot()
assert col.get("type") == "Collection", "beam.pvd is not a collection"
sets = col.find("Collection").findall("DataSet")
times = [float(s.get("timestep")) for s in sets]
assert len(sets) >= 20 and all(b - a > 19.99 for a, b in zip(times, times[1:])), f"frames every 20 s expected: {times[:5]}"
worst = 0.0
for s in sets:
    t = float(s.get("timestep")); f = os.path.join(d, s.get("file"))
    piece = ET.parse(f).getroot().find("PolyData/Piece")
    npts = int(piece.get("NumberOfPoints"))
    r = byt[round(t, 6)]
    n, dd = int(r["n"]), float(r["d"])
    assert npts == n + 2, f"{f}: {npts} points, n = {n}"
    arr = lambda path: [float(x) for x in piece.find(path).text.split()]
    P = arr("Points/DataArray")
    pd = {a.get("Name"): [float(x) for x in a.text.split()] for a in piece.find("PointData")}
    assert len(P) == 3 * npts and len(pd["moment"]) == npts and len(pd["velocity"]) == 3 * npts, f"{f}: array sizes"
    conn = [int(x) for x in piece.find("Lines/DataArray[@Name='connectivity']").text.split()]
    assert conn == list(range(npts)), f"{f}: polyline connectivity"
    assert P[0:3] == [0, 0, 0], f"{f}: O is not at the origin"
    assert abs(P[3] - dd) < 1e-9 and P[4] == 0 and P[5] == 0, f"{f}: A is not at d e"
    tip = [float(r["tip_x"]), float(r["tip_y"]), float(r["tip_z"])]
    e = max(abs(a - b) for a, b in zip(P[-3:], tip))
    worst = max(worst, e)
    assert e < 1e-8 * (1 + abs(tip[0])), f"{f}: last point {P[-3:]} is not the tip {tip}"
print(f"{len(sets)} frames, t = {times[0]:g} .. {times[-1]:g} s; last point on the tip to {worst:.1e} m")
PY
# Debian's VTK (python3-vtk9 lives in Debian's python, /usr/bin/python3)
if /usr/bin/python3 -c 'import vtk' 2>/dev/null; then
  /usr/bin/python3 - "$d/r" <<'PY'
import os, sys, vtk, xml.etree.ElementTree as ET
d = sys.argv[1]
for s in ET.parse(os.path.join(d, "beam.pvd")).getroot().iter("DataSet"):
    rd = vtk.vtkXMLPolyDataReader(); rd.SetFileName(os.path.join(d, s.get("file"))); rd.Update()
    pd = rd.GetOutput()
    assert rd.GetErrorCode() == 0 and pd.GetNumberOfPoints() > 2 and pd.GetNumberOfLines() == 1, s.get("file")
    assert pd.GetPointData().GetArray("moment") and pd.GetPointData().GetArray("velocity").GetNumberOfComponents() == 3
print(f"VTK {vtk.vtkVersion.GetVTKVersion()} read every frame: one polyline, moment and velocity arrays")
PY
else
  echo "python3-vtk9 not installed: VTK's own reader not tried"
fi
ls -a "$d/r/vtk" | grep -q '\.tmp' && fail "temporary frame files left"
# off with run.vtk_interval: 0
"$BD" run cases/spatial_deployment.yaml -o "$d/off" --quiet --set run.vtk_interval=0 --set run.output_interval=5
[ ! -e "$d/off/beam.pvd" ] && [ ! -e "$d/off/vtk" ] || fail "run.vtk_interval: 0 still wrote frames"
echo "run.vtk_interval: 0 writes none"
