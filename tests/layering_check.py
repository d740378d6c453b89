#!/usr/bin/python3
"""Dependencies point down only (DESIGN.md, "Dependencies point down").

Reads every #include "..." of the project's C++ files and every target_link_libraries and
target_include_directories of its CMakeLists.txt, and fails (exit 1, one line per edge) on
  - an upward edge: a file or target of a lower layer using one of a higher layer;
  - a reach into another folder's src/ (its private headers), by include or include path;
  - a heavy header out of its room: Fast DDS only in the bus (bus/) and the process adapters
    (*/node), Bullet only in the world's sources (world/src);
  - a light process linking, even through others, what it must not carry: the brain
    (levyswarm-agent) no physics engine and no world.
Usage: layering_check.py [ROOT]   (ROOT: the source tree, default: this file's parent's parent)
"""
import os
import re
import sys

# Longest prefix wins. Same rank: allowed both ways (agents' rng is used by world).
LAYERS = [
    ("idl/codec/", 1, "the frame and command codec"),
    ("idl/", 0, "messages"),
    ("bus/", 0, "bus"),
    ("agents/node/", 4, "process"),
    ("agents/python/", 4, "Python brains' host"),
    ("agents/", 1, "pure core"),
    ("world/beacon/node/", 4, "process"),
    ("world/node/", 4, "process"),
    ("world/", 1, "pure core"),
    ("hw_bridge/node/", 4, "process"),
    ("hw_bridge/tools/", 4, "process"),
    ("hw_bridge/", 1, "pure core"),
    ("config/", 2, "config"),
    ("process/", 3, "process flags and command line"),
    ("sim/", 3, "trial and lockstep core"),
    ("experiment/", 4, "experiments"),
    ("record/node/", 4, "process"),
    ("record/", 1, "pure core"),
    ("view/", 4, "process"),
    ("deploy/", 5, "front door"),
]
SKIP = ("build", ".git", "tests", "bench")
# Headers confined to their rooms (path prefixes, or a "/node/" folder: the process adapters).
FAST_DDS_ROOMS = ("bus/", "/node/")
CONFINED = [
    (re.compile(r'^\s*#\s*include\s+[<"](?:fastdds|fastrtps)/[^>"]+[>"]', re.M), FAST_DDS_ROOMS, "a Fast DDS header"),
    (re.compile(r'^\s*#\s*include\s+"[^"]*PubSubTypes\.h"', re.M), FAST_DDS_ROOMS, "Fast DDS type support"),
    (re.compile(r'^\s*#\s*include\s+[<"](?:btBullet\w*\.h|BulletCollision/|BulletDynamics/|LinearMath/)[^>"]*[>"]', re.M),
     ("world/src/",), "a Bullet header"),
    (re.compile(r'^\s*#\s*include\s+[<"](?:pybind11/[^>"]+|Python\.h)[>"]', re.M),
     ("agents/python/", "deploy/python/"), "a pybind11 or Python header"),
]
# What a process must not link, directly or through the libraries it links.
MUST_NOT_LINK = {"levyswarm-agent": ("PkgConfig::BULLET", "levyswarm::world", "levyswarm_world", "levyswarm::sim")}


def in_room(rel, rooms):
    return any(rel.startswith(r) if not r.startswith("/") else r in "/" + rel for r in rooms)
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer(rel):
    best = None
    for prefix, rank, name in LAYERS:
        if rel.startswith(prefix) and (best is None or len(prefix) > len(best[0])):
            best = (prefix, rank, name)
    return best


def module(rel):
    """The folder that owns a path: the part before /src/, /include/ or /node/, else its dir."""
    m = re.match(r"(.*?)/(src|include)/", rel)
    return m.group(1) if m else os.path.dirname(rel)


def sources(root):
    for d, dirs, files in os.walk(root):
        rel_d = os.path.relpath(d, root)
        if rel_d.split(os.sep)[0] in SKIP:
            dirs[:] = []
            continue
        for f in files:
            yield os.path.normpath(os.path.join(rel_d, f)).replace(os.sep, "/")


def check(root):
    files = list(sources(root))
    by_suffix = {}
    for f in files:
        if f.endswith((".h", ".hpp")):
            parts = f.split("/")
            for i in range(len(parts)):
                by_suffix.setdefault("/".join(parts[i:]), []).append(f)
    errors = []
    # Includes.
    for f in files:
        if not f.endswith((".h", ".hpp", ".cc", ".cpp")) or layer(f) is None:
            continue
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        for pattern, rooms, what in CONFINED:
            if in_room(f, rooms):
                continue
            for m in pattern.finditer(text):
                n = text.count("\n", 0, m.start()) + 1
                rooms_text = " and ".join(r if not r.startswith("/") else "*" + r for r in rooms)
                errors.append(f"{f}:{n}: includes {what} ({m.group(0).split(None, 1)[-1].strip()}) outside {rooms_text}")
        for n, inc in ((text.count("\n", 0, m.start()) + 1, m.group(1)) for m in INCLUDE.finditer(text)):
            local = os.path.normpath(os.path.join(os.path.dirname(f), inc)).replace(os.sep, "/")
            targets = [local] if local in files else by_suffix.get(inc.lstrip("./"), [])
            for t in targets:
                lt = layer(t)
                if lt is None:
                    continue
                if lt[1] > layer(f)[1]:
                    errors.append(f"{f}:{n}: includes {t} ({lt[2]}, {lt[0]}) from {layer(f)[2]} ({layer(f)[0]}): upward edge")
                # A folder's own tools and processes may use its src/ (hw_bridge/tools, world/node).
                if "/src/" in "/" + t and not f.startswith(module(t) + "/"):
                    errors.append(f"{f}:{n}: includes {t}: another folder's src/")
    # CMake targets and their links.
    owner = {}
    cmake_files = [f for f in files if f.endswith("CMakeLists.txt")]
    texts = {}
    for f in cmake_files:
        with open(os.path.join(root, f), encoding="utf-8") as fh:
            texts[f] = re.sub(r"#[^\n]*", "", fh.read())
        d = os.path.dirname(f)
        for m in re.finditer(r"add_(?:library|executable)\(\s*([\w:.-]+)\s+(ALIAS\s+([\w:.-]+))?", texts[f]):
            name = m.group(1)
            # A target's sources decide its layer: the first source named after the target.
            src = re.match(r"[^)]*?\s([\w/.-]+\.cc)", " " + texts[f][m.end():m.end() + 400])
            where = d + "/" + (src.group(1) if src and not m.group(2) else "")
            owner[name] = where
    links = {}
    for text in texts.values():
        for m in re.finditer(r"target_link_libraries\(\s*([\w:.-]+)([^)]*)\)", text):
            deps = [d for d in re.findall(r"[\w:.-]+", m.group(2)) if d not in ("PUBLIC", "PRIVATE", "INTERFACE")]
            links.setdefault(m.group(1), []).extend(deps)
    aliases = {}
    for text in texts.values():
        for m in re.finditer(r"add_library\(\s*([\w:.-]+)\s+ALIAS\s+([\w:.-]+)", text):
            aliases[m.group(1)] = m.group(2)
    for target, banned in MUST_NOT_LINK.items():
        seen, todo = set(), [target]
        while todo:
            t = todo.pop()
            for d in links.get(aliases.get(t, t), []):
                if d in seen:
                    continue
                seen.add(d)
                todo.append(d)
        for b in banned:
            if b in seen:
                errors.append(f"CMakeLists.txt: {target} links {b} (through its libraries): a light process must not")
    for f, text in texts.items():
        for m in re.finditer(r"target_link_libraries\(\s*([\w:.-]+)([^)]*)\)", text):
            user = m.group(1)
            if user not in owner or layer(owner[user]) is None:
                continue
            for dep in re.findall(r"levyswarm::[\w]+|levyswarm_[\w]+", m.group(2)):
                if dep not in owner or layer(owner[dep]) is None:
                    continue
                lu, ld = layer(owner[user]), layer(owner[dep])
                if ld[1] > lu[1]:
                    errors.append(f"{f}: {user} ({lu[2]}, {lu[0]}) links {dep} ({ld[2]}, {ld[0]}): upward edge")
        for m in re.finditer(r"target_include_directories\(\s*([\w:.-]+)([^)]*)\)", text):
            d = os.path.dirname(f)
            for path in re.findall(r"\$\{(?:PROJECT_SOURCE_DIR|CMAKE_SOURCE_DIR)\}/([\w/.-]+)", m.group(2)):
                if path.endswith("src") and not path.startswith(d):
                    errors.append(f"{f}: {m.group(1)} adds {path} to its include path: another folder's src/")
    return errors


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    errors = check(root)
    for e in errors:
        print(e)
    if errors:
        print(f"layering_check: {len(errors)} edge(s) against the layers (DESIGN.md, 'Dependencies point down')")
        return 1
    print("layering_check: every include and link points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
