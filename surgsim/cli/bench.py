"""``surgsim bench``: run benchmarks and report their figures."""

from __future__ import annotations

import argparse
import json
import platform
import sys
from pathlib import Path

from surgsim.errors import SurgsimError
from surgsim.provenance import software_versions

COMMAND = "bench"
HELP = "run benchmarks (speed, memory) and print their figures"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from surgsim import bench

    names = ", ".join(["all", *bench.available()])
    parser.add_argument("names", nargs="*", default=["all"], help=f"benchmarks to run: {names}")
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.add_argument("--quick", action="store_true", help="smaller workloads, for smoke tests")
    parser.add_argument("--out", type=Path, default=None, help="also write the JSON to this file")
    parser.add_argument("--force", action="store_true", help="overwrite --out if it exists")


def run(args: argparse.Namespace) -> int:
    from surgsim import bench

    names = list(bench.available()) if "all" in args.names else args.names
    modules = [bench.load(n) for n in names]
    if args.out is not None and args.out.exists() and not args.force:
        raise SurgsimError(f"--out: {args.out} exists; pass --force to overwrite it")
    report: dict[str, object] = {
        "machine": {"python": platform.python_version(), "processor": platform.machine()},
        "versions": software_versions(),
        "baseline_matmul_s": bench.baseline_matmul_s(),
    }
    for module in modules:
        print(f"bench {module.NAME}: running ...", file=sys.stderr)
        report[module.NAME] = module.run(quick=args.quick)
    text = json.dumps(report, indent=2, sort_keys=False)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    if args.json:
        print(text)
    else:
        for name in names:
            print(f"== {name}")
            for key, value in report[name].items():  # type: ignore[union-attr]
                print(f"  {key}: {value}")
    return 0
