"""Do the float tests pass on every x86-64 CPU? ``python -m hexlib.bench kernels``.

Runs the tests that compare floats computed through BLAS, LAPACK or numpy's SIMD loops — the optimisers'
and GP's (``tests/bo``), the primitive model's, the planner's and the claims' statistics — once per kernel
variant of :data:`hexlib.bench.determinism.VARIANTS` (another OpenBLAS kernel, numpy's AVX-512 or AVX2
loops off), each in its own pytest process, and prints how many pass under each and which fail. Forcing
the kernels another CPU would pick stands in for that CPU: a test that passes under the default and fails
under a variant leans on the last digits of one machine.

It is a benchmark, not a CI step (tests and CI must not set ``OPENBLAS_CORETYPE``). It needs a clone (the
tests are not installed with the package) and takes a few minutes per variant.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

from tqdm.auto import tqdm

from hexlib.bench.determinism import VARIANTS, variant_environment

#: The tests whose floats go through BLAS, LAPACK or numpy's SIMD loops (paths relative to the clone).
FLOAT_TESTS = ("tests/bo", "tests/test_primitives.py", "tests/test_planning.py", "tests/experiments/test_claims.py")
ROOT = Path(__file__).resolve().parents[2]


def run_variant(name: str, env: dict, tests=FLOAT_TESTS, timeout_s: float = 3600.0) -> dict:
    """One pytest process under a variant: its counts, failing test ids and wall time."""
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rf", *tests],
                          cwd=ROOT, env={**variant_environment(env), "HEXLIB_BUDGET": "smoke"}, capture_output=True,
                          text=True, timeout=timeout_s)
    out = proc.stdout + proc.stderr
    counts = {k: int(n) for n, k in re.findall(r"(\d+) (passed|failed|error|errors)\b", out)}
    failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", out, flags=re.M)
    return {"variant": name, "passed": counts.get("passed", 0),
            "failed": counts.get("failed", 0) + counts.get("error", 0) + counts.get("errors", 0),
            "failures": failed, "seconds": time.perf_counter() - start, "status": proc.returncode}


def report(rows: list[dict]) -> str:
    """The table: per variant, passed and failed counts and the failing tests."""
    lines = [f"tests: {' '.join(FLOAT_TESTS)} (smoke budget), one pytest process per kernel variant",
             f"{'variant':42s} {'passed':>6s} {'failed':>6s} {'wall s':>7s}  failing"]
    for r in rows:
        lines.append(f"{r['variant']:42s} {r['passed']:6d} {r['failed']:6d} {r['seconds']:7.0f}  "
                     + (", ".join(r["failures"]) or "-"))
    bad = [r["variant"] for r in rows if r["failed"]]
    lines.append(f"every test passes under all {len(rows)} variants" if not bad
                 else f"failures under: {', '.join(bad)}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """``python -m hexlib.bench kernels [--variants NAME,...]``; returns 1 if any variant fails a test."""
    parser = argparse.ArgumentParser(prog="python -m hexlib.bench kernels", description=__doc__.splitlines()[0])
    parser.add_argument("--variants", default=None,
                        help=f"comma-separated variant names (default all): {', '.join(VARIANTS)}")
    args = parser.parse_args(argv)
    names = list(VARIANTS) if args.variants is None else [v.strip() for v in args.variants.split(",")]
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        parser.exit(2, f"{parser.prog}: error: --variants must name variants of {', '.join(VARIANTS)}; "
                       f"got {', '.join(map(repr, unknown))}\n")
    rows = [run_variant(n, VARIANTS[n]) for n in tqdm(names, desc="kernel variants", unit="variant")]
    print(report(rows))
    return int(any(r["failed"] for r in rows))


if __name__ == "__main__":
    sys.exit(main())
