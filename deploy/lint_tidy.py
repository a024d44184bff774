#!/usr/bin/env python3
"""clang-tidy over the translation units of a build (deploy/lint.sh tidy and tidy-ledger call this).

  deploy/lint_tidy.py BUILD_DIR PATH...           check
  deploy/lint_tidy.py --ledger BUILD_DIR PATH...  check, then write the ledger of the clean units
  deploy/lint_tidy.py --keys BUILD_DIR PATH...    print each unit's key and path, run nothing

Runs one clang-tidy process per translation unit of BUILD_DIR/compile_commands.json whose
source is one of PATH... or lies under one of them (relative to the repository root),
ANTISWING_LINT_JOBS at a time (default 2), with the checks and header filter of .clang-tidy;
every finding is an error.

A unit is not run when its key says it was checked clean before: the key is in the committed
ledger (deploy/tidy_ledger.txt, or $ANTISWING_LINT_LEDGER; empty: no ledger) or in the user's
result cache ($ANTISWING_LINT_CACHE_DIR, default $XDG_CACHE_HOME/antiswing/clang-tidy, else
~/.cache/antiswing/clang-tidy; ANTISWING_LINT_CACHE=0 switches both off). A passing run adds its
key to the cache; --ledger rewrites the ledger with the keys of the units under PATH... that are
clean (from the ledger, the cache or this run; lines of units outside PATH... are kept).

The key (unit_key) is a hash of: clang-tidy's version, how this script calls it, every
.clang-tidy from the unit's directory up to the repository root, the unit's compile command
normalised (normalise_command: no -o, -g*, warning flags, -O level only as the class of
predefined macros it sets, paths of the checkout and of the build directory replaced), and the
path and contents of the unit and of every file the preprocessor read for it (system headers
and generated headers in the build tree included, the latter with the paths taken out of their
text). The file list is the one Ninja recorded when it compiled the unit if Ninja would not
compile it again (`ninja -n`), else the compiler's own `-M` list from the compile command.
So one ledger serves every checkout and every preset whose commands differ only in those flags
(default and ci). A passing unit is recorded only if its key is unchanged after the run.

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
LEDGER = ROOT / "deploy" / "tidy_ledger.txt"
NOISE = re.compile(r"^\d+ warnings? (and \d+ errors? )?generated\.$|^Suppressed \d+ warnings|^Use -header-filter|"
                   r"^Error while processing")
# How clang-tidy is called (part of the key). -Wno-error: the same findings whether or not the
# build makes compiler warnings errors (preset ci).
TIDY_ARGS = ["--quiet", "--warnings-as-errors=*", "--extra-arg=-Wno-error"]


def normalise(text: str, build: Path, root: Path = ROOT) -> str:
    """`text` without the build directory's and the checkout's paths (whole path components only)."""
    for path, name in ((str(build), "<build>"), (str(root), "<root>")):
        text = re.sub(re.escape(path) + r"(?![^/\s\"'=:;,)])", name, text)
    return text


def optimisation_class(level: str) -> str:
    """The predefined macros an -O level sets: none at -O0, __OPTIMIZE__ from -O1 (-O, -Og, -O2,
    -O3 alike), with __OPTIMIZE_SIZE__ at -Os/-Oz, with __FAST_MATH__ at -Ofast. Only macros can
    change what clang-tidy sees; the optimiser does not run."""
    if level in ("0", ""):
        return "0" if level == "0" else "1"  # plain -O is -O1
    if level in ("s", "z"):
        return "s"
    if level == "fast":
        return "fast"
    return "1"


def normalise_command(args: list, build: Path, root: Path = ROOT) -> list:
    """The compile command without what cannot change a clang-tidy result with our checks: the
    output (-o), debug information (-g*), warning switches (-W..., -Werror, -Wno-...: with
    `Checks: -*,...` no compiler warning is a finding, and clang-tidy adds -Wno-error); the -O
    level only as its class of predefined macros. Kept: everything else, -D, -U, -I, -std,
    -f..., -m..., and the -W forms that are not warnings or can make errors (-Wp, -Wa, -Wl,
    -Werror=...). Paths of the checkout and of the build directory are replaced."""
    out, opt, i = [], "0", 0
    while i < len(args):
        a = args[i]
        if a == "-o":
            i += 2
            continue
        i += 1
        if a.startswith("-o") and len(a) > 2:
            continue
        if a.startswith("-g") and a != "-gcc-toolchain":
            continue
        if a.startswith("-O"):
            opt = optimisation_class(a[2:])
            continue
        if a.startswith("-W") and not a.startswith(("-Wp,", "-Wa,", "-Wl,", "-Werror=")):
            continue
        out.append(normalise(a, build, root))
    return out + [f"<optimisation class {opt}>"]


def command_args(entry: dict) -> list:
    return entry.get("arguments") or shlex.split(entry.get("command", ""))


def entry_output(entry: dict):
    output = entry.get("output")
    if output is None:  # older CMake: take -o from the command
        args = command_args(entry)
        output = args[args.index("-o") + 1] if "-o" in args else None
    return output


def ninja_deps(build: Path) -> dict:
    """Object (relative to build) -> the files it was compiled from, as Ninja recorded them, for
    the objects Ninja considers up to date (a dry run would not rebuild them: so no source,
    header or command changed since; else the recorded list may lack a newly included header)."""
    try:
        out = subprocess.run(["ninja", "-C", str(build), "-t", "deps"], capture_output=True, text=True,
                             check=True).stdout
        dry = subprocess.run(["ninja", "-C", str(build), "-n", "-v"], capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return {}
    if re.search(r"Re-running CMake|--regenerate-during-build", dry):
        return {}  # the build files are out of date: ninja cannot tell which objects are
    dirty = set(re.findall(r" -o (\S+)", dry))
    deps, current = {}, None
    for line in out.splitlines():
        if not line.strip():
            current = None
        elif not line.startswith(" "):
            target = line.split(":", 1)[0]
            stale = "STALE" in line or "deps not found" in line or target in dirty
            current = None if stale else deps.setdefault(target, [])
        elif current is not None:
            current.append(line.strip())
    return deps


def compiler_deps(entry: dict):
    """The files the compiler's preprocessor reads for the unit (`-M` on its compile command), or
    None if the compiler fails."""
    args, clean, i = command_args(entry), [], 0
    while i < len(args):
        if args[i] == "-o":
            i += 2
            continue
        clean.append(args[i])
        i += 1
    proc = subprocess.run(clean + ["-M"], cwd=entry["directory"], capture_output=True, text=True)
    if proc.returncode != 0:
        return None
    text = proc.stdout.replace("\\\n", " ")
    text = text.split(":", 1)[1] if ":" in text else ""
    return [p.replace("\\ ", " ") for p in re.split(r"(?<!\\)\s+", text) if p]


_file_hashes = {}


def file_hash(path: Path, build: Path, root: Path, memo: dict = _file_hashes) -> str:
    """Hash of a file's contents; of a file in the build tree (generated headers: the Cyclone
    ones name their own path and the IDL's in a comment, and make their include guard of the
    path, DDSC__WORK_..._BUILD_DEFAULT_IDL_GEN_..._H), with those paths taken out first."""
    key = str(path)
    if key not in memo:
        try:
            data = path.read_bytes()
            if str(path).startswith(str(build) + "/"):
                text = normalise(data.decode("utf-8", "surrogateescape"), build, root)
                for p, name in ((build, "<BUILD>"), (root, "<ROOT>")):  # include guards made of the path
                    text = text.replace(re.sub(r"[^A-Za-z0-9]", "_", str(p)).upper(), name)
                data = text.encode("utf-8", "surrogateescape")
            memo[key] = hashlib.sha256(data).hexdigest()
        except OSError:
            memo[key] = "missing"
    return memo[key]


def config_chain(source: Path, root: Path) -> str:
    """Every .clang-tidy clang-tidy may read for the unit: from its directory up to the root."""
    parts, d = [], source.parent
    while True:
        f = d / ".clang-tidy"
        if f.is_file():
            parts.append(f"{normalise(str(f), root, root)}\0{f.read_text()}\0")
        if d == root or d == d.parent:
            break
        d = d.parent
    return "".join(parts)


def tidy_version() -> str:
    """clang-tidy --version without the line naming this machine's CPU."""
    text = subprocess.run(["clang-tidy", "--version"], capture_output=True, text=True).stdout
    return "\n".join(l for l in text.splitlines() if "Host CPU" not in l)


def unit_key(base: str, entry: dict, build: Path, files: list, root: Path = ROOT, memo: dict = _file_hashes) -> str:
    """The key of a unit: `base` (clang-tidy version and arguments), its .clang-tidy chain, its
    normalised command and the paths and contents of `files` (the unit and what it includes;
    relative paths are relative to the build directory), in a canonical order."""
    source = Path(entry["file"]) if os.path.isabs(entry["file"]) else Path(entry["directory"]) / entry["file"]
    h = hashlib.sha256(base.encode())
    h.update(config_chain(Path(os.path.normpath(source)), root).encode())
    h.update(normalise(entry["directory"], build, root).encode() + b"\0")
    h.update("\0".join(normalise_command(command_args(entry), build, root)).encode() + b"\0")
    seen = {}
    for d in [str(source)] + list(files):
        p = Path(os.path.normpath(d if os.path.isabs(d) else build / d))
        seen[normalise(str(p), build, root)] = p
    for name in sorted(seen):
        h.update(f"{name}\0{file_hash(seen[name], build, root, memo)}\0".encode())
    return h.hexdigest()


def run_one(build: Path, rel: str):
    start = time.monotonic()
    proc = subprocess.run(["clang-tidy", "-p", str(build)] + TIDY_ARGS + [rel], cwd=ROOT, capture_output=True, text=True)
    text = "\n".join(l for l in (proc.stdout + proc.stderr).splitlines() if not NOISE.match(l))
    return rel, proc.returncode, text, time.monotonic() - start


def read_ledger(path) -> dict:
    """key -> unit path of the ledger's lines `<key> <path>` (# comments)."""
    keys = {}
    if path and Path(path).is_file():
        for line in Path(path).read_text().splitlines():
            fields = line.split()
            if fields and not line.startswith("#"):
                keys[fields[0]] = fields[1] if len(fields) > 1 else ""
    return keys


def write_ledger(path: Path, lines: list):
    header = ("# Keys of the translation units checked clang-tidy clean (deploy/lint_tidy.py: what a key\n"
              "# covers), `<key> <unit>`, sorted by unit. Written by `deploy/lint.sh tidy-ledger build/default`;\n"
              "# commit it after changing code. A unit whose key is here is not checked again.\n")
    lines = sorted(set(lines), key=lambda kv: (kv[1], kv[0]))
    Path(path).write_text(header + "".join(f"{k} {rel}\n" for k, rel in lines))


def main() -> int:
    argv = sys.argv[1:]
    mode = argv.pop(0)[2:] if argv and argv[0] in ("--ledger", "--keys") else "check"
    if len(argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    build = Path(argv[0]).resolve()
    paths = [p.rstrip("/") for p in argv[1:]]
    db = build / "compile_commands.json"
    if not db.is_file():
        print(f"lint: no {db}", file=sys.stderr)
        return 2
    missing = [p for p in paths if not (ROOT / p).exists()]
    if missing:
        print(f"lint: no such path {' '.join(missing)}", file=sys.stderr)
        return 2
    in_scope = lambda rel: any(rel == p or rel.startswith(p + "/") for p in paths) or paths == ["."]
    entries = {}
    for e in json.loads(db.read_text()):
        f = Path(e["file"]) if os.path.isabs(e["file"]) else Path(e["directory"]) / e["file"]
        try:
            rel = f.resolve().relative_to(ROOT).as_posix()
        except ValueError:
            continue  # generated sources in the build tree
        if in_scope(rel) and not rel.startswith("build/"):
            entries.setdefault(rel, e)
    use_cache = os.environ.get("ANTISWING_LINT_CACHE", "1") != "0" or mode == "keys"
    ledger_path = os.environ.get("ANTISWING_LINT_LEDGER", str(LEDGER)) if use_cache else ""
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    cache = Path(os.environ.get("ANTISWING_LINT_CACHE_DIR") or Path(xdg) / "antiswing" / "clang-tidy")
    jobs = max(1, int(os.environ.get("ANTISWING_LINT_JOBS", "2")))
    keys, ledger, unit_files = {}, read_ledger(ledger_path), {}
    base = ""
    if use_cache:
        cache.mkdir(parents=True, exist_ok=True)
        base = tidy_version() + "\0" + " ".join(TIDY_ARGS) + "\0"
        deps = ninja_deps(build)

        def key_of(item):
            rel, e = item
            files = deps.get(entry_output(e))
            if files is None:
                files = compiler_deps(e)
            unit_files[rel] = files
            return rel, (unit_key(base, e, build, files) if files is not None else None)

        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            keys = dict(pool.map(key_of, sorted(entries.items())))
    if mode == "keys":
        for rel in sorted(entries):
            print(f"{keys.get(rel) or 'none'} {rel}")
        return 0
    by_ledger = [rel for rel in sorted(entries) if keys.get(rel) in ledger]
    by_cache = [rel for rel in sorted(entries) if rel not in by_ledger and keys.get(rel) and (cache / keys[rel]).exists()]
    todo = [rel for rel in sorted(entries) if rel not in by_ledger and rel not in by_cache]
    ledger_name = normalise(str(Path(ledger_path).resolve()), build).replace("<root>/", "") if ledger_path else "none"
    print(f"lint: clang-tidy on {len(entries)} translation units: {len(by_ledger)} skipped by the ledger, "
          f"{len(by_cache)} skipped by the cache, {len(todo)} to run ({jobs} at a time; ledger {ledger_name})",
          flush=True)
    start = time.monotonic()
    failed, passed, times = [], [], []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for rel, rc, text, seconds in pool.map(lambda r: run_one(build, r), todo):
            times.append((seconds, rel))
            if rc != 0 or text.strip():
                failed.append(rel)
                print(text if text.strip() else f"{rel}: clang-tidy exited {rc}", flush=True)
            elif keys.get(rel) and unit_key(base, entries[rel], build, unit_files[rel], ROOT, {}) != keys[rel]:
                # A file changed while the unit was checked: what passed may not be what the key names.
                print(f"lint: {rel} changed during its run: not recorded as clean", flush=True)
            else:
                passed.append(rel)
                if keys.get(rel):
                    (cache / keys[rel]).touch()
    wall = time.monotonic() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    times.sort(reverse=True)
    print(f"lint: {len(todo)} runs in {wall:.0f} s wall, {usage.ru_utime + usage.ru_stime:.0f} s CPU "
          f"(user + system); {len(failed)} with findings")
    for seconds, rel in times[:5]:
        print(f"lint:   {seconds:5.1f} s  {rel}")
    if mode == "ledger" and ledger_path:
        kept = [(k, rel) for k, rel in ledger.items() if not in_scope(rel)]
        clean = [(keys[rel], rel) for rel in by_ledger + by_cache + passed if keys.get(rel)]
        write_ledger(Path(ledger_path), kept + clean)
        print(f"lint: ledger {ledger_name}: {len(clean)} clean units of {len(entries)} under {' '.join(paths)}, "
              f"{len(kept)} lines of other units kept")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
