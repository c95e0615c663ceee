#!/usr/bin/python3
"""Checks that every relative link of README.md and docs/*.md resolves: the file it names exists
in the repository, and an anchor (#...) names a heading of the file it points into, as GitHub
makes heading anchors. Exits 1 listing each broken link with its file and line.

    scripts/check_doc_links.py [REPOSITORY]   (default: the repository this script is in)
"""
import os
import re
import sys

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^\s*```")


def slug(heading):
    """GitHub's anchor of a heading: lower case, markup and punctuation dropped, spaces to '-'."""
    text = re.sub(r"`([^`]*)`", r"\1", heading)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def lines_outside_code(path):
    with open(path, encoding="utf-8") as f:
        inside = False
        for number, line in enumerate(f, 1):
            if FENCE.match(line):
                inside = not inside
                continue
            if not inside:
                yield number, line


def anchors(path, cache={}):
    if path not in cache:
        found, seen = set(), {}
        for _, line in lines_outside_code(path):
            m = HEADING.match(line)
            if m:
                base = slug(m.group(2))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else "%s-%d" % (base, n))
        cache[path] = found
    return cache[path]


def check(repository):
    files = [os.path.join(repository, "README.md")]
    docs = os.path.join(repository, "docs")
    files += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    broken = []
    for path in files:
        for number, line in lines_outside_code(path):
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto: ...
                    continue
                name, _, anchor = target.partition("#")
                resolved = os.path.normpath(os.path.join(os.path.dirname(path), name)) if name else path
                where = "%s:%d: %s" % (os.path.relpath(path, repository), number, target)
                if not os.path.exists(resolved):
                    broken.append(where + ": no such file")
                elif anchor and resolved.endswith(".md") and anchor not in anchors(resolved):
                    broken.append(where + ": no heading with that anchor")
    return files, broken


def main():
    repository = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    files, broken = check(repository)
    for b in broken:
        print("check_doc_links: " + b)
    if broken:
        print("check_doc_links: %d broken relative link(s)" % len(broken))
        return 1
    print("check_doc_links: every relative link of %d files resolves" % len(files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
