#!/usr/bin/env python3
"""The fault campaign's mutation check; scripts/mutation-check.sh prepares the scratch tree and calls this.

For each mutation: remove one recovery from the scratch tree's source, build its daemon, put the
source back, then fly the fault with the mutated daemon and with the real one.
"""
import argparse
import json
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path


def load_mutations(source: Path, only: list[str]) -> list[dict]:
    table = tomllib.loads((source / "tests/bench/faults/mutations.toml").read_text())
    mutations = table.get("mutation", [])
    for m in mutations:
        for key in ("fault", "file", "find", "replace", "removes"):
            if key not in m:
                sys.exit(f"mutations.toml: an entry has no {key!r}: {m}")
    if only:
        unknown = set(only) - {m["fault"] for m in mutations}
        if unknown:
            sys.exit(f"mutation-check: no mutation for {', '.join(sorted(unknown))}")
        mutations = [m for m in mutations if m["fault"] in only]
    return mutations


def build_mutated(m: dict, tree: Path, tree_build: Path, daemon_out: Path) -> None:
    path = tree / m["file"]
    original = path.read_text()
    count = original.count(m["find"])
    if count != 1:
        sys.exit(f"mutation-check: {m['fault']}: the text to remove occurs {count} times in {m['file']}, not once")
    path.write_text(original.replace(m["find"], m["replace"]))
    try:
        log = daemon_out.parent / "build.log"
        with open(log, "w") as f:
            r = subprocess.run(["ninja", "-C", str(tree_build), "pointingd"], stdout=f, stderr=subprocess.STDOUT)
        if r.returncode != 0:
            sys.exit(f"mutation-check: {m['fault']}: the mutated daemon does not build (see {log})")
        shutil.copy2(tree_build / "bin/pointingd", daemon_out)
    finally:
        path.write_text(original)


def fly(campaign: str, daemon: Path, fault: str, out: Path) -> bool | None:
    """The fault's "pass" from the campaign's last line, or None when the campaign gave none."""
    out.mkdir(parents=True, exist_ok=True)
    r = subprocess.run([campaign, "--only", fault, "--daemon", str(daemon), "--out", str(out)],
                       capture_output=True, text=True)
    (out / "campaign.txt").write_text(r.stdout + r.stderr)
    lines = [l for l in r.stdout.splitlines() if l.startswith("[")]
    if not lines:
        return None
    entries = [e for e in json.loads(lines[-1]) if e.get("scenario") == fault]
    return bool(entries[0]["pass"]) if entries else None


def main() -> int:
    ap = argparse.ArgumentParser()
    for a in ("--source", "--tree", "--tree-build", "--campaign", "--daemon", "--out"):
        ap.add_argument(a, required=True)
    ap.add_argument("--only", default="")
    args = ap.parse_args()
    source, tree, out = Path(args.source), Path(args.tree), Path(args.out)
    only = [f for f in args.only.split(",") if f]
    results = []
    for m in load_mutations(source, only):
        fault_dir = out / m["fault"]
        fault_dir.mkdir(parents=True, exist_ok=True)
        mutated = fault_dir / "pointingd"
        build_mutated(m, tree, Path(args.tree_build), mutated)
        real_pass = fly(args.campaign, Path(args.daemon), m["fault"], fault_dir / "real")
        mutated_pass = fly(args.campaign, mutated, m["fault"], fault_dir / "mutated")
        caught = real_pass is True and mutated_pass is False
        results.append({"fault": m["fault"], "removes": m["removes"], "real_pass": real_pass,
                        "mutated_pass": mutated_pass, "caught": caught})
        print(f"{m['fault']:24} real {str(real_pass):5}  mutated {str(mutated_pass):5}  "
              f"{'caught' if caught else 'NOT CAUGHT'}: {m['removes']}", flush=True)
    print(json.dumps(results))
    return 0 if results and all(r["caught"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
