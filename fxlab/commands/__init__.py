"""The `fxlab` commands, one module per command group; each has `register(subparsers)`.

fxlab.cli lists these modules in COMMAND_MODULES: a new command group is a new module here and
one line there. Commands import fxlab.app (and below), never fxlab.cli.
"""
