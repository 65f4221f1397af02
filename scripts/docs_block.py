#!/usr/bin/python3
"""Replaces the generated block of a doc: the text between <!-- NAME:begin -->
and <!-- NAME:end --> in FILE becomes standard input (the markers stay).

Usage: producer | /usr/bin/python3 scripts/docs_block.py FILE NAME
"""
import sys


def replace_block(path, name, block):
    text = open(path).read()
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    if begin not in text or end not in text:
        sys.exit(f"docs_block.py: {path} has no {begin} / {end} markers")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    with open(path, "w") as f:
        f.write(head + begin + "\n" + block.rstrip("\n") + "\n" + end + tail)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    replace_block(sys.argv[1], sys.argv[2], sys.stdin.read())
