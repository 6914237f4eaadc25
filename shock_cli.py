"""The ``shock`` console command: one entry point, one subcommand family per package.

Each package contributes its subcommands through a ``register(subparsers)`` function in
its own ``cli`` module, so the dispatcher knows no physics and a package can grow its
commands without touching the others. Errors a user can cause (``ShockError``: bad input,
an output that cannot be written or must not be replaced) end as one line on stderr and
exit status 2; Ctrl-C, SIGTERM and SIGHUP keep what was done and exit with 128 + the
signal's number (130, 143, 129; :mod:`shockbase.signals`), a second signal at once.
"""
from __future__ import annotations

import argparse
import importlib
import sys

# A module that is missing is an installation error, not a silently smaller command set,
# so import failures propagate.
_COMMAND_MODULES = ("theory.cli", "sim.cli", "fitting.cli", "paper.cli")


class OneLineParser(argparse.ArgumentParser):
    """argparse with its usage errors (unknown option, missing or malformed value) as
    one line on stderr, exit status 2, like every other error of the command."""

    def error(self, message):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    from shockbase import VERSION

    parser = OneLineParser(
        prog="shock",
        description="Shock propagation in granular gases: BCK theory, event-driven "
        "simulation, and fits of BCK against power laws.")
    parser.add_argument("--version", action="version", version=f"granular-shock {VERSION}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in _COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    from shockbase.errors import ShockError

    from shockbase import signals

    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "quiet", False):
        _announce_compilation()
    with signals.stop_on_signals():
        try:
            result = args.func(args)
        except KeyboardInterrupt as exc:
            signum = getattr(exc, "signum", signals.received())
            how = f" by {signals.signal.Signals(signum).name}" if signum else ""
            print(f"shock {args.command}: interrupted{how}", file=sys.stderr)
            return signals.exit_status(signum or signals.signal.SIGINT)
        except (ShockError, OSError) as exc:
            print(f"shock {args.command}: {_one_line(exc)}", file=sys.stderr)
            return 2
    return int(result or 0)


def _announce_compilation() -> None:
    """Print the kernels' first-compilation notices (one line each) on stderr, on a
    terminal or not: a minute without output needs its reason in a log too."""
    from sim.core.build import announce_on_stderr

    announce_on_stderr()


def _one_line(exc) -> str:
    text = str(exc) or type(exc).__name__
    if isinstance(exc, OSError) and exc.filename and exc.strerror:
        text = f"{exc.filename}: {exc.strerror}"
    return " ".join(text.split())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
