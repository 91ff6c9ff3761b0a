"""Command line: ``python -m hexlib {evaluate,model-info,video,reproduce}``.

    python -m hexlib evaluate --gait tripod --params 30 1.5708 1 1 --json
    python -m hexlib evaluate --gait tripod --incline 10 --duration 2 --profile robot
    python -m hexlib model-info --json
    python -m hexlib video --gait ripple -o ripple.mp4
    python -m hexlib reproduce --budget smoke --only 00,01
    python -m hexlib reproduce                        # both profiles and notebook 08
    python -m hexlib reproduce --profile authors      # the quick path: the authors' experiment alone
    python -m hexlib reproduce --fresh --only 04      # recompute 04 from scratch
    python -m hexlib reproduce --cluster tcp://scheduler:8786

``evaluate`` prints the θ it ran and the trial in mm/s, mm, degrees and µJ; ``--json`` gives the same in
SI units at full precision, with the parameters by name. Bad arguments print one line, ``hexlib
<command>: error: ...`` (``hexlib: error: ...`` when no command was named), and exit with status 2;
``hexlib --version`` prints the version.
"""
from __future__ import annotations

import argparse
import json
import re
import sys

from hexlib.gaits import ALL_GAITS
from hexlib.profiles import DEFAULT_PROFILE, PROFILES


#: What argparse takes for a negative number rather than an option: also -1e-3, -inf and -nan, so that
#: ``--params 30 -inf 1 1`` reaches the parameter check (argparse's own pattern knows only -1 and -.5).
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):  # one line, status 2 (argparse's default prints the usage too)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    from hexlib import __version__
    from hexlib.budget import BUDGETS

    top = _Parser(prog="hexlib", description="The micro-hexapod of Yang et al. 2017, in MuJoCo.")
    top.add_argument("--version", action="version", version=f"hexlib {__version__}")
    sub = top.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ev = sub.add_parser("evaluate", help="run one trial and print its metrics", **_defaults_epilog())
    _trial_args(ev)
    ev.add_argument("--json", action="store_true", help="print the metrics as JSON")

    info = sub.add_parser("model-info", help="print the facts of a profile's robot model")
    info.add_argument("--json", action="store_true", help="print as JSON")
    info.add_argument("--profile", default=DEFAULT_PROFILE, choices=tuple(PROFILES),
                      help=f"whose robot: the authors' scene robot or the physical micro robot (default {DEFAULT_PROFILE})")

    vid = sub.add_parser("video", help="render a trial to an mp4", **_defaults_epilog())
    _trial_args(vid, duration=2.0)
    vid.add_argument("-o", "--output", required=True, help="output .mp4 path (its folder must exist)")
    vid.add_argument("--fps", type=int, default=30, help="frames per second (default 30)")

    rep = sub.add_parser("reproduce", help="execute the notebooks headless into build/ (build/<budget>/ for a "
                                             "budget other than paper) and write the report there")
    rep.add_argument("--budget", default=None, choices=BUDGETS,
                     help="paper, decisive (twice the repetitions, for the claims paper leaves undecided) or smoke "
                          "(default: $HEXLIB_BUDGET, else paper)")
    rep.add_argument("--only", default=None, help="comma-separated notebook prefixes, e.g. 00,01")
    rep.add_argument("--cluster", default=None, metavar="ADDRESS",
                     help="Dask scheduler for the repetitions (default: $HEXLIB_DASK_SCHEDULER, else local cores)")
    rep.add_argument("--profile", default="all", choices=(*PROFILES, "all"),
                     help="simulator profile(s) to reproduce (default all: both, and notebook 08; "
                          f"--profile {DEFAULT_PROFILE} is the quick path)")
    rep.add_argument("--fresh", action="store_true",
                     help="delete the selected notebooks' results first and recompute everything")
    for name, command in sub.choices.items():
        command.set_defaults(prog_=command.prog)  # the prefix of errors raised inside the command
    return top


def _defaults_epilog() -> dict:
    from hexlib.readout import defaults_table

    return {"epilog": "default parameters (--params left out), per gait:\n" + defaults_table(),
            "formatter_class": argparse.RawDescriptionHelpFormatter}


def _trial_args(p: argparse.ArgumentParser, duration: float = 1.0) -> None:
    p.add_argument("--gait", required=True, choices=ALL_GAITS, help="gait name")
    p.add_argument("--params", type=float, nargs="+", default=None,
                   help="parameter vector: ω (rad/s) X (rad) R_l R_r; free gait: ω X and the six leg phases "
                        "g_FL g_ML g_BL g_BR g_MR g_FR (rad); default: the gait's own (below)")
    p.add_argument("--incline", type=float, default=None, metavar="DEG", help="incline (deg, 0–30)")
    p.add_argument("--duration", type=float, default=duration, metavar="S", help=f"walking time (s, default {duration:g})")
    p.add_argument("--profile", default=DEFAULT_PROFILE, choices=tuple(PROFILES),
                   help=f"simulator profile: the authors' experiment or the physical robot (default {DEFAULT_PROFILE})")


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _COMMANDS[args.command](args)
    except ValueError as err:  # hexlib's checks of what the command was given: argparse's style of error
        print(f"{args.prog_}: error: {_one_line(err)}", file=sys.stderr)
        return 2


def _one_line(err: Exception) -> str:
    return " ".join(str(err).split())


def _evaluate(args) -> int:
    from hexlib.readout import params_dict, theta_text, trial_lines
    from hexlib.sim import evaluate

    trial = evaluate(args.gait, args.params, scene="incline" if args.incline is not None else "flat",
                     duration=args.duration, incline_deg=args.incline, profile=args.profile)
    if args.json:
        print(json.dumps({"gait": args.gait, "params": params_dict(args.gait, args.params),
                          "duration_s": args.duration, "incline_deg": args.incline, **trial.metrics(),
                          "authors_energy_j": trial.authors_energy_j, "divergence": trial.divergence,
                          "profile": trial.profile, "scale": trial.scale}))
        return 0
    ground = "flat ground" if args.incline is None else f"a {args.incline:g}° incline"
    print(f"{args.gait}, {trial.profile} profile, {args.duration:g} s on {ground}")
    print(theta_text(args.gait, args.params))
    for label, value in trial_lines(trial):
        print(f"{label:>15s}  {value}")
    return 0


def _model_info(args) -> int:
    from hexlib.profiles import resolve_profile
    from hexlib.robot import model_info

    info = model_info(body=resolve_profile(args.profile).body)
    print(json.dumps(info) if args.json else "\n".join(f"{k:>14s}  {v:.6g}" if not isinstance(v, str) else f"{k:>14s}  {v}"
                                                        for k, v in info.items()))
    return 0


def _video(args) -> int:
    from hexlib.profiles import resolve_profile
    from hexlib.render import video

    path = video(args.output, args.gait, args.params, scene="incline" if args.incline is not None else "flat",
                 duration=args.duration, fps=args.fps, incline_deg=args.incline, profile=resolve_profile(args.profile))
    print(path)
    return 0


def _reproduce(args) -> int:
    from hexlib.reproduce import parse_only, reproduce

    return reproduce(budget=args.budget, only=parse_only(args.only), cluster=args.cluster, profile=args.profile,
                     fresh=args.fresh)


_COMMANDS = {"evaluate": _evaluate, "model-info": _model_info, "video": _video, "reproduce": _reproduce}
