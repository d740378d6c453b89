#!/usr/bin/python3
"""Runs every shell block of README.md and docs/*.md, as a reader would, and checks it.

A block is a fenced ```sh (or bash, shell, console) block. It runs as one bash script with
`set -eo pipefail`, in a scratch copy of the source tree (one per markdown file, so a doc
command can never overwrite a tracked file), where `build` is a link to the ctest build tree and
`deploy/levyswarm` runs that tree's `bin/levyswarm` (it never configures or builds). PATH has
`build/bin` first, as the README says. Background jobs (`cmd &`) are waited for at the end of
the block and their exit codes count; whatever is left is stopped when the block ends.

Markers, one HTML comment per line right before the block's fence:
  <!-- doctest: skip REASON -->                 not run; the reason is shown
  <!-- doctest: skip-line "REGEX" REASON -->    lines matching REGEX are not run
  <!-- doctest: timeout SECONDS -->             default 60
  <!-- doctest: interrupt SECONDS -->           Ctrl-C (SIGINT) after SECONDS, SIGTERM 5 s later; 
                                                exit 0 or 130 (or killed by either) passes
  <!-- doctest: args ["REGEX"] ARGS... -->      ARGS go at the end of every command that matches
                                                REGEX (default: `levyswarm run` and `levyswarm
                                                experiment`), before a trailing `&` or comment
  <!-- doctest: expect REGEX -->                stdout+stderr must match (Python re, multiline)
  <!-- doctest: number "REGEX" VALUE TOL -->    REGEX's first group is a number within TOL of VALUE
  <!-- doctest: exit N -->                      the block must exit with N (default 0)
  <!-- doctest: needs PROGRAM -->               skipped, saying so, where PROGRAM is not on PATH

Usage: doc_test.py --source DIR --build DIR [--only FILE[:LINE]]... [--list]
"""

import argparse
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

SHELL_LANGS = {"sh", "bash", "shell", "console"}
FENCE = re.compile(r"^(\s*)```\s*([A-Za-z0-9_+-]*)\s*$")
MARKER = re.compile(r"^\s*<!--\s*doctest:\s*(\S+)\s*(.*?)\s*-->\s*$")
DEFAULT_ARGS_PATTERN = r"(^|[\s/])levyswarm (run|experiment)\b"
DEFAULT_TIMEOUT_S = 60.0
INTERRUPT_GRACE_S = 5.0  # after Ctrl-C, then SIGTERM
# Exits that mean "stopped by Ctrl-C or the SIGTERM after it": 130 (the programs' own), bash
# killed by the signal (-2, -15) or reporting a job killed by it (143).
INTERRUPTED_EXITS = (0, 130, -signal.SIGINT, -signal.SIGTERM, 143)


@dataclass
class Block:
    file: str  # relative to the source tree
    line: int  # 1-based line of the first command line (after the fence)
    lines: list  # the block's text, dedented to its fence
    skip: str = ""
    skip_lines: list = field(default_factory=list)  # (regex, reason)
    timeout_s: float = DEFAULT_TIMEOUT_S
    interrupt_s: float = 0.0
    args: list = field(default_factory=list)  # (regex, "args")
    expects: list = field(default_factory=list)
    numbers: list = field(default_factory=list)  # (regex, value, tolerance)
    exit_code: int = 0
    needs: list = field(default_factory=list)

    def where(self, offset=0):
        return f"{self.file}:{self.line + offset}"


class MarkerError(Exception):
    pass


def split_quoted(text):
    """'"REGEX" rest' -> (REGEX, rest); 'rest' -> (None, rest)."""
    m = re.match(r'^"((?:[^"\\]|\\.)*)"\s*(.*)$', text)
    if m:
        return m.group(1).replace('\\"', '"'), m.group(2)
    return None, text


def apply_marker(block, kind, text, where):
    if kind == "skip":
        block.skip = text or "no reason given"
    elif kind == "skip-line":
        regex, reason = split_quoted(text)
        if regex is None:
            raise MarkerError(f'{where}: skip-line needs "REGEX" REASON')
        block.skip_lines.append((re.compile(regex), reason or "no reason given"))
    elif kind == "timeout":
        block.timeout_s = float(text)
    elif kind == "interrupt":
        block.interrupt_s = float(text)
    elif kind == "args":
        regex, rest = split_quoted(text)
        block.args.append((re.compile(regex or DEFAULT_ARGS_PATTERN), rest))
    elif kind == "expect":
        block.expects.append(re.compile(text, re.MULTILINE))
    elif kind == "number":
        regex, rest = split_quoted(text)
        parts = rest.split()
        if regex is None or len(parts) != 2:
            raise MarkerError(f'{where}: number needs "REGEX" VALUE TOLERANCE')
        block.numbers.append((re.compile(regex, re.MULTILINE), float(parts[0]), float(parts[1])))
    elif kind == "exit":
        block.exit_code = int(text)
    elif kind == "needs":
        block.needs += text.split()
    else:
        raise MarkerError(f"{where}: unknown doctest marker '{kind}'")


def parse_markdown(path, rel):
    """The shell blocks of one markdown file, with their markers."""
    with open(path, encoding="utf-8") as f:
        text = f.read().splitlines()
    blocks = []
    i = 0
    while i < len(text):
        m = FENCE.match(text[i])
        if not m:
            i += 1
            continue
        indent, lang = m.group(1), m.group(2)
        j = i + 1
        while j < len(text) and not re.match(r"^\s*```\s*$", text[j]):
            j += 1
        body = [l[len(indent):] if l.startswith(indent) else l.lstrip() for l in text[i + 1:j]]
        if lang in SHELL_LANGS:
            if lang == "console":  # only the prompted lines are commands
                body = [l[2:] if l.startswith("$ ") else "" for l in body]
            block = Block(rel, i + 2, body)
            k = i - 1
            markers = []
            while k >= 0 and MARKER.match(text[k]):
                markers.insert(0, (k, MARKER.match(text[k])))
                k -= 1
            for k, mm in markers:
                apply_marker(block, mm.group(1), mm.group(2), f"{rel}:{k + 1}")
            blocks.append(block)
        i = j + 1
    return blocks


def command_end(line, start):
    """Index where the command containing position `start` ends: the next unquoted ; & | or
    a comment, or the end of the line (trailing spaces excluded)."""
    quote = None
    k = start
    while k < len(line):
        c = line[k]
        if quote:
            if c == quote:
                quote = None
            elif c == "\\" and quote == '"':
                k += 1
        elif c in "'\"":
            quote = c
        elif c == "\\":
            k += 1
        elif c in ";&|":
            break
        elif c == "#" and (k == 0 or line[k - 1].isspace()):
            break
        k += 1
    while k > start and line[k - 1].isspace():
        k -= 1
    return k


def with_args(line, regex, args):
    out, pos = "", 0
    for m in regex.finditer(line):
        if m.start() < pos:
            continue
        end = command_end(line, m.end())
        out += line[pos:end] + " " + args
        pos = end
    return out + line[pos:]


# Before the block: fail on the first failing command and say on which line; remember every
# background job, so that `wait` (and the end of the block) fails if one of them failed.
PREAMBLE = r"""__doctest_pids=(); __doctest_last=
trap '[ -n "$!" ] && [ "$!" != "$__doctest_last" ] && { __doctest_last=$!; __doctest_pids+=("$!"); }; true' DEBUG
wait() {
  if [ $# -gt 0 ]; then builtin wait "$@"; return; fi
  local id r left
  # In the order they end, so that a failed job fails the block at once (the rest is stopped).
  while [ ${#__doctest_pids[@]} -gt 0 ]; do
    builtin wait -n -p id "${__doctest_pids[@]}" && r=0 || r=$?
    [ -n "$id" ] || { __doctest_pids=(); break; }
    left=(); for p in "${__doctest_pids[@]}"; do [ "$p" = "$id" ] || left+=("$p"); done
    __doctest_pids=("${left[@]}")
    [ "$r" = 0 ] || { echo "doctest: background job $id exited $r" >&2; return $r; }
  done
  return 0
}
trap 'echo "doctest: block line $((LINENO - __DOCTEST_OFFSET)) exited $?" >&2' ERR
set -eo pipefail
"""


def script_of(block):
    """The block as a bash script, and the lines left out with their reasons."""
    lines, left_out = [], []
    for n, line in enumerate(block.lines):
        reason = next((r for rx, r in block.skip_lines if rx.search(line)), None)
        if reason is not None:
            left_out.append((n, line.strip(), reason))
            lines.append(":")
            continue
        for regex, args in block.args:
            line = with_args(line, regex, args)
        lines.append(line)
    offset = PREAMBLE.count("\n") + 1
    script = f"__DOCTEST_OFFSET={offset}\n" + PREAMBLE + "\n".join(lines) + "\nwait\n"
    return script, lines, left_out


def kill_group(proc, sig):
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass


def run_block(block, workdir, env):
    script, lines, left_out = script_of(block)
    script_file = os.path.join(workdir, ".doctest-block.sh")
    with open(script_file, "w") as f:
        f.write(script)
    out_file = os.path.join(workdir, ".doctest-output.txt")
    start = time.monotonic()
    timed_out = interrupted = terminated = False
    with open(out_file, "wb") as out:
        proc = subprocess.Popen(["bash", script_file], cwd=workdir, env=env, stdout=out,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                start_new_session=True)
        while proc.poll() is None:
            elapsed = time.monotonic() - start
            if block.interrupt_s and not interrupted and elapsed >= block.interrupt_s:
                interrupted = True
                kill_group(proc, signal.SIGINT)
            # What ignores Ctrl-C (asebaplayground) gets what a reader would send next.
            if interrupted and elapsed >= block.interrupt_s + INTERRUPT_GRACE_S and not terminated:
                terminated = True
                kill_group(proc, signal.SIGTERM)
            if elapsed >= block.timeout_s:
                timed_out = True
                kill_group(proc, signal.SIGINT)
                try:
                    proc.wait(5)
                except subprocess.TimeoutExpired:
                    kill_group(proc, signal.SIGKILL)
                break
            time.sleep(0.05)
        proc.wait()
        # Whatever the block left running (a server started with &) stops with the block.
        kill_group(proc, signal.SIGTERM)
        time.sleep(0.2)
        kill_group(proc, signal.SIGKILL)
    elapsed = time.monotonic() - start
    with open(out_file, encoding="utf-8", errors="replace") as f:
        output = f.read()
    problems = []
    rc = proc.returncode
    if timed_out:
        problems.append(f"timed out after {block.timeout_s:g} s")
    elif interrupted and block.exit_code == 0:
        if rc not in INTERRUPTED_EXITS:
            problems.append(f"exit {rc} after Ctrl-C (expected 0 or 130)")
    elif rc != block.exit_code:
        problems.append(f"exit {rc} (expected {block.exit_code})")
    for rx in block.expects:
        if not rx.search(output):
            problems.append(f"output does not match /{rx.pattern}/")
    for rx, value, tol in block.numbers:
        m = rx.search(output)
        if not m:
            problems.append(f"output does not match /{rx.pattern}/")
        elif abs(float(m.group(1)) - value) > tol:
            problems.append(f"/{rx.pattern}/ gave {m.group(1)}, expected {value:g} +- {tol:g}")
    failed_line = None
    m = re.findall(r"^doctest: block line (\d+) exited", output, re.MULTILINE)
    if m:
        failed_line = int(m[-1]) - 1
    return problems, output, elapsed, lines, left_out, failed_line


def scratch_copy(source, build, root):
    """A copy of the source tree's files (tracked and untracked, not ignored), with `build`
    linked to the ctest build tree and deploy/levyswarm running it without building."""
    try:
        files = subprocess.run(["git", "-C", source, "ls-files", "-z", "--cached", "--others",
                                "--exclude-standard"], check=True, capture_output=True).stdout
        names = [n for n in files.decode().split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        names = []
        for d, dirs, fs in os.walk(source):
            dirs[:] = [x for x in dirs if not (d == source and (x.startswith("build") or x in
                                               (".git", "results")))]
            names += [os.path.relpath(os.path.join(d, x), source) for x in fs]
    for n in names:
        src = os.path.join(source, n)
        if not os.path.isfile(src):  # deleted in the working tree
            continue
        dst = os.path.join(root, n)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)
    link = os.path.join(root, "build")
    if os.path.lexists(link):
        shutil.rmtree(link)
    os.symlink(build, link)
    shim = os.path.join(root, "deploy", "levyswarm")
    with open(shim, "w") as f:
        f.write('#!/usr/bin/env bash\n# doc-test: the ctest build tree, never configured or built here\n'
                f'exec {shlex.quote(os.path.join(build, "bin", "levyswarm"))} "$@"\n')
    os.chmod(shim, 0o755)


def doc_files(source):
    files = ["README.md"]
    docs = os.path.join(source, "docs")
    files += sorted(os.path.join("docs", f) for f in os.listdir(docs) if f.endswith(".md"))
    return files


def tail(text, n=15):
    return "\n".join("      | " + l for l in text.rstrip().splitlines()[-n:])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", required=True, help="the levyswarm source tree")
    ap.add_argument("--build", required=True, help="the build tree (with bin/levyswarm)")
    ap.add_argument("--only", action="append", default=[], help="FILE or FILE:LINE (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the blocks, run nothing")
    ap.add_argument("--keep", action="store_true", help="keep the scratch folders")
    ap.add_argument("-v", "--verbose", action="store_true", help="show every block's output")
    o = ap.parse_args()
    source, build = os.path.abspath(o.source), os.path.abspath(o.build)
    if not os.access(os.path.join(build, "bin", "levyswarm"), os.X_OK):
        print(f"doc_test: {build}/bin/levyswarm missing: build the executables first", file=sys.stderr)
        return 2
    try:
        blocks = [b for f in doc_files(source) for b in parse_markdown(os.path.join(source, f), f)]
    except (MarkerError, ValueError, re.error) as e:
        print(f"doc_test: {e}", file=sys.stderr)
        return 2

    def selected(b):
        if not o.only:
            return True
        for s in o.only:
            f, _, line = s.partition(":")
            if b.file == f and (not line or int(line) in (b.line - 1, b.line)):
                return True
        return False

    blocks = [b for b in blocks if selected(b)]
    if o.list:
        for b in blocks:
            print(f"{b.where()}: {'skip: ' + b.skip if b.skip else b.lines[0] if b.lines else ''}")
        return 0

    env = dict(os.environ)
    for k in [k for k in env if k.startswith("LEVYSWARM_") or k == "ROS_DISCOVERY_SERVER"]:
        del env[k]
    env["PYTHONUNBUFFERED"] = "1"
    run, skipped, failed = 0, [], []
    total_start = time.monotonic()
    scratch = tempfile.mkdtemp(prefix="levyswarm-doctest-")
    try:
        for f in dict.fromkeys(b.file for b in blocks):
            workdir = os.path.join(scratch, f.replace("/", "_"))
            os.makedirs(workdir)
            scratch_copy(source, build, workdir)
            env["PATH"] = os.path.join(workdir, "build", "bin") + os.pathsep + os.environ.get("PATH", "")
            for b in (b for b in blocks if b.file == f):
                missing = [p for p in b.needs if not shutil.which(p, path=env["PATH"])]
                reason = b.skip or (", ".join(missing) + " not installed" if missing else "")
                if reason:
                    skipped.append((b.where(), b.lines[0].strip() if b.lines else "", reason))
                    print(f"SKIP {b.where()}: {reason}", flush=True)
                    continue
                problems, output, elapsed, lines, left_out, bad_line = run_block(b, workdir, env)
                run += 1
                for n, line, reason in left_out:
                    skipped.append((b.where(n), line, reason))
                    print(f"SKIP {b.where(n)}: {line}: {reason}", flush=True)
                if problems:
                    at = b.where(bad_line) if bad_line is not None and bad_line < len(lines) else b.where()
                    cmd = lines[bad_line].strip() if bad_line is not None and bad_line < len(lines) \
                        else "; ".join(l.strip() for l in lines if l.strip() and l.strip() != ":")
                    failed.append((at, cmd, problems, output))
                    print(f"FAIL {at} ({elapsed:.1f} s): {cmd}\n  " + "\n  ".join(problems) +
                          "\n" + tail(output, 60), flush=True)
                else:
                    print(f"ok   {b.where()} ({elapsed:.1f} s)", flush=True)
                    if o.verbose:
                        print(tail(output, 1000), flush=True)
    finally:
        if o.keep:
            print(f"scratch folders kept in {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    total = time.monotonic() - total_start
    print(f"\n{run} blocks run, {len(skipped)} skipped, {len(failed)} failed ({total:.0f} s)")
    for where, line, reason in skipped:
        print(f"  skipped {where}: {line}  ({reason})")
    for where, cmd, problems, output in failed:
        print(f"  FAILED {where}: {cmd}\n    " + "\n    ".join(problems) + "\n" + tail(output, 8))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
