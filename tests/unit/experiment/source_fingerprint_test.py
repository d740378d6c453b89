#!/usr/bin/python3
"""The code fingerprint of experiment/cmake/source_fingerprint.cmake on scratch git repositories.

usage: source_fingerprint_test.py PATH/TO/source_fingerprint.cmake
Checks: outside a git work tree (a tarball) it is "unknown"; a clean tree gives 12 hex digits and
dirty = false; an edit gives another fingerprint ending in "+dirty", and two different edits two
different ones; an untracked file in a fingerprinted path makes it dirty; a path outside the list
changes nothing; a new commit of the same trees (a rebase, an amended message) keeps it; a changed
tree changes it; an unchanged output file is not rewritten (no relink).
"""
import os
import re
import subprocess
import sys
import tempfile

SCRIPT = sys.argv[1]
PATHS = "src|top.txt"
failures = []


def fingerprint(source, out):
    subprocess.run(["cmake", f"-DSOURCE={source}", f"-DOUT={out}", f"-DPATHS={PATHS}", "-DBUILD_INFO=test",
                    "-P", SCRIPT], check=True, capture_output=True)
    text = open(out).read()
    m = re.search(r'CodeFingerprint f\{"([^"]*)", "([^"]*)", (true|false)', text)
    return m.group(1), m.group(2), m.group(3) == "true"


def git(repo, *args):
    env = dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@t", GIT_COMMITTER_NAME="t",
               GIT_COMMITTER_EMAIL="t@t")
    subprocess.run(["git", "-C", repo] + list(args), check=True, capture_output=True, env=env)


def expect(cond, what):
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "fp.cc")
    plain = os.path.join(tmp, "tarball")
    os.makedirs(os.path.join(plain, "src"))
    f, c, d = fingerprint(plain, out)
    expect((f, c, d) == ("unknown", "unknown", False), f"no git: {(f, c, d)}")

    repo = os.path.join(tmp, "repo")
    os.makedirs(os.path.join(repo, "src"))
    open(os.path.join(repo, "src", "a.cc"), "w").write("int a;\n")
    open(os.path.join(repo, "top.txt"), "w").write("top\n")
    open(os.path.join(repo, "README"), "w").write("not fingerprinted\n")
    git(repo, "init", "-q")
    git(repo, "add", ".")
    git(repo, "commit", "-q", "-m", "one")
    clean, commit1, dirty = fingerprint(repo, out)
    expect(re.fullmatch(r"[0-9a-f]{12}", clean) and not dirty, f"clean: {clean} {dirty}")
    before = os.stat(out).st_mtime_ns
    fingerprint(repo, out)
    expect(os.stat(out).st_mtime_ns == before, "an unchanged fingerprint must not rewrite its file")

    open(os.path.join(repo, "src", "a.cc"), "w").write("int a = 1;\n")
    edit1, _, dirty = fingerprint(repo, out)
    expect(edit1.endswith("+dirty") and dirty and edit1 != clean, f"edited: {edit1}")
    open(os.path.join(repo, "src", "a.cc"), "w").write("int a = 2;\n")
    edit2, _, _ = fingerprint(repo, out)
    expect(edit2 != edit1, "two different edits, two fingerprints")
    open(os.path.join(repo, "src", "a.cc"), "w").write("int a;\n")
    expect(fingerprint(repo, out)[0] == clean, "reverted: clean again")

    open(os.path.join(repo, "src", "new.cc"), "w").write("int b;\n")
    untracked, _, dirty = fingerprint(repo, out)
    expect(dirty and untracked != clean, "an untracked file in a path is dirty")
    os.remove(os.path.join(repo, "src", "new.cc"))
    open(os.path.join(repo, "README"), "w").write("edited, outside the paths\n")
    expect(fingerprint(repo, out)[:3:2] == (clean, False), "outside the paths: unchanged")

    git(repo, "commit", "-q", "-a", "-m", "docs only")
    git(repo, "commit", "-q", "--amend", "-m", "a rebased commit")
    same, commit2, _ = fingerprint(repo, out)
    expect(same == clean and commit2 != commit1, f"same trees, new commit: {same} {commit2}")
    open(os.path.join(repo, "top.txt"), "w").write("changed\n")
    git(repo, "commit", "-q", "-a", "-m", "code")
    expect(fingerprint(repo, out)[0] != clean, "a changed tree, another fingerprint")

for line in failures:
    print(line, file=sys.stderr)
print(f"source_fingerprint_test: {len(failures)} failures")
sys.exit(1 if failures else 0)
