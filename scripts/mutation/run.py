#!/usr/bin/env python3
"""Mutation run: applies each hand-picked one-line mutant of mutants.py to a
copy of the source tree, rebuilds incrementally, runs the tests named for it
and reports which mutants survive. Outside the default CI (it rebuilds once
per mutant); docs/mutation.md describes the method and holds the last table.

  CCACHE_DIR=... CCACHE_BASEDIR=... nice -n 10 scripts/mutation/run.py \
      [--only ID ...] [--table FILE] [--json FILE] [--jobs 2]

The checkout itself is never modified. Its files (without build*/ and .git)
are copied to <workdir>/src. With --isolation bind (the default, needs
root), the run then continues in a private mount namespace in which that
copy is bind-mounted over the checkout's own path, and builds in
<checkout>/build there: every path and flag equals the checkout's build, so
the shared compiler cache serves all but the mutated file. With
--isolation copy the copy is built where it lies (<workdir>/src/build, with
<workdir>/shared linking the checkout's ../shared); test sources then miss
the cache once, because their compile definitions name the source path.

Every mutant is first checked to apply exactly. The unmutated tree is built
and each named test selection run first: a selection that fails unmutated
makes its mutants "invalid". A mutant whose code does not compile is
"stillborn", not killed; a test selection that fails, crashes or times out
kills it. Exit code: 0 when every valid mutant is killed, 1 when some
survive, 2 for bad usage (an unknown id, a mutant that does not apply).
"""

import argparse
import json
import shlex
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from mutants import MUTANTS  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


def locate(text, m):
    """The offset of the mutant's `old` in `text`, or None."""
    count = text.count(m["old"])
    want = m.get("occurrence")
    if want is None:
        return text.find(m["old"]) if count == 1 else None
    if count < want:
        return None
    at = -1
    for _ in range(want):
        at = text.find(m["old"], at + 1)
    return at


def copy_tree(src, dst):
    """Makes dst a copy of the checkout src (without build*/, .git, out/).
    Its build directory is kept between runs so that the next run builds
    incrementally. Files whose content is unchanged keep their time stamps;
    changed files get the current time, never the checkout's older one: a
    previous run restored each mutated file after building it, so an older
    time stamp could hide that the last object built from it was a mutant."""
    def skipped(rel):
        top = rel.parts[0]
        return top.startswith("build") or top in (".git", "out") or "__pycache__" in rel.parts

    dst.mkdir(parents=True, exist_ok=True)
    wanted = set()
    for path in src.rglob("*"):
        rel = path.relative_to(src)
        if skipped(rel):
            continue
        wanted.add(rel)
        target = dst / rel
        if path.is_symlink():
            if target.is_symlink() or target.exists():
                target.unlink()
            target.symlink_to(os.readlink(path))
        elif path.is_dir():
            target.mkdir(exist_ok=True)
        elif not target.is_file() or target.read_bytes() != path.read_bytes():
            shutil.copyfile(path, target)
            shutil.copymode(path, target)
            os.utime(target)
    for path in sorted(dst.rglob("*"), reverse=True):
        rel = path.relative_to(dst)
        if rel.parts[0] == "build" or rel in wanted:
            continue
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink()


def run(cmd, cwd, timeout, logfile):
    """Runs a command in its own process group; returns its exit code, or
    'timeout'."""
    with open(logfile, "ab") as out:
        out.write(f"\n$ {' '.join(cmd)}\n".encode())
        out.flush()
        p = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                             start_new_session=True)
        try:
            return p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            return "timeout"


def default_workdir():
    return Path(os.environ.get("TMPDIR", "/tmp")) / f"corridor-mutation-{REPO.name}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workdir", default=str(default_workdir()),
                    help="copy, log and results (outside the checkout)")
    ap.add_argument("--only", nargs="*", help="mutant ids to run (default: all)")
    ap.add_argument("--table", help="write the Markdown table to this file")
    ap.add_argument("--json", help="write the results as JSON to this file")
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--test-timeout", type=float, default=900.0)
    ap.add_argument("--isolation", choices=["bind", "copy"], default="bind")
    ap.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()

    mutants = MUTANTS
    if args.only:
        known = {m["id"] for m in MUTANTS}
        bad = [i for i in args.only if i not in known]
        if bad:
            print(f"run.py: unknown mutant id(s): {', '.join(bad)}", file=sys.stderr)
            return 2
        mutants = [m for m in MUTANTS if m["id"] in args.only]

    workdir = Path(args.workdir).resolve()
    if workdir == REPO or REPO in workdir.parents:
        print("run.py: --workdir must lie outside the checkout", file=sys.stderr)
        return 2
    for name in ("table", "json"):
        if getattr(args, name):
            setattr(args, name, str(Path(getattr(args, name)).resolve()))

    if not args.inner:
        workdir.mkdir(parents=True, exist_ok=True)
        copy_tree(REPO, workdir / "src")
        if args.isolation == "bind":
            # Results are written to the workdir inside the namespace (the
            # checkout's path shows the copy there) and copied out after.
            inner = [sys.executable, str(REPO / "scripts" / "mutation" / "run.py"), "--inner",
                     "--workdir", str(workdir), "--jobs", args.jobs,
                     "--test-timeout", str(args.test_timeout),
                     "--json", str(workdir / "results.json"),
                     "--table", str(workdir / "results.md")]
            if args.only:
                inner += ["--only", *args.only]
            script = (f"mount --bind {shlex.quote(str(workdir / 'src'))} {shlex.quote(str(REPO))}"
                      f" && exec {' '.join(shlex.quote(a) for a in inner)}")
            code = subprocess.call(["unshare", "--mount", "--propagation", "private",
                                    "sh", "-c", script])
            for name, produced in (("table", "results.md"), ("json", "results.json")):
                if getattr(args, name) and (workdir / produced).exists():
                    shutil.copyfile(workdir / produced, getattr(args, name))
            return code
        src = workdir / "src"
        shared = workdir / "shared"
        if not shared.exists():
            shared.symlink_to((REPO / ".." / "shared").resolve())
    else:
        src = REPO  # the copy, mounted over the checkout's path
    build = src / "build"
    logfile = workdir / "mutation.log"

    # Every mutant must apply to this tree exactly.
    not_applying = []
    for m in mutants:
        if locate((src / m["file"]).read_text(), m) is None:
            not_applying.append(m["id"])
    if not_applying:
        print("run.py: these mutants do not apply to the tree (update mutants.py): "
              + ", ".join(not_applying), file=sys.stderr)
        return 2

    env_cmake = ["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja",
                 "-DCMAKE_BUILD_TYPE=Release", "-DCORRIDOR_WITH_MPI=ON"]
    if shutil.which("ccache"):
        env_cmake.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    log(f"configuring {build}")
    if run(env_cmake, src, None, logfile) != 0:
        print(f"run.py: configure failed, see {logfile}", file=sys.stderr)
        return 2

    def build_targets(targets):
        return run(["cmake", "--build", str(build), "-j", args.jobs, "--target", *targets],
                   src, None, logfile)

    def run_tests(m):
        binary = build / "tests" / m["test"]
        return run([str(binary), f"--gtest_filter={m['filter']}"], build,
                   args.test_timeout, logfile)

    log("building the unmutated tree")
    if build_targets(sorted({m["test"] for m in mutants}) + ["corridor"]) != 0:
        print(f"run.py: the unmutated tree does not build, see {logfile}", file=sys.stderr)
        return 2
    baseline = {}
    for m in mutants:
        key = (m["test"], m["filter"])
        if key in baseline:
            continue
        listed = subprocess.run([str(build / "tests" / m["test"]), "--gtest_list_tests",
                                 f"--gtest_filter={m['filter']}"], cwd=build,
                                capture_output=True, text=True)
        count = sum(1 for line in listed.stdout.splitlines() if line.startswith("  "))
        start = time.time()
        code = run_tests(m) if count > 0 else "no test matches the filter"
        baseline[key] = (code, time.time() - start)
        log(f"baseline {m['test']} --gtest_filter={m['filter']}: exit {code} "
            f"in {baseline[key][1]:.0f} s")

    results = []
    for i, m in enumerate(mutants, 1):
        path = src / m["file"]
        original = path.read_text()
        at = locate(original, m)
        mutated = original[:at] + m["new"] + original[at + len(m["old"]):]
        start = time.time()
        outcome = None
        detail = ""
        if baseline[(m["test"], m["filter"])][0] != 0:
            outcome = "invalid"
            detail = f"the test selection fails unmutated ({baseline[(m['test'], m['filter'])][0]})"
        else:
            try:
                path.write_text(mutated)
                targets = [m["test"]] + (["corridor"] if m.get("binary") else [])
                if build_targets(targets) != 0:
                    outcome = "stillborn"
                    detail = "does not compile"
                else:
                    code = run_tests(m)
                    outcome = "survived" if code == 0 else "killed"
                    detail = f"test exit {code}"
            finally:
                path.write_text(original)
        seconds = time.time() - start
        results.append(dict(m, outcome=outcome, detail=detail, seconds=round(seconds)))
        log(f"{i}/{len(mutants)} {m['id']}: {outcome} ({detail}, {seconds:.0f} s)")
        write_outputs(results, args, final=False)

    return write_outputs(results, args, final=True)


def write_outputs(results, args, final):
    """Writes the table (and JSON) of the mutants run so far; returns the
    exit code the run would end with."""
    valid = [r for r in results if r["outcome"] in ("killed", "survived")]
    killed = [r for r in valid if r["outcome"] == "killed"]
    lines = ["| # | mutant | area | rule | file | tests | outcome |",
             "|---|---|---|---|---|---|---|"]
    for i, r in enumerate(results, 1):
        lines.append(f"| {i} | `{r['id']}` | {r['area']} | {r['rule']} | `{r['file']}` | "
                     f"`{r['test']} --gtest_filter={r['filter']}` | {r['outcome']} |")
    score = f"{len(killed)} of {len(valid)} valid mutants killed"
    if valid:
        score += f" ({100.0 * len(killed) / len(valid):.0f} %)"
    lines.append("")
    lines.append(score + ".")
    table = "\n".join(lines) + "\n"
    if final:
        print(table)
    if args.table:
        Path(args.table).write_text(table)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n")
    return 0 if len(killed) == len(valid) else 1


if __name__ == "__main__":
    sys.exit(main())
