#!/bin/sh
# docs/first-ten-minutes.md shows what its commands print: this runs them and
# compares.  Every "$ command" line of the walk-through, in order, runs in a
# fresh folder that looks like the repository root (cases/, scripts/, tests/
# linked, the binary under test as build/boomdyn, out/ empty), stdout and
# stderr together; the lines shown under it are its output.  Rules (stated
# in the doc's first paragraph too):
#   - text must be identical, after the folder's path is replaced by
#     /work/main (the doc shows paths from a clone at /work/main);
#   - integers (step and event counts, n, indices) must be equal;
#   - numbers with a point or an exponent agree to 0.5% relative;
#   - wall times ("in 1.2 s wall", "wall time: 1.2 s", "completed (1.9 s)")
#     are ignored;
#   - "..." stands for any number of lines; blank lines are ignored;
#   - the lines of a sweep (GNU parallel runs two variants at once) may come
#     in any order.
# And every decimal number with a unit (m, m/s, N m, N, s, MPa, Hz, J) in the
# doc's prose must be one that the commands print or are given: equal at the
# digits the prose shows, or within 0.5%.
# Command substitutions: `make demo` runs scripts/deps.sh and scripts/demo.sh
# with the binary under test (the build itself is not repeated);
# ./build/boomdyn and scripts/sweep use the binary under test.  About 50 s on
# 2 cores, most of it the two-axis sweep's L = 2.5 m variants.
set -eu
. tests/regress/lib.sh
DOC=${WALKTHROUGH_DOC:-docs/first-ten-minutes.md}
case "$BD" in /*) ;; *) BD=$(pwd)/$BD ;; esac
root=$(pwd)
case "$DOC" in /*) ;; *) DOC=$root/$DOC ;; esac
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
w=$d/repo
mkdir -p "$w/build"
ln -s "$root/cases" "$root/scripts" "$root/tests" "$w/"
ln -s "$BD" "$w/build/boomdyn"
command -v python3 > /dev/null 2>&1 || fail "python3 is needed"
python3 - "$DOC" "$w" "$BD" << 'EOF'
import os, re, subprocess, sys

doc, work, bd = sys.argv[1], sys.argv[2], sys.argv[3]
lines = open(doc, encoding="utf-8").read().split("\n")

# ---- the commands and their shown output, and the prose ----
cmds = []        # (doc line number, command, [expected lines])
prose = []       # (doc line number, text) outside code
in_block, i = False, 0
while i < len(lines):
    s = lines[i]
    st = s.lstrip()
    if st.startswith("$ "):
        ind = len(s) - len(st)
        cmd, exp, j = st[2:], [], i + 1
        while j < len(lines):
            t = lines[j]
            ts = t.lstrip()
            if ts == "":
                # a blank line: the block goes on if the next non-blank line is as indented
                k = j
                while k < len(lines) and lines[k].strip() == "":
                    k += 1
                if k < len(lines) and len(lines[k]) - len(lines[k].lstrip()) >= ind and not lines[k].lstrip().startswith("$ "):
                    j = k
                    continue
                break
            if len(t) - len(ts) < ind or ts.startswith("$ "):
                break
            exp.append(t[ind:])
            j += 1
        cmds.append((i + 1, cmd, exp))
        i = j
        continue
    if s.startswith("    ") or s.startswith("\t"):
        pass  # code that is not a command (a case fragment): not prose
    else:
        prose.append((i + 1, s))
    i += 1

if not cmds:
    print("FAIL: no $ command in " + doc); sys.exit(1)

NUM = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?(?![\w])")
WALL = [re.compile(r"in [0-9.]+ s wall"), re.compile(r"wall time: [0-9.]+ s"),
        re.compile(r"\((completed|failed|interrupted)[^()]*?\b[0-9.]+ s\)"),
        re.compile(r"(completed|failed|interrupted) \([0-9.]+ s\)")]

def norm(line):
    line = line.replace(work, "/work/main").rstrip()
    for w in WALL:
        line = w.sub("<wall>", line)
    return line

def split(line):
    toks, pos = [], 0
    for m in NUM.finditer(line):
        toks.append(("t", line[pos:m.start()]))
        toks.append(("n", m.group(0)))
        pos = m.end()
    toks.append(("t", line[pos:]))
    return toks

def same(exp, act):
    a, b = split(norm(exp)), split(norm(act))
    if len(a) != len(b):
        return False
    for (ka, va), (kb, vb) in zip(a, b):
        if ka != kb:
            return False
        if ka == "t":
            if va != vb:
                return False
        elif re.fullmatch(r"-?\d+", va):
            if va != vb:
                return False
        else:
            x, y = float(va), float(vb)
            if x == y:
                continue
            if abs(x - y) > 0.005 * max(abs(x), abs(y)):
                return False
    return True

def compare(exp, act, unordered):
    exp = [e for e in exp if e.strip() != ""]
    act = [a for a in act if a.strip() != ""]
    skip = any(e.strip() == "..." for e in exp)
    want = [e for e in exp if e.strip() != "..."]
    if unordered:
        left = list(act)
        for e in want:
            k = next((k for k, a in enumerate(left) if same(e, a)), None)
            if k is None:
                return "no line of the output matches:\n    " + e
            del left[k]
        if left and not skip:
            return "output has lines the doc does not show:\n    " + "\n    ".join(left)
        return None
    k = 0
    free = False
    for e in exp:
        if e.strip() == "...":
            free = True
            continue
        if free:
            while k < len(act) and not same(e, act[k]):
                k += 1
            if k == len(act):
                return "no later line of the output matches:\n    " + e
        else:
            if k >= len(act):
                return "the output ends before:\n    " + e
            if not same(e, act[k]):
                return "expected:\n    " + e + "\n  got:\n    " + act[k]
        k += 1
        free = False
    if k < len(act) and not free:
        return "output goes on after the doc's last line:\n    " + "\n    ".join(act[k:k + 5])
    return None

def run(cmd):
    c = cmd
    if c.strip() == "make demo":
        c = "./scripts/deps.sh && ./scripts/demo.sh build"
    c = re.sub(r"(^|[\s;&|])\./build/boomdyn\b", r"\1./build/boomdyn", c)
    c = re.sub(r"(^|[\s;&|])scripts/sweep\b", r"\1BD_BIN=" + bd + " bash scripts/sweep", c)
    p = subprocess.run(["sh", "-c", c + " 2>&1"], cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    return p.stdout.decode("utf-8", "replace").split("\n")

bad = 0
corpus = []   # every number the commands print or are given
for ln, cmd, exp in cmds:
    act = run(cmd)
    corpus += [float(x) for x in NUM.findall(norm(cmd) + " " + " ".join(norm(a) for a in act))]
    why = compare(exp, act, unordered=("scripts/sweep" in cmd))
    if why:
        bad += 1
        print("FAIL: %s:%d: $ %s\n  %s" % (doc, ln, cmd, why))
        print("  the whole output:\n    " + "\n    ".join(act))
    else:
        print("ok: %s:%d: $ %s" % (doc, ln, cmd))

# ---- numbers quoted in the prose ----
UNIT = re.compile(r"(?<![\w.])(-?\d+\.\d+)\s*(?:m/s|mHz|MPa|Hz|N m|N|m|s|J)(?![\w/])")
for ln, text in prose:
    t = re.sub(r"`[^`]*`", "", text)   # inline code: keys and values given, not results
    for m in UNIT.finditer(t):
        p = float(m.group(1))
        dec = len(m.group(1).split(".")[1])
        half = 0.5 * 10 ** -dec * (1 + 1e-9)
        if not any(abs(abs(x) - abs(p)) <= half or abs(abs(x) - abs(p)) <= 0.005 * abs(p) for x in corpus):
            bad += 1
            print("FAIL: %s:%d: the prose quotes %s, which no command prints:\n    %s" % (doc, ln, m.group(0), text))

print("%d commands, %d failures" % (len(cmds), bad))
sys.exit(1 if bad else 0)
EOF
