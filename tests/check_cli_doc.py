#!/usr/bin/env python3
"""docs/cli.md carries the whole `--help` of every command; this keeps it true.

    python3 tests/check_cli_doc.py GRANPACK docs/cli.md            # exit 1 and a diff where a block is stale
    python3 tests/check_cli_doc.py --write GRANPACK docs/cli.md    # refresh every block

A block is a line `<!-- help: granpack ARGS -->` followed by a ```text fence:
its content must be the output of `GRANPACK ARGS`. Every command the
top-level help lists (and every theory subcommand) must have one.
"""
import difflib
import re
import subprocess
import sys

MARKER = re.compile(r"^<!-- help: granpack (.+) -->$")


def help_text(binary, args):
    r = subprocess.run([binary] + args.split(), capture_output=True, text=True, check=True)
    return r.stdout.rstrip("\n").split("\n")


def subcommands(binary, args):
    """The names under "Subcommands:" of a help text."""
    names, inside = [], False
    for line in help_text(binary, args):
        if line.startswith("Subcommands:"):
            inside = True
        elif inside and line.startswith("  ") and line.strip():
            names.append(line.split()[0])
        elif inside and line.strip() and not line.startswith(" "):
            inside = False
    return names


def main(argv):
    write = "--write" in argv
    binary, path = [a for a in argv[1:] if a != "--write"]
    lines = open(path).read().split("\n")
    out, stale, seen, k = [], [], set(), 0
    while k < len(lines):
        out.append(lines[k])
        m = MARKER.match(lines[k])
        if not m:
            k += 1
            continue
        args = m.group(1)
        seen.add(args)
        if k + 1 >= len(lines) or lines[k + 1] != "```text":
            sys.exit(f"{path}:{k + 1}: the help marker must be followed by a ```text fence")
        end = lines.index("```", k + 2)
        documented, actual = lines[k + 2:end], help_text(binary, args)
        if documented != actual:
            stale.append((args, documented, actual))
        out += ["```text"] + actual + ["```"]
        k = end + 1
    wanted = {"--help"} | {f"{c} --help" for c in subcommands(binary, "--help") if c != "theory"}
    wanted |= {f"theory {c} --help" for c in subcommands(binary, "theory --help")}
    missing = sorted(wanted - seen)
    if write:
        open(path, "w").write("\n".join(out))
        print(f"{path}: {len(stale)} help block(s) refreshed")
        if missing:
            sys.exit(f"{path}: no help block for: " + ", ".join(f"granpack {m}" for m in missing))
        return
    for args, documented, actual in stale:
        print(f"{path}: the block of `granpack {args}` differs from the program's:")
        print("\n".join(difflib.unified_diff(documented, actual, "docs", "granpack", lineterm="")))
    for m in missing:
        print(f"{path}: no help block for `granpack {m}`")
    if stale or missing:
        print(f"refresh with: python3 tests/check_cli_doc.py --write {binary} {path}")
        sys.exit(1)
    print(f"{path}: {len(seen)} help blocks match the program")


if __name__ == "__main__":
    main(sys.argv)
