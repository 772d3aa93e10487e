"""The `fxlab` command line: the entry point, and nothing else imports it.

Every user mistake (unknown effect, broken shader, bad preset, bad graph) ends in a clear
message on stderr and a non-zero exit, never a traceback. Exit codes: 0 ok, 1 a check or
render failed, 2 bad usage or input. The commands live in fxlab.commands, one module per
command group.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from fxlab.app.usage import CliError, user_errors

# One module per command group, in the order `fxlab --help` lists them; each has register(subparsers).
COMMAND_MODULES = (
    "fxlab.commands.effects",
    "fxlab.commands.project",
    "fxlab.commands.check",
    "fxlab.commands.bench",
    "fxlab.commands.workbench",
    "fxlab.commands.snapshot",
    "fxlab.commands.export",
    "fxlab.commands.lift",
    "fxlab.commands.distmap",
    "fxlab.commands.sweep",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="fxlab", description="Live shader workbench: effects, presets, renders."
    )
    project_help = "the project folder (or fxlab.toml / pyproject.toml) to use instead of searching upward"
    parser.add_argument("--project", metavar="DIR", help=project_help)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    for command in sub.choices.values():  # `fxlab render x --project DIR` works as well as before the command
        command.add_argument("--project", metavar="DIR", default=argparse.SUPPRESS, help=project_help)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        if args.project:
            from pathlib import Path

            from fxlab.project import open_project, use_project

            use_project(open_project(Path(args.project)))
        return int(args.func(args))
    except user_errors() as exc:
        print(f"fxlab {args.command}: {exc}", file=sys.stderr)
        return exc.code if isinstance(exc, CliError) else 2
    except KeyboardInterrupt:
        return 130
    except RuntimeError as exc:  # Python 3.11's Path.resolve() reports a symlink loop as RuntimeError
        if not str(exc).startswith("Symlink loop"):
            raise
        print(f"fxlab {args.command}: {exc}: a symbolic link that leads back to itself", file=sys.stderr)
        return 2
    except BrokenPipeError:  # `fxlab list | head`: the reader left; stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
