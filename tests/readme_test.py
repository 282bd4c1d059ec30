#!/usr/bin/env python3
"""Every cfplan command in the README runs, with the exit code the README gives it.

    readme_test.py CFPLAN_BINARY SOURCE_DIR

Reads README.md's ```sh and ```bash blocks and takes every line that starts with `cfplan `,
`build/cfplan ` or `./build/cfplan ` (a trailing backslash continues a command). They run in
order, in one temporary folder holding a copy of missions/ and tests/missions/, so that a later example may use
what an earlier one wrote (out/demo/demo.csv). The expected exit code is 0, or N where the
line's comment says `# exits N` (an example meant to fail). Other lines (scripts/demo,
cmake, PYTHONPATH=...) are not run here: scripts/test itself is what runs them.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

PREFIXES = ("./build/cfplan ", "build/cfplan ", "cfplan ")
EXITS = re.compile(r"#\s*exits\s+(\d+)")


def commands(readme):
    """[(line number, command, expected exit code)] from the shell blocks of the README."""
    found, block, pending, start = [], None, "", 0
    for number, line in enumerate(readme.splitlines(), 1):
        fence = line.strip()
        if fence.startswith("```"):
            block = None if block is not None else fence[3:].strip()
            continue
        if block not in ("sh", "bash", "shell"):
            continue
        text = line.strip()
        if pending:
            text, pending = pending + " " + text, ""
        elif not text.startswith(PREFIXES):
            continue
        else:
            start = number
        if text.endswith("\\"):
            pending = text[:-1].rstrip()
            continue
        expected = EXITS.search(text)
        found.append((start, text, int(expected.group(1)) if expected else 0))
    return found


def main():
    binary, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    with open(os.path.join(source, "README.md"), encoding="utf-8") as f:
        examples = commands(f.read())
    # A README rewritten into another shape must not pass by testing nothing.
    if len(examples) < 8:
        print(f"FAIL: only {len(examples)} cfplan commands found in README.md's sh blocks")
        return 1
    work = tempfile.mkdtemp(prefix="cfplan-readme-")
    failures = 0
    try:
        shutil.copytree(os.path.join(source, "missions"), os.path.join(work, "missions"))
        shutil.copytree(os.path.join(source, "tests", "missions"), os.path.join(work, "tests", "missions"))
        env = dict(os.environ, NO_COLOR="1")
        t0 = time.monotonic()
        for number, text, expected in examples:
            command = text
            for prefix in PREFIXES:
                if command.startswith(prefix):
                    command = "'" + binary + "' " + command[len(prefix):]
                    break
            started = time.monotonic()
            p = subprocess.run(["bash", "-c", command], cwd=work, env=env, capture_output=True, text=True, timeout=300)
            took = time.monotonic() - started
            ok = p.returncode == expected
            print(f"{'ok  ' if ok else 'FAIL'} README.md:{number}: exit {p.returncode} (expected {expected}), {took:.2f} s: {text}")
            if not ok:
                failures += 1
                print("  stdout: " + p.stdout[-2000:].replace("\n", "\n          "))
                print("  stderr: " + p.stderr[-2000:].replace("\n", "\n          "))
        print(f"{len(examples)} README commands, {failures} failed, {time.monotonic() - t0:.1f} s")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
