#!/bin/sh
# ParaView frames of a tree (beams:): beam.pvd lists one VTK XML PolyData
# frame per run.vtk_interval, each with one piece per boom (point data boom =
# its index, 1..K in the case's order) and one for B's box (boom = 0), in N
# for a free B and in B for a prescribed one.  Checked on each frame, with
# Python's XML parser, against history.csv's row at the frame's time:
#  - each boom's polyline length (from its points) is its length column, to
#    1e-9 relative, and its point count n + 2;
#  - its first point is its exit o_k carried into the frame (r_O + C_NB o_k,
#    C_NB from history's base angle or quaternion and r_O from base_x.. for a
#    free B; o_k itself for a prescribed B), its last point the tip of
#    history.csv (B's frame) carried the same way;
#  - B's box is centred at B's mass centre (r_O + C_NB com) and, as a uniform
#    solid of B's mass, has B's central inertia (base.inertia, a full matrix
#    in the spatial case: the box's axes are its principal axes);
# on the planar wire-boom case (free B, 4 booms deploying), a spatial tree on
# a tumbling free B, and a spatial tree on a spinning prescribed B.  A rerun
# into the folder without frames (run.vtk_interval: 0) leaves none; a frame
# that cannot be written ends the run with exit 1 and names it.  If
# Debian's python3-vtk9 is installed, VTK's reader must read every frame: K
# polylines and B's 6 faces.
set -eu
. tests/regress/lib.sh
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
cat > "$d/sp.yaml" <<'YAML'
base: {dynamics: free, mass: 20, com: [0.02, -0.01, 0.03], initial: {omega: [0.05, 0.02, 0.1]},
       inertia: [[0.3, 0.02, -0.01], [0.02, 0.4, 0.015], [-0.01, 0.015, 0.2]]}
beams:
  - {name: a, model: spatial, exit: [0.1, 0, 0], direction: [1, 0, 0], segment_length: 0.5, rho: 0.05, EI: 100,
     tip: {mass: 0.1}, deployment: {law: profile, times: [0, 8], lengths: [0.5, 2], rates: [0, 0]}}
  - {name: b, model: spatial, exit: [0, 0, 0.15], direction: [0, 0.6, 0.8], normal: [1, 0, 0], segment_length: 0.5,
     rho: 0.05, EI: 100, deployment: {law: profile, times: [0, 8], lengths: [0.5, 1.5], rates: [0, 0]}}
run: {t_end: 10, output_interval: 0.1, vtk_interval: 0.5, rtol: 1e-10, atol: 1e-12}
YAML
cat > "$d/pre.yaml" <<'YAML'
base: {rotation: {type: constant, omega: [0, 0, 0.3]}}
beams:
  - {name: up, model: spatial, exit: [0.5, 0.2, 0], direction: [0.6, 0, 0.8], segment_length: 1, rho: 0.1, EI: 50,
     deployment: {law: profile, times: [0, 6], lengths: [1, 4.5], rates: [0, 0]}}
  - {name: side, model: spatial, exit: [-0.4, 0, 0.1], direction: [-1, 0, 0], segment_length: 1, rho: 0.1, EI: 50,
     links: 3}
run: {t_end: 8, output_interval: 0.1, vtk_interval: 1, rtol: 1e-9, atol: 1e-11}
YAML
"$BD" run cases/spinning_wire_booms.yaml -o "$d/w" --quiet --set run.t_end=120 --set run.vtk_interval=5
"$BD" run "$d/sp.yaml" -o "$d/sp" --quiet
"$BD" run "$d/pre.yaml" -o "$d/pre" --quiet
python3 - "$d" <<'PY'
import csv, math, os, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
def rot_b3(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]
def quat(q):
    n = math.sqrt(sum(x * x for x in q)); a, b, c, e = (x / n for x in q)
    return [[1 - 2 * (c * c + e * e), 2 * (b * c - a * e), 2 * (b * e + a * c)],
            [2 * (b * c + a * e), 1 - 2 * (b * b + e * e), 2 * (c * e - a * b)],
            [2 * (b * e - a * c), 2 * (c * e + a * b), 1 - 2 * (b * b + c * c)]]
mv = lambda C, x: [sum(C[i][j] * x[j] for j in range(3)) for i in range(3)]
def check(run, names, exits, free, planar, mass=None, com=None, inertia=None, every=None):
    rows = list(csv.DictReader(open(os.path.join(d, run, "history.csv"))))
    byt = {round(float(r["t"]), 9): r for r in rows}
    sets = ET.parse(os.path.join(d, run, "beam.pvd")).getroot().find("Collection").findall("DataSet")
    times = [float(s.get("timestep")) for s in sets]
    assert times[0] == float(rows[0]["t"]) and all(abs(b - a - every) < 1e-9 for a, b in zip(times, times[1:])), \
        f"{run}: frames every {every} s expected, got {times[:4]}"
    assert abs(times[-1] - float(rows[-1]["t"])) < 1e-9 * every, f"{run}: no frame at the end"
    K, wl, wp, wc, wi = len(names), 0.0, 0.0, 0.0, 0.0
    for s in sets:
        t = float(s.get("timestep")); f = os.path.join(d, run, s.get("file")); r = byt[round(t, 9)]
        pieces = ET.parse(f).getroot().findall("PolyData/Piece")
        assert len(pieces) == K + 1, f"{f}: {len(pieces)} pieces, expected {K} booms and B"
        if free and planar:
            C, rO = rot_b3(float(r["base_angle"])), [float(r["base_x"]), float(r["base_y"]), 0.0]
        elif free:
            C, rO = quat([float(r["base_q%d" % i]) for i in range(4)]), [float(r["base_" + c]) for c in "xyz"]
        else:
            C, rO = [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, 0.0]
        into = lambda x: [a + b for a, b in zip(rO, mv(C, x))]
        scale = max(float(r[n + "_length"]) + math.sqrt(sum(c * c for c in o)) for n, o in zip(names, exits))
        for k, (p, n, o) in enumerate(zip(pieces, names, exits)):
            pd = {a.get("Name"): [float(x) for x in a.text.split()] for a in p.find("PointData")}
            P = [float(x) for x in p.find("Points/DataArray").text.split()]
            npts = int(p.get("NumberOfPoints"))
            assert npts == int(r[n + "_n"]) + 2 and len(P) == 3 * npts, f"{f}: boom {n}: {npts} points"
            assert pd["boom"] == [k + 1] * npts and len(pd["moment"]) == npts and len(pd["velocity"]) == 3 * npts, \
                f"{f}: boom {n}: point data"
            pts = [P[3 * i:3 * i + 3] for i in range(npts)]
            L = sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))
            e = abs(L - float(r[n + "_length"])) / float(r[n + "_length"]); wl = max(wl, e)
            assert e < 1e-9, f"{f}: boom {n}: polyline {L!r} m, history's length {r[n + '_length']}"
            tip = into([float(r[n + "_tip_" + c]) for c in "xyz"])
            e = max(max(abs(a - b) for a, b in zip(pts[0], into(o))), max(abs(a - b) for a, b in zip(pts[-1], tip)))
            wp = max(wp, e / scale)
            assert e < 1e-9 * scale, f"{f}: boom {n}: first point {pts[0]} not the exit {into(o)}, or last {pts[-1]} not the tip {tip}"
        b = pieces[K]
        X = [float(x) for x in b.find("Points/DataArray").text.split()]
        assert int(b.get("NumberOfPolys")) == 6 and len(X) == 24, f"{f}: B is not a box of 6 faces"
        assert [int(x) for x in b.find("PointData/DataArray[@Name='boom']").text.split()] == [0] * 8, f"{f}: B's boom index"
        c = [sum(X[3 * v + i] for v in range(8)) / 8 for i in range(3)]
        if free:
            e = max(abs(a - b) for a, b in zip(c, into(com))); wc = max(wc, e)
            assert e < 1e-9 * scale, f"{f}: B's box centred at {c}, B's mass centre at {into(com)}"
            # the uniform solid box: its second moment is 1/3 of its 8 corners' (about the centre), in B's basis
            Y = [[X[3 * v + i] - c[i] for i in range(3)] for v in range(8)]
            Yb = [[sum(C[j][i] * y[j] for j in range(3)) for i in range(3)] for y in Y]
            S = [[mass * sum(y[i] * y[j] for y in Yb) / 24 for j in range(3)] for i in range(3)]
            tr = S[0][0] + S[1][1] + S[2][2]
            J = [[(tr if i == j else 0) - S[i][j] for j in range(3)] for i in range(3)]
            e = max(abs(J[i][j] - inertia[i][j]) for i in range(3) for j in range(3)) / max(map(max, inertia)); wi = max(wi, e)
            assert e < 1e-9, f"{f}: B's box has inertia {J}, B's is {inertia}"
        else:
            lo = [min(X[3 * v + i] for v in range(8)) for i in range(3)]; hi = [max(X[3 * v + i] for v in range(8)) for i in range(3)]
            assert all(lo[i] < o[i] < hi[i] for o in exits + [[0, 0, 0]] for i in range(3)), f"{f}: B's box does not hold O and the exits"
    print(f"{run}: {len(sets)} frames of {K} booms and B, t = {times[0]:g} .. {times[-1]:g} s; polyline length "
          f"to {wl:.1e}, exits and tips to {wp:.1e}" + (f", box centre to {wc:.1e} m, box inertia to {wi:.1e}" if free else ""))
check("w", ["x_plus", "x_minus", "y_plus", "y_minus"], [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]], True, True,
      300.0, [0, 0, 0], [[180, 0, 0], [0, 180, 0], [0, 0, 250]], every=5)
check("sp", ["a", "b"], [[0.1, 0, 0], [0, 0, 0.15]], True, False, 20.0, [0.02, -0.01, 0.03],
      [[0.3, 0.02, -0.01], [0.02, 0.4, 0.015], [-0.01, 0.015, 0.2]], every=0.5)
check("pre", ["up", "side"], [[0.5, 0.2, 0], [-0.4, 0, 0.1]], False, False, every=1)
PY
for r in w sp pre; do ls -a "$d/$r" "$d/$r/vtk" | grep -q '\.tmp' && fail "$r: temporary files left"; done
# Debian's VTK (python3-vtk9 lives in Debian's python, /usr/bin/python3)
if /usr/bin/python3 -c 'import vtk' 2>/dev/null; then
  /usr/bin/python3 - "$d" <<'PY'
import os, sys, vtk, xml.etree.ElementTree as ET
d = sys.argv[1]
for run, K in (("w", 4), ("sp", 2), ("pre", 2)):
    for s in ET.parse(os.path.join(d, run, "beam.pvd")).getroot().iter("DataSet"):
        rd = vtk.vtkXMLPolyDataReader(); rd.SetFileName(os.path.join(d, run, s.get("file"))); rd.Update()
        pd = rd.GetOutput(); b = pd.GetPointData().GetArray("boom")
        assert rd.GetErrorCode() == 0 and pd.GetNumberOfLines() == K and pd.GetNumberOfPolys() == 6, s.get("file")
        assert b and b.GetRange() == (0.0, float(K)) and pd.GetPointData().GetArray("velocity").GetNumberOfComponents() == 3
print(f"VTK {vtk.vtkVersion.GetVTKVersion()} read every frame: K polylines and B's 6 faces, boom 0..K")
PY
else
  echo "python3-vtk9 not installed: VTK's own reader not tried"
fi
# a frame that cannot be written (a file size limit below a frame's size):
# exit 1 naming the frame, beam.pvd whole with the frames written, no temporaries
if sh -c 'ulimit -f 8' 2> /dev/null; then
  cat > "$d/big.yaml" <<'YAML'
base: {rotation: {type: constant, omega: [0, 0, 0.3]}}
beams:
  - {name: up, model: spatial, direction: [0.6, 0, 0.8], segment_length: 0.5, rho: 0.1, EI: 50, links: 40}
  - {name: side, model: spatial, direction: [-1, 0, 0], segment_length: 0.5, rho: 0.1, EI: 50, links: 40}
run: {t_end: 0.5, output_interval: 0.1, vtk_interval: 0.1, rtol: 1e-6, atol: 1e-8}
YAML
  set +e; sh -c "trap '' XFSZ; ulimit -f 8; exec '$BD' run '$d/big.yaml' -o '$d/full' --quiet" 2> "$d/err"; rc=$?; set -e
  [ $rc -eq 1 ] && grep -q 'run failed: t = .*full/vtk/beam_0000[01]\.vtp: cannot write: File too large' "$d/err" ||
    fail "a frame over the file size limit: exit $rc, expected 1 naming the frame: $(cat "$d/err")"
  python3 - "$d/full" <<'PY'
import os, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
files = [s.get("file") for s in ET.parse(os.path.join(d, "beam.pvd")).getroot().iter("DataSet")]
for f in files: ET.parse(os.path.join(d, f))
assert sorted(os.listdir(os.path.join(d, "vtk"))) == sorted(os.path.basename(f) for f in files), "frames not listed"
PY
  ls -a "$d/full" "$d/full/vtk" | grep -q '\.tmp' && fail "a failed frame left temporary files"
  echo "a frame over the file size limit -> exit 1: $(grep 'run failed' "$d/err")"
fi
# a rerun into the folder without frames: the earlier run's are gone
"$BD" run "$d/pre.yaml" -o "$d/pre" --quiet --set run.vtk_interval=0
[ ! -e "$d/pre/beam.pvd" ] && [ ! -e "$d/pre/vtk" ] || fail "a rerun with run.vtk_interval: 0 left the earlier frames"
echo "rerun with run.vtk_interval: 0 -> no beam.pvd, no vtk/"
