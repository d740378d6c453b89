#!/usr/bin/python3
"""Checks doc_test.py itself on a made-up source tree: that it fails what fails (a command, a
background job, an expectation, a number), skips what is marked, appends args where they
belong, stops what runs until Ctrl-C, and never writes into the source tree."""

import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))

README = '''# made up

<!-- doctest: expect ^hello$ -->
```sh
echo hello
```

```sh
true
false
echo not reached
```

```sh
(sleep 0.2; exit 3) &
sleep 30 &
wait
```

<!-- doctest: skip needs a robot -->
```sh
false
```

<!-- doctest: args --max-time 5 -->
<!-- doctest: args "levyswarm view" --duration 1 -->
<!-- doctest: expect ^run a\\.yaml --max-time 5$ -->
<!-- doctest: expect ^view --open b --duration 1$ -->
<!-- doctest: expect ^experiment c\\.yaml --jobs 2 --max-time 5$ -->
```sh
levyswarm run a.yaml   # a comment
build/bin/levyswarm view --open b
deploy/levyswarm experiment c.yaml --jobs 2 & wait
```

<!-- doctest: number "took ([0-9.]+) s" 74.4 0.05 -->
```sh
echo "took 74.5 s"
```

<!-- doctest: interrupt 1 -->
<!-- doctest: expect ^started$ -->
```bash
echo started
sleep 100
```

<!-- doctest: skip-line "rm -rf" wipes the tree -->
<!-- doctest: exit 4 -->
```sh
rm -rf /
echo changed > README.md
exit 4
```
'''

DOC = '''# a doc

- a list item:

  <!-- doctest: expect ^indented$ -->
  ```shell
  echo indented
  ```

```console
$ echo from a console block
not a command
```
'''

EXPECTED_LINES = [
    "ok   README.md:5 ",
    "FAIL README.md:10 (",  # `false`, its own line
    "exit 1 (expected 0)",
    "FAIL README.md:17 ",  # the `wait` of a failed background job
    "doctest: background job",
    "SKIP README.md:22: needs a robot",
    "ok   README.md:31 ",
    "FAIL README.md:38 ",
    "gave 74.5, expected 74.4 +- 0.05",
    "ok   README.md:44 ",
    "SKIP README.md:51: rm -rf /: wipes the tree",
    "ok   README.md:51 ",
    "ok   docs/a.md:7 ",
    "ok   docs/a.md:11 ",
    "9 blocks run, 2 skipped, 3 failed",
]


def main():
    with tempfile.TemporaryDirectory() as root:
        source, build = os.path.join(root, "src"), os.path.join(root, "build")
        os.makedirs(os.path.join(source, "docs"))
        os.makedirs(os.path.join(source, "deploy"))
        os.makedirs(os.path.join(build, "bin"))
        with open(os.path.join(source, "README.md"), "w") as f:
            f.write(README)
        with open(os.path.join(source, "docs", "a.md"), "w") as f:
            f.write(DOC)
        with open(os.path.join(source, "deploy", "levyswarm"), "w") as f:
            f.write("#!/bin/sh\necho deploy/levyswarm must not run\nexit 1\n")
        fake = os.path.join(build, "bin", "levyswarm")
        with open(fake, "w") as f:
            f.write('#!/bin/sh\necho "$@"\n')
        os.chmod(fake, 0o755)
        start = time.monotonic()
        p = subprocess.run([sys.executable, os.path.join(HERE, "doc_test.py"), "--source", source,
                            "--build", build], capture_output=True, text=True)
        elapsed = time.monotonic() - start
        out = p.stdout + p.stderr
        problems = [f"missing: {line!r}" for line in EXPECTED_LINES if line not in out]
        if p.returncode != 1:
            problems.append(f"exit {p.returncode}, expected 1 (blocks failed)")
        if "not reached" in out:
            problems.append("a block went on after a failed command")
        with open(os.path.join(source, "README.md")) as f:
            if f.read() != README:
                problems.append("a block wrote into the source tree")
        # The failed background job ends its block at once, not after the other job's 30 s.
        if elapsed > 25:
            problems.append(f"took {elapsed:.0f} s: a failed background job did not end its block")
        if problems:
            print(out)
            print("doc_test_check: " + "; ".join(problems))
            return 1
        print(f"doc_test_check: ok ({elapsed:.1f} s)")
        return 0


if __name__ == "__main__":
    sys.exit(main())
