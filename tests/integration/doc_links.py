#!/usr/bin/python3
"""Every relative link of the project's Markdown pages resolves.

Usage: doc_links.py TOP [PAGE...]

Checks README.md, CHANGELOG.md, every page of docs/ and every other Markdown file of the
repository (or only the PAGEs given): each link [text](target), image ![alt](target) and
reference definition [label]: target must name a file or folder of the repository, relative to
the page, and a target's #anchor must be a heading of the target page, as GitHub makes anchors
from headings (lowercase, spaces to hyphens, punctuation dropped, a repeated heading gets -1,
-2, ...). A link to anything outside the repository (a URL, an absolute path) is an error too:
the pages describe this repository only. Code blocks and code spans are not links. Prints
FILE:LINE: and the broken link for each one and exits 1 if there is any.
"""
import os
import re
import subprocess
import sys
import urllib.parse

FENCE = re.compile(r"^ {0,3}(```|~~~)")
CODE_SPAN = re.compile(r"(`+)(?:(?!\1).)+?\1")
INLINE = re.compile(r"!?\[[^\]]*\]\(\s*(<[^>]*>|[^)\s]*)(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(\S+)")
HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
HTML_ANCHOR = re.compile(r"<a\s+(?:name|id)=\"([^\"]+)\"")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def repository_files(top):
    """The repository's files (relative paths): git's tracked and untracked-but-not-ignored ones
    when TOP is a git work tree, else every file outside build trees, runs/ and hidden folders."""
    try:
        out = subprocess.run(["git", "-C", top, "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
                             capture_output=True, check=True).stdout.decode()
        return {f for f in out.split("\0") if f and os.path.exists(os.path.join(top, f))}
    except (OSError, subprocess.CalledProcessError):
        files = set()
        for root, dirs, names in os.walk(top):
            dirs[:] = [d for d in dirs if not d.startswith(".") and not d.startswith("build") and d != "runs"]
            for n in names:
                files.add(os.path.relpath(os.path.join(root, n), top))
        return files


def text_lines(path):
    """(line number, text) of every line outside fenced code blocks, code spans removed."""
    in_fence = None
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            m = FENCE.match(line)
            if m:
                if in_fence is None:
                    in_fence = m.group(1)
                elif m.group(1) == in_fence:
                    in_fence = None
                continue
            if in_fence is None:
                yield number, CODE_SPAN.sub("", line.rstrip("\n"))


def slug(heading):
    """GitHub's anchor of a heading's text."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link or image: its text
    text = text.replace("`", "").replace("*", "")
    text = "".join(c for c in text.lower() if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(path):
    """Every anchor a page has: its headings' (repeated ones numbered) and HTML ones."""
    found, seen = set(), {}
    in_fence = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = FENCE.match(line)
            if m:
                in_fence = m.group(1) if in_fence is None else (None if m.group(1) == in_fence else in_fence)
                continue
            if in_fence is not None:
                continue
            found.update(HTML_ANCHOR.findall(line))
            h = HEADING.match(line)
            if h:
                base = slug(h.group(2))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else "%s-%d" % (base, n))
    return found


def check(top, page, files, folders, anchor_cache):
    """The broken links of one page, as 'FILE:LINE: ...' lines."""
    errors = []
    page_dir = os.path.dirname(page)
    for number, line in text_lines(os.path.join(top, page)):
        targets = [m.group(1) for m in INLINE.finditer(line)]
        r = REFERENCE.match(line)
        if r:
            targets.append(r.group(1))
        for raw in targets:
            target = raw[1:-1] if raw.startswith("<") and raw.endswith(">") else raw
            where = "%s:%d: %s" % (page, number, raw)
            if not target:
                errors.append(where + ": empty link")
                continue
            if SCHEME.match(target) or target.startswith("//"):
                errors.append(where + ": points outside the repository")
                continue
            if target.startswith("/"):
                errors.append(where + ": an absolute path, not one relative to the page")
                continue
            path, _, anchor = target.partition("#")
            path = urllib.parse.unquote(path)
            resolved = os.path.normpath(os.path.join(page_dir, path)) if path else page
            if resolved == ".":
                resolved = ""
            if resolved.startswith(".."):
                errors.append(where + ": leaves the repository")
                continue
            if resolved not in files and resolved not in folders:
                errors.append(where + ": no such file or folder in the repository")
                continue
            if anchor:
                if not resolved.endswith(".md") or resolved not in files:
                    errors.append(where + ": an anchor into something that is not a Markdown page")
                    continue
                if resolved not in anchor_cache:
                    anchor_cache[resolved] = anchors(os.path.join(top, resolved))
                if anchor not in anchor_cache[resolved]:
                    errors.append(where + ": %s has no heading with the anchor #%s" % (resolved, anchor))
    return errors


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    top = argv[1]
    files = repository_files(top)
    folders = {""}
    for f in files:
        d = os.path.dirname(f)
        while d and d not in folders:
            folders.add(d)
            d = os.path.dirname(d)
    pages = argv[2:] or sorted(f for f in files if f.endswith(".md"))
    anchor_cache, errors = {}, []
    for page in pages:
        errors += check(top, page, files, folders, anchor_cache)
    for e in errors:
        print(e)
    print("%d pages, %d broken links" % (len(pages), len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
