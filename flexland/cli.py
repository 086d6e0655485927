"""The ``flexland`` command: a thin wrapper over the public API.

Each sub-command lives in ``flexland/commands/<name>.py`` and provides
``add_parser(subparsers)`` and ``main(args) -> int``. Bad input raises
``flexland.errors.UserInputError``; it is printed as one line and the exit code is 2.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from flexland.errors import SimulationDiverged, UserInputError

COMMANDS = ("run", "compare", "modes", "diagnose", "synth", "sweep")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, no usage dump
        sys.stderr.write(f"flexland: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="flexland", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"flexland.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"flexland.commands.{name}":
                continue  # command not built yet (see README feature table)
            raise
        p = module.add_parser(sub)
        p.set_defaults(_main=module.main)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._main(args) or 0)
    except UserInputError as exc:
        sys.stderr.write(f"flexland: error: {exc}\n")
        return 2
    except SimulationDiverged as exc:
        sys.stderr.write(f"flexland: simulation diverged: {exc}\n")
        return 3
    except KeyboardInterrupt:
        sys.stderr.write("flexland: interrupted\n")
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
