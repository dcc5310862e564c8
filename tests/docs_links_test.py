#!/usr/bin/env python3
"""Every relative link and anchor in README.md and docs/*.md resolves (README.md, Documentation).

A link is [text](target) or ![alt](target) outside code; http(s) and mailto targets are not
fetched. `path` must exist relative to the file that links it; `#anchor` (alone or after a
path to a .md file) must be the GitHub slug of one of that file's headings. Also checks that the
README's first fenced code block is the two commands a tool reads (`scripts/run.sh`, then
`scripts/test.sh`). Usage: docs_links_test.py SOURCE_DIR; exit 1 listing every broken link.
"""
import glob
import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(([^()\s]+(?:\([^()\s]*\))?)(?:\s+\"[^\"]*\")?\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^\s*(```|~~~)")


def prose_lines(text):
    """(line number, line) outside fenced code blocks."""
    fenced = False
    for number, line in enumerate(text.split("\n"), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            yield number, line


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`|\*\*|__", "", heading)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link in a heading: its text
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        found, seen = set(), {}
        with open(path, encoding="utf-8") as f:
            for _, line in prose_lines(f.read()):
                m = HEADING.match(line)
                if not m:
                    continue
                base = slug(m.group(2))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else f"{base}-{n}")
        cache[path] = found
    return cache[path]


def check_file(path, root):
    errors = []
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for number, line in prose_lines(text):
        line = re.sub(r"`[^`]*`", "", line)  # inline code is not a link
        for m in LINK.finditer(line):
            target = m.group(1)
            if re.match(r"^(https?|mailto):", target):
                continue
            where = f"{os.path.relpath(path, root)}:{number}: link '{target}'"
            file_part, _, anchor = target.partition("#")
            dest = path if not file_part else os.path.normpath(
                os.path.join(os.path.dirname(path), file_part))
            if not os.path.exists(dest):
                errors.append(f"{where}: no such file {os.path.relpath(dest, root)}")
                continue
            if anchor:
                if not dest.endswith(".md"):
                    errors.append(f"{where}: an anchor into a file that is not Markdown")
                elif anchor not in anchors(dest):
                    errors.append(f"{where}: no heading with the anchor '#{anchor}' in "
                                  f"{os.path.relpath(dest, root)}")
    return errors


def check_commands(readme):
    """The README's first fenced block: the run command, then the test command."""
    with open(readme, encoding="utf-8") as f:
        blocks = re.findall(r"^```[^\n]*\n(.*?)^```", f.read(), re.M | re.S)
    if not blocks:
        return ["README.md: no fenced code block (the two commands)"]
    lines = [l for l in blocks[0].split("\n") if l.strip()]
    if len(lines) != 2 or not lines[0].startswith("scripts/run.sh") or \
            not lines[1].startswith("scripts/test.sh"):
        return ["README.md: the first fenced code block must be the two lines "
                "'scripts/run.sh ...' and 'scripts/test.sh ...', got: " + repr(lines)]
    return []


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    files = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    errors = check_commands(files[0])
    links = 0
    for path in files:
        errors += check_file(path, root)
        with open(path, encoding="utf-8") as f:
            links += sum(len(LINK.findall(re.sub(r"`[^`]*`", "", l)))
                         for _, l in prose_lines(f.read()))
    for e in errors:
        print(e)
    print(f"{len(files)} files, {links} links, {len(errors)} broken")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
