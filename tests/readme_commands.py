#!/usr/bin/python3
"""Runs every command and code block of README.md and examples/ as written.

  /usr/bin/python3 tests/readme_commands.py --source SOURCE_DIR --build BUILD_DIR [--keep] [--list]

What is extracted (docs/architecture.md, "The README test"):
  * ```sh blocks: each command (continuation lines joined) runs in one bash
    session per file, in order, so `export PATH=...` carries over as it does
    for a reader typing them;
  * ```python blocks: fed to the interpreter that the sh command before them
    starts (a command that is only `... /usr/bin/python3`);
  * ```cmake blocks: each statement must be one of tests/install/consumer's
    CMakeLists.txt (the install test builds that project), the target name aside;
  * inline `flocksim ...` and `bash ...` spans that are whole commands (not a
    bare subcommand name, not a template with `...` or an upper-case placeholder);
  * in examples/**/*.py, docstring lines that start with `PYTHONPATH=` or
    `/usr/bin/python3` (their usage lines).
Blocks without a language (the layout tree) are text. The commands run in a
temporary directory that looks like a checkout (the source tree's top-level
entries linked in, build/release linked to BUILD_DIR) with HOME there too, so
`--prefix "$HOME/.local"` stays inside it. EXCLUDED lists what cannot run in a
test, with the reason; an exclusion the docs no longer contain is an error.
"""

import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile

# Command text (whitespace-normalised) -> why it cannot run inside a test.
EXCLUDED = {
    "bash scripts/reproduce.sh": "the main command itself: builds the release tree (minutes); CI runs it",
    "bash scripts/test.sh": "the whole test suite, this test included; CI runs it",
    "bash scripts/build.sh": "the build itself (minutes); the test runs against CI's build",
    "bash scripts/figures.sh": "regenerates every figure of docs/ (tens of minutes)",
    "bash scripts/robustness.sh": "regenerates docs/robustness.md from hundreds of batches (tens of minutes)",
    "cd build/release && cpack -G DEB": "builds a Debian package; tests/install/deb_test.sh does (root, CI only)",
    "apt-get install ./flocksim_0.1.0_amd64.deb": "installs a system package; tests/install/deb_test.sh does (root, CI only)",
    "flocksim run /usr/share/flocksim/scenarios/kim2023/scenario1.yaml":
        "needs the Debian package installed; tests/install/deb_test.sh runs it (root, CI only)",
}

SUBCOMMANDS_NEEDING_ARGS = {"run", "mc", "compare", "sweep", "tune", "plot", "view", "validate"}


def norm(cmd):
    """A command without comments and continuations, spaces collapsed (the EXCLUDED key)."""
    lines = [re.sub(r"\s+#.*$", "", line.rstrip("\\").strip()) for line in cmd.splitlines()]
    return " ".join(" ".join(lines).split())


class Item:
    def __init__(self, kind, text, where):
        self.kind, self.text, self.where = kind, text, where


def split_commands(block, first_line, path):
    """The commands of an sh block: continuation lines joined, comment-only lines dropped."""
    items, cur, start = [], [], None
    for k, line in enumerate(block.splitlines()):
        if not cur and (not line.strip() or line.strip().startswith("#")):
            continue
        if not cur:
            start = first_line + k
        cur.append(line)
        if not re.sub(r"\s+#.*$", "", line).rstrip().endswith("\\"):
            items.append(Item("sh", "\n".join(cur), f"{path}:{start}"))
            cur = []
    if cur:
        items.append(Item("sh", "\n".join(cur), f"{path}:{start}"))
    return items


def is_inline_command(span):
    words = span.split()
    if not words or words[0] not in ("flocksim", "bash"):
        return False
    if "..." in span or "|" in span or re.search(r"\b[A-Z]{2,}\b|\bK\b", span):
        return False  # a template: `flocksim run DIR/...`, `mpirun -n K ...`
    if words[0] == "flocksim" and len(words) == 2 and words[1] in SUBCOMMANDS_NEEDING_ARGS:
        return False  # a subcommand's name
    return len(words) >= 2


def extract_markdown(path, rel):
    items = []
    text = open(path, encoding="utf-8").read()
    fence = re.compile(r"^```([A-Za-z0-9_+-]*)[^\n]*\n(.*?)^```[ \t]*$", re.S | re.M)
    pos = 0
    prose = []
    for m in fence.finditer(text):
        prose.append((pos, text[pos:m.start()]))
        pos = m.end()
        lang, body = m.group(1).lower(), m.group(2)
        line = text.count("\n", 0, m.start()) + 2
        if lang in ("sh", "bash", "shell", "console"):
            items += split_commands(body, line, rel)
        elif lang == "python":
            items.append(Item("python", body, f"{rel}:{line}"))
        elif lang == "cmake":
            items.append(Item("cmake", body, f"{rel}:{line}"))
        elif lang:
            raise SystemExit(f"{rel}:{line}: a ```{lang} block: tests/readme_commands.py does not know how to run it")
        # no language: text (a directory tree, output)
    prose.append((pos, text[pos:]))
    for offset, chunk in prose:
        for m in re.finditer(r"`([^`\n]+)`", chunk):
            if is_inline_command(m.group(1)):
                line = text.count("\n", 0, offset + m.start()) + 1
                items.append(Item("sh", m.group(1), f"{rel}:{line} (inline)"))
    return items


def extract_docstring_commands(path, rel):
    items = []
    for k, line in enumerate(open(path, encoding="utf-8").read().splitlines(), 1):
        s = line.strip()
        if line.startswith(" ") and (s.startswith("PYTHONPATH=") or s.startswith("/usr/bin/python3 ")):
            items.append(Item("sh", s, f"{rel}:{k} (usage)"))
        elif line.startswith(" ") and s.startswith("python3 "):
            raise SystemExit(f"{rel}:{k}: `python3` is not Debian's on every machine; write /usr/bin/python3")
    return items


def collect(source):
    docs = [("README.md", extract_markdown(os.path.join(source, "README.md"), "README.md"))]
    for root, dirs, files in os.walk(os.path.join(source, "examples")):
        dirs.sort()
        for f in sorted(files):
            full = os.path.join(root, f)
            rel = os.path.relpath(full, source)
            if f.endswith(".md"):
                docs.append((rel, extract_markdown(full, rel)))
            elif f.endswith(".py"):
                docs.append((rel, extract_docstring_commands(full, rel)))
    return docs


def check_cmake(item, source):
    consumer = open(os.path.join(source, "tests/install/consumer/CMakeLists.txt"), encoding="utf-8").read()
    known = {" ".join(s.split()) for s in re.findall(r"^\s*(\w+\(.*?\))", consumer, re.M | re.S)}
    known |= {re.sub(r"^(target_\w+\()\S+", r"\1T", s) for s in known}
    bad = []
    for s in re.findall(r"^\s*(\w+\(.*?\))", re.sub(r"#.*", "", item.text), re.M | re.S):
        s = " ".join(s.split())
        if s not in known and re.sub(r"^(target_\w+\()\S+", r"\1T", s) not in known:
            bad.append(s)
    return bad


def check_reproduce(source):
    """The main command is excluded from running here; what it builds is checked
    instead: only the targets whose programs it runs (the CLI), never all of
    them (the test suites and benchmarks), and never through scripts/build.sh."""
    text = open(os.path.join(source, "scripts/reproduce.sh"), encoding="utf-8").read()
    code = "\n".join(re.sub(r"#.*", "", line) for line in text.splitlines())
    problems = []
    builds = re.findall(r"^\s*cmake --build[^\n]*", code, re.M)
    if re.search(r"scripts/build\.sh", code):
        problems.append("runs scripts/build.sh, which builds every target (test suites, benchmarks)")
    if not builds:
        problems.append("no `cmake --build` line")
    for b in builds:
        targets = re.findall(r"--target\s+(\S+)", b)
        if targets != ["flocksim_cli"]:
            problems.append(f"`{b.strip()}` builds {targets or 'every target'}, not only flocksim_cli")
    for m in re.finditer(r'^\s*"\$bin" (\w+)', code, re.M):
        if m.group(1) not in ("run", "mc", "view", "plot", "compare", "sweep"):
            problems.append(f"runs `flocksim {m.group(1)}`")
    if not re.search(r"^bin=build/release/flocksim$", code, re.M):
        problems.append("runs something other than build/release/flocksim")
    return problems


def make_tree(source, build, tmp):
    work = os.path.join(tmp, "checkout")
    os.makedirs(os.path.join(work, "build"))
    for entry in os.listdir(source):
        if entry in ("build", "runs", ".git") or entry.startswith("build"):
            continue
        os.symlink(os.path.join(source, entry), os.path.join(work, entry))
    os.symlink(os.path.abspath(build), os.path.join(work, "build", "release"))
    os.makedirs(os.path.join(tmp, "home"))
    return work


def run_doc(rel, items, work, env, log_dir, seen):
    """Runs one document's items in one bash session; returns the failures."""
    script = ["set -o pipefail", "cd " + shlex.quote(work)]
    planned, python_cmd = [], None
    for it in items:
        if it.kind == "sh":
            key = norm(it.text)
            if key in EXCLUDED:
                print(f"  excluded  {it.where}: {key}  ({EXCLUDED[key]})")
                continue
            if re.fullmatch(r"(\S+=\S+\s+)*/usr/bin/python3", key):
                python_cmd = key  # starts an interpreter: the next ```python block is typed into it
                continue
            if key in seen:
                print(f"  once      {it.where}: {key}  (ran at {seen[key]})")
                continue
            seen[key] = it.where
            body = it.text
        elif it.kind == "python":
            if python_cmd is None:
                planned.append((it, "no sh command before this block starts the interpreter it is typed into"))
                continue
            body = f"{python_cmd} - <<'README_PYTHON_EOF'\n{it.text}README_PYTHON_EOF"
        else:
            continue
        n = len(planned)
        log = os.path.join(log_dir, f"{rel.replace('/', '_')}.{n}.log")
        script.append(f"echo {shlex.quote(f'== {it.where}')}")
        script.append(f"t0=$SECONDS; {{\n{body}\n}} >{shlex.quote(log)} 2>&1; echo \"README_RC {n} $? $((SECONDS - t0))\"")
        planned.append((it, log))
    failures = []
    for it, why in planned:
        if not why.endswith(".log"):
            failures.append((it, why))
    proc = subprocess.run(["bash", "-c", "\n".join(script)], env=env, capture_output=True, text=True)
    codes = {int(a): (int(b), int(t)) for a, b, t in re.findall(r"^README_RC (\d+) (\d+) (\d+)$", proc.stdout, re.M)}
    for n, (it, log) in enumerate(planned):
        if not log.endswith(".log"):
            continue
        rc, seconds = codes.get(n, (None, 0))
        out = open(log, encoding="utf-8", errors="replace").read() if os.path.exists(log) else ""
        status = "ok" if rc == 0 else f"FAILED (exit {rc})"
        print(f"  {status:<9} {seconds:>4} s  {it.where}: {norm(it.text)[:100]}")
        if rc != 0:
            failures.append((it, f"exit {rc}:\n{out[-3000:]}"))
    if proc.returncode != 0 and not failures:
        failures.append((Item("sh", "", rel), f"the bash session failed: {proc.stderr[-2000:]}"))
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", required=True)
    ap.add_argument("--build", required=True, help="a build tree with flocksim and the Python module")
    ap.add_argument("--keep", action="store_true", help="keep the temporary directory")
    ap.add_argument("--list", action="store_true", help="only list what would run")
    args = ap.parse_args()
    source = os.path.abspath(args.source)
    docs = collect(source)
    if args.list:
        for rel, items in docs:
            for it in items:
                print(f"{it.kind:<7}{it.where}: {norm(it.text) if it.kind == 'sh' else it.text.splitlines()[0]}")
        return 0

    failures = []
    all_keys = {norm(it.text) for _, items in docs for it in items if it.kind == "sh"}
    for key in EXCLUDED:
        if key not in all_keys:
            failures.append((Item("sh", key, "EXCLUDED"), "excluded, but no document contains it any more"))
    for why in check_reproduce(source):
        failures.append((Item("sh", "bash scripts/reproduce.sh", "scripts/reproduce.sh"), why))
    for rel, items in docs:
        for it in items:
            if it.kind == "cmake":
                for s in check_cmake(it, source):
                    failures.append((it, f"`{s}` is not in tests/install/consumer/CMakeLists.txt (built by install_test)"))

    tmp = tempfile.mkdtemp(prefix="flocksim_readme.")
    work = make_tree(source, args.build, tmp)
    log_dir = os.path.join(tmp, "logs")
    os.makedirs(log_dir)
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("FLOCKSIM_") and k not in ("PYTHONPATH", "OLDPWD")}
    env.update(HOME=os.path.join(tmp, "home"), PYTHONDONTWRITEBYTECODE="1", MPLBACKEND="Agg")
    seen = {}
    for rel, items in docs:
        print(f"{rel}:")
        failures += run_doc(rel, items, work, env, log_dir, seen)
    if args.keep:
        print(f"kept {tmp}")
    else:
        subprocess.run(["rm", "-rf", tmp])
    for it, why in failures:
        print(f"FAIL {it.where}: {norm(it.text)[:200]}\n  {why}", file=sys.stderr)
    print(f"{len(seen)} commands run, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
