"""The ``shock`` console command: one entry point, one subcommand family per package.

Each package contributes its subcommands through a ``register(subparsers)`` function in
its own ``cli`` module, so the dispatcher knows no physics and a package can grow its
commands without touching the others.
"""
from __future__ import annotations

import argparse
import importlib
import sys

# (module, what it adds). A module that is missing is an installation error, not a
# silently smaller command set, so import failures propagate.
_COMMAND_MODULES = ("theory.cli", "sim.cli", "fitting.cli", "sim.paper")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="shock",
        description="Shock propagation in granular gases: BCK theory, event-driven "
        "simulation, and fits of BCK against power laws.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    demo = sub.add_parser("demo", help="the main job on a small embedded default")
    demo.add_argument("-o", "--out", default="results/demo", help="output folder")
    demo.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    demo.set_defaults(func=_demo)
    for name in _COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:  # that package has no CLI yet
                continue
            raise
        module.register(sub)
    return parser


def _demo(args: argparse.Namespace) -> int:
    """The README's first command. Runs the quick paper figures and the fits when the
    packages that provide them are installed; otherwise the theory table."""
    try:
        from sim.paper import main_job
    except ModuleNotFoundError:
        from theory.cli import demo_table

        return demo_table()
    return main_job(out=args.out, quiet=args.quiet)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    result = args.func(args)
    return int(result or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
