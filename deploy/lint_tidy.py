#!/usr/bin/env python3
"""clang-tidy over the translation units of a build (deploy/lint.sh tidy calls this).

  deploy/lint_tidy.py BUILD_DIR PATH...

Runs one clang-tidy process per translation unit of BUILD_DIR/compile_commands.json whose
source is one of PATH... or lies under one of them (relative to the repository root), ANTISWING_LINT_JOBS at a
time (default 2), with the checks and header filter of .clang-tidy; every finding is an error.

A result cache keeps the translation units that passed: a unit is run again only when its key
changes. The key is a hash of the clang-tidy version, .clang-tidy, the unit's compile command
and the contents of the unit and of every header it includes (the dependencies Ninja recorded
when it compiled the unit), with the paths of the checkout and of the build directory taken
out, so that every checkout and build directory of a machine shares one cache (like ccache).
A unit Ninja has not compiled yet has no key and always runs. The cache lives in
$ANTISWING_LINT_CACHE_DIR (default $XDG_CACHE_HOME/antiswing/clang-tidy, else
~/.cache/antiswing/clang-tidy); ANTISWING_LINT_CACHE=0 switches it off.

Prints the findings, then one line of totals (wall time, CPU time of the clang-tidy processes)
and the slowest units.
Exits 1 on any finding, 2 on bad usage.
"""
import concurrent.futures
import hashlib
import json
import os
import re
import resource
import shlex
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NOISE = re.compile(r"^\d+ warnings? (and \d+ errors? )?generated\.$|^Suppressed \d+ warnings|^Use -header-filter|"
                   r"^Error while processing")


def ninja_deps(build: Path) -> dict:
    """Object (relative to build) -> list of the files it was compiled from, as Ninja recorded them."""
    try:
        out = subprocess.run(["ninja", "-C", str(build), "-t", "deps"], capture_output=True, text=True,
                             check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return {}
    deps, current = {}, None
    for line in out.splitlines():
        if not line.strip():
            current = None
        elif not line.startswith(" "):
            target = line.split(":", 1)[0]
            current = None if "STALE" in line or "deps not found" in line else deps.setdefault(target, [])
        elif current is not None:
            current.append(line.strip())
    return deps


_file_hashes = {}


def file_hash(path: Path) -> str:
    key = str(path)
    if key not in _file_hashes:
        try:
            _file_hashes[key] = hashlib.sha256(path.read_bytes()).hexdigest()
        except OSError:
            _file_hashes[key] = "missing"
    return _file_hashes[key]


def normalise(text: str, build: Path) -> str:
    """`text` without the build directory's and the checkout's paths."""
    return text.replace(str(build), "<build>").replace(str(ROOT), "<root>")


def unit_key(base: str, entry: dict, build: Path, deps: dict):
    output = entry.get("output")
    if output is None:  # older CMake: take -o from the command
        args = entry.get("arguments") or shlex.split(entry.get("command", ""))
        output = args[args.index("-o") + 1] if "-o" in args else None
    if output is None or output not in deps:
        return None
    h = hashlib.sha256(base.encode())
    # -Werror is left out: clang-tidy runs with -Wno-error, so presets default and ci share results.
    command = (entry.get("command") or " ".join(entry.get("arguments", []))).replace(" -Werror ", " ")
    h.update(normalise(command, build).encode())
    for d in [entry["file"]] + deps[output]:
        p = Path(d) if os.path.isabs(d) else build / d
        h.update(f"{normalise(str(p), build)}\0{file_hash(p)}\0".encode())
    return h.hexdigest()


def run_one(build: Path, rel: str):
    start = time.monotonic()
    # -Wno-error: the same findings whether or not the build makes compiler warnings errors (preset ci).
    proc = subprocess.run(["clang-tidy", "-p", str(build), "--quiet", "--warnings-as-errors=*", "--extra-arg=-Wno-error", rel], cwd=ROOT,
                          capture_output=True, text=True)
    text = "\n".join(l for l in (proc.stdout + proc.stderr).splitlines() if not NOISE.match(l))
    return rel, proc.returncode, text, time.monotonic() - start


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    build = Path(sys.argv[1]).resolve()
    paths = [p.rstrip("/") for p in sys.argv[2:]]
    db = build / "compile_commands.json"
    if not db.is_file():
        print(f"lint: no {db}", file=sys.stderr)
        return 2
    entries = {}
    for e in json.loads(db.read_text()):
        f = Path(e["file"]) if os.path.isabs(e["file"]) else Path(e["directory"]) / e["file"]
        try:
            rel = f.resolve().relative_to(ROOT).as_posix()
        except ValueError:
            continue  # generated sources in the build tree
        if any(rel == p or rel.startswith(p + "/") for p in paths) and not rel.startswith("build/"):
            entries.setdefault(rel, e)
    missing = [p for p in paths if not (ROOT / p).exists()]
    if missing:
        print(f"lint: no such path {' '.join(missing)}", file=sys.stderr)
        return 2
    use_cache = os.environ.get("ANTISWING_LINT_CACHE", "1") != "0"
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    cache = Path(os.environ.get("ANTISWING_LINT_CACHE_DIR") or Path(xdg) / "antiswing" / "clang-tidy")
    keys = {}
    if use_cache:
        cache.mkdir(parents=True, exist_ok=True)
        version = subprocess.run(["clang-tidy", "--version"], capture_output=True, text=True).stdout
        config = (ROOT / ".clang-tidy").read_text()
        deps = ninja_deps(build)
        base = version + "\0" + config + "\0"
        keys = {rel: unit_key(base, e, build, deps) for rel, e in entries.items()}
    todo = [rel for rel in sorted(entries) if not (keys.get(rel) and (cache / keys[rel]).exists())]
    jobs = max(1, int(os.environ.get("ANTISWING_LINT_JOBS", "2")))
    print(f"lint: clang-tidy on {len(entries)} translation units ({len(entries) - len(todo)} unchanged since a clean "
          f"run, {len(todo)} to run, {jobs} at a time)", flush=True)
    start = time.monotonic()
    failed, times = [], []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for rel, rc, text, seconds in pool.map(lambda r: run_one(build, r), todo):
            times.append((seconds, rel))
            if rc != 0 or text.strip():
                failed.append(rel)
                print(text if text.strip() else f"{rel}: clang-tidy exited {rc}", flush=True)
            elif keys.get(rel):
                (cache / keys[rel]).touch()
    wall = time.monotonic() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    times.sort(reverse=True)
    print(f"lint: {len(todo)} runs in {wall:.0f} s wall, {usage.ru_utime + usage.ru_stime:.0f} s CPU "
          f"(user + system); {len(failed)} with findings")
    for seconds, rel in times[:5]:
        print(f"lint:   {seconds:5.1f} s  {rel}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
