#!/usr/bin/python3
"""The docs' generated blocks against a fresh run.

A block in docs/**/*.md is a table (or any text) that a committed command writes, between

    <!-- generated (TIER): COMMAND > FILE -->
    ...
    <!-- end generated -->

COMMAND runs from the repository's root with OUT replaced by a fresh folder; FILE (under OUT)
holds the block's text. FILE#NAME is the block of a file that embeds several (a report): the
one between the same marker in that file. TIER is `ci` (minutes: the test suite checks these) or `full`
(the 200-seed studies: about 40 minutes on 2 cores).

  docs_numbers.py check [--tier ci|full] [--out DIR] [--reuse]   exit 1 naming every block that differs
  docs_numbers.py write [--tier ci|full] [--out DIR] [--reuse]   put the fresh text into the docs
  docs_numbers.py list                                           every block: doc, tier, command

--tier full takes the ci blocks too; --reuse skips a command whose FILE is already in DIR.
"""
import argparse
import difflib
import glob
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEGIN = re.compile(r"^<!-- generated \((ci|full)\): (.+?) > (\S+) -->$")
END = "<!-- end generated -->"


class Block:
    def __init__(self, doc, line, tier, command, file, text):
        self.doc, self.line, self.tier, self.command, self.file, self.text = doc, line, tier, command, file, text


def blocks_of(path, strict=True):
    """The generated blocks of a Markdown file, in order."""
    with open(path) as f:
        lines = f.read().split("\n")
    found, i = [], 0
    while i < len(lines):
        m = BEGIN.match(lines[i])
        if m:
            j = i + 1
            while j < len(lines) and lines[j] != END:
                if BEGIN.match(lines[j]):
                    sys.exit("%s:%d: a generated block opens inside the one from line %d" % (path, j + 1, i + 1))
                j += 1
            if j == len(lines):
                sys.exit("%s:%d: a generated block without '%s'" % (path, i + 1, END))
            found.append(Block(path, i + 1, m.group(1), m.group(2), m.group(3), "\n".join(lines[i + 1:j])))
            i = j
        elif strict and lines[i].startswith("<!-- generated"):
            sys.exit("%s:%d: a malformed marker (want '<!-- generated (ci|full): COMMAND > FILE -->')" % (path, i + 1))
        i += 1
    return found


def docs():
    return sorted(glob.glob(os.path.join(ROOT, "docs", "**", "*.md"), recursive=True))


def fresh_text(block, out):
    """The block's text in the fresh output: the whole FILE, or for FILE#NAME the block under
    the same marker in FILE."""
    path = os.path.join(out, block.file.split("#")[0])
    if not os.path.exists(path):
        return None
    if "#" in block.file:
        inner = [b for b in blocks_of(path, strict=False)
                 if b.command == block.command and b.file == block.file]
        return inner[0].text if inner else None
    with open(path) as f:
        return f.read().strip("\n")


def run_commands(blocks, out, reuse):
    done = set()
    for b in blocks:
        if b.command in done or (reuse and os.path.exists(os.path.join(out, b.file.split("#")[0]))):
            continue
        done.add(b.command)
        command = re.sub(r"\bOUT\b", out, b.command)
        print("docs_numbers: %s" % command, flush=True)
        r = subprocess.run(command, shell=True, cwd=ROOT, stdout=subprocess.DEVNULL)
        if r.returncode != 0:
            sys.exit("docs_numbers: '%s' (for %s:%d) exited %d" % (command, os.path.relpath(b.doc, ROOT), b.line, r.returncode))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("action", choices=("check", "write", "list"))
    ap.add_argument("--tier", choices=("ci", "full"), default="ci")
    ap.add_argument("--out")
    ap.add_argument("--reuse", action="store_true")
    a = ap.parse_args()
    every = [b for d in docs() for b in blocks_of(d)]
    if a.action == "list":
        for b in every:
            print("%s:%d (%s): %s > %s" % (os.path.relpath(b.doc, ROOT), b.line, b.tier, b.command, b.file))
        return 0
    chosen = [b for b in every if a.tier == "full" or b.tier == "ci"]
    out = os.path.abspath(a.out or tempfile.mkdtemp(prefix="docs-numbers-"))
    os.makedirs(out, exist_ok=True)
    run_commands(chosen, out, a.reuse)
    differ = 0
    for b in chosen:
        new = fresh_text(b, out)
        where = "%s:%d" % (os.path.relpath(b.doc, ROOT), b.line)
        if new is None:
            sys.exit("docs_numbers: %s: the command wrote no %s (or no such block in it)" % (where, b.file))
        if new == b.text:
            print("docs_numbers: %s agrees (%s)" % (where, b.file))
            continue
        if a.action == "check":
            differ += 1
            print("docs_numbers: %s DIFFERS from a fresh run of '%s':" % (where, b.command))
            sys.stdout.writelines(difflib.unified_diff(
                [l + "\n" for l in b.text.split("\n")], [l + "\n" for l in new.split("\n")],
                "committed", "fresh"))
        else:
            with open(b.doc) as f:
                text = f.read()
            marker = "<!-- generated (%s): %s > %s -->\n" % (b.tier, b.command, b.file)
            body = lambda t: t + "\n" if t else ""  # noqa: E731
            text = text.replace(marker + body(b.text) + END, marker + body(new) + END, 1)
            with open(b.doc, "w") as f:
                f.write(text)
            print("docs_numbers: %s written" % where)
    if differ:
        print("docs_numbers: %d of %d blocks differ; the fresh output is in %s" % (differ, len(chosen), out))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
