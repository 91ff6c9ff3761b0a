import sys

USAGE = "usage: python -m hexlib.bench {sim,bo,cluster,kernels} [options]"


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in ("sim", "bo", "cluster", "kernels"):
        print(USAGE, file=sys.stderr)
        return 2
    if argv[0] == "sim":
        from hexlib.bench.sim import main as run
    elif argv[0] == "cluster":
        from hexlib.bench.cluster import main as run
    elif argv[0] == "kernels":
        from hexlib.bench.kernels import main as run
    else:
        from hexlib.bench.bo import main as run
    return run(argv[1:])


sys.exit(main(sys.argv[1:]))
