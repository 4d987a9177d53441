#!/usr/bin/env bash
# Checks README.md and every page under docs/: each relative link (and its #anchor, against the
# headings of the page it points to) and each repository path the text names in backquotes
# (apps/..., tests/..., codec/..., spec/..., docs/..., .ci/..., fuzz/..., format/..., bitstream/...)
# must exist. Also checks that no page still holds a FIG_ placeholder, and, given a build's tools,
# that docs/cli.md names every option that each tool's --help lists. Prints one line per problem
# and exits 1 if there is any.
# Usage: bash docs/check_links.sh [REPO [TOOLS_DIR]]   (TOOLS_DIR: e.g. build/apps)
set -euo pipefail
repo=$(cd "${1:-$(dirname "$0")/..}" && pwd)
tools=${2:-}
python3 - "$repo" "$tools" <<'PY'
import os, re, sys

repo, tools = sys.argv[1], sys.argv[2]
pages = [os.path.join(repo, "README.md")]
for folder, _, files in os.walk(os.path.join(repo, "docs")):
    pages += [os.path.join(folder, f) for f in sorted(files) if f.endswith(".md")]

def slug(heading):
    # GitHub's anchors: lower case, punctuation dropped except - and _, spaces to -.
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")

anchors = {}
def anchors_of(path):
    if path not in anchors:
        found, fence = set(), False
        for line in open(path, encoding="utf-8"):
            if line.startswith("```"):
                fence = not fence
            elif not fence and line.startswith("#"):
                found.add(slug(line.lstrip("#")))
        anchors[path] = found
    return anchors[path]

roots = ("apps/", "tests/", "codec/", "spec/", "docs/", ".ci/", "fuzz/", "format/", "bitstream/")
problems = []
for page in pages:
    rel_page = os.path.relpath(page, repo)
    text = open(page, encoding="utf-8").read()
    if "FIG_" in text:
        problems.append("%s: a FIG_ placeholder is left" % rel_page)
    prose = re.sub(r"<!--.*?-->", "", text, flags=re.S)
    for target in re.findall(r"\]\(([^)\s]+)\)", prose):
        if re.match(r"^[a-z]+:", target):
            continue  # http:, https:, mailto:
        path, _, anchor = target.partition("#")
        full = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
        if not os.path.exists(full):
            problems.append("%s: link to %s: no such file" % (rel_page, target))
        elif anchor and full.endswith(".md") and anchor not in anchors_of(full):
            problems.append("%s: link to %s: no heading #%s there" % (rel_page, target, anchor))
    for code in re.findall(r"`([^`\n]+)`", prose):
        for word in code.split():
            word = word.strip("(),;:'\"")
            if not word.startswith(roots) or any(c in word for c in "*$<>{}|"):
                continue
            if re.search(r"[A-Z]{3,}", word):  # a placeholder such as OUTDIR or BUILD
                continue
            path = word.split(":")[0]
            if not os.path.exists(os.path.join(repo, path)):
                problems.append("%s: names %s, which does not exist" % (rel_page, path))
if tools:
    import subprocess
    cli = open(os.path.join(repo, "docs", "cli.md"), encoding="utf-8").read()
    for tool in ("ltmc-enc", "ltmc-dec", "ltmc-eval", "ltmc-info", "ltmc-cat", "ltmc-bench"):
        path = os.path.join(tools, tool)
        if not os.path.exists(path):
            problems.append("%s: not built, its options not checked" % path)
            continue
        text = subprocess.run([path, "--help"], capture_output=True, text=True).stdout
        for option in sorted(set(re.findall(r"(?<![\w-])(--[a-z][a-z-]*)", text)) - {"--help"}):
            if not re.search(r"`[^`]*%s(?![a-z-])" % re.escape(option), cli):
                problems.append("docs/cli.md: %s's option %s is not described" % (tool, option))
for p in problems:
    print(p)
print("%d pages checked, %d problem%s" % (len(pages), len(problems), "" if len(problems) == 1 else "s"))
sys.exit(1 if problems else 0)
PY
