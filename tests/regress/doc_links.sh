#!/bin/sh
# Every relative link in README.md and docs/*.md points at a file that
# exists, and at a heading of it where the link names an anchor (#...).
# Anchors are GitHub's: the heading in lower case, punctuation other than
# '-' and '_' dropped, spaces as '-', a repeated heading numbered -1, -2.
# Links to http(s):, mailto: and links inside backquotes or ``` fences are
# not checked.
set -eu
command -v python3 > /dev/null 2>&1 || { echo "FAIL: python3 is needed"; exit 1; }
python3 - README.md docs/*.md << 'EOF'
import os, re, sys

def anchors(path):
    out, seen, fence = set(), {}, False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fence = not fence
        if fence:
            continue
        m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        a = m.group(1).strip().lower()
        a = re.sub(r"[^\w\- ]", "", a).replace(" ", "-")
        n = seen.get(a, 0)
        seen[a] = n + 1
        out.add(a if n == 0 else "%s-%d" % (a, n))
    return out

bad = checked = 0
for doc in sys.argv[1:]:
    text = open(doc, encoding="utf-8").read()
    # drop code: fenced blocks and inline code (an indented line may be a
    # list item's paragraph, so it is read)
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    lines = text.split("\n")
    for ln, line in enumerate(lines, 1):
        line = re.sub(r"`[^`]*`", "", line)
        for m in re.finditer(r"\]\(([^)\s]+)\)", line):
            target = m.group(1)
            if re.match(r"[a-z]+:", target):
                continue
            checked += 1
            path, _, anchor = target.partition("#")
            f = os.path.normpath(os.path.join(os.path.dirname(doc), path)) if path else doc
            if not os.path.exists(f):
                bad += 1
                print("FAIL: %s:%d: link to %s: no file %s" % (doc, ln, target, f))
                continue
            if anchor and f.endswith(".md") and anchor not in anchors(f):
                bad += 1
                print("FAIL: %s:%d: link to %s: %s has no heading #%s" % (doc, ln, target, f, anchor))
print("%d links checked, %d broken" % (checked, bad))
sys.exit(1 if bad else 0)
EOF
