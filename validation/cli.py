"""The ``hpbuffer`` console command: thin subcommands over lumped, flow2d and validation.

The parser is built from ``validation.commands`` alone (argument definitions, no solver, no
plotting, no data frames), so ``hpbuffer --help`` and a command's ``--help`` answer at once; the
command named on the command line is then run by its handler, ``validation.handlers.<name>``,
imported by that name (:data:`HANDLERS`) only when it runs.
"""
from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import signal
import sys
from contextlib import contextmanager

from flow2d.errors import Flow2DError
from lumped.errors import LumpedError

from validation import commands
from validation.io.outputs import OutputError

REPORTED_ERRORS = (LumpedError, Flow2DError, OutputError)
HANDLERS = "validation.handlers"  # the package of the handlers, one module per command name


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level parser with every subcommand found in ``validation.commands``."""
    parser = argparse.ArgumentParser(
        prog="hpbuffer",
        description="Hydro-pneumatic landing buffer: lumped model, laminar flow solver, validation.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        module.register(subparsers)
    return parser


class _PipeTolerantStdout:
    """Standard output that survives its reader closing the pipe (``| head``): the run goes on
    and writes its files; what it still prints goes to the null device."""

    def __init__(self, stream):
        self._stream = stream

    def _drop(self) -> None:
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, self._stream.fileno())
        except (AttributeError, OSError, ValueError):  # not a real file (a test's capture)
            self._stream = open(os.devnull, "w", encoding="utf-8")
        finally:
            os.close(devnull)

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except BrokenPipeError:
            self._drop()
            return len(text)

    def flush(self) -> None:
        try:
            self._stream.flush()
        except BrokenPipeError:
            self._drop()

    def __getattr__(self, name):
        return getattr(self._stream, name)


def main(argv: list[str] | None = None) -> int:
    """Run ``hpbuffer``; returns the process exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    saved, sys.stdout = sys.stdout, _PipeTolerantStdout(sys.stdout)
    try:
        with termination_as_exit():
            return _run(args)
    finally:
        try:
            sys.stdout.flush()
        finally:
            sys.stdout = saved


@contextmanager
def termination_as_exit():
    """Within the block, SIGTERM (``kill``, a job scheduler's or CI's timeout) raises
    ``SystemExit(128 + SIGTERM)`` in this process, as Ctrl-C raises KeyboardInterrupt, so that
    a staged output folder is removed and the earlier result stays (Python's default would
    end the process without unwinding). A forked worker (``sweep --jobs``) still dies as by
    default, and the previous handler is restored after the block. Python runs the handler
    between bytecodes: a signal that arrives during a long call into C (a sparse LU) takes
    effect when that call returns."""
    main_pid = os.getpid()

    def handler(signum, frame):
        if os.getpid() != main_pid:
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            return
        raise SystemExit(128 + signum)

    try:
        previous, installed = signal.signal(signal.SIGTERM, handler), True
    except ValueError:  # not the main thread: signals cannot be handled here
        previous, installed = None, False
    try:
        yield
    finally:
        if installed:  # None: a handler set outside Python, restored as the default
            signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)


def handler(command: str):
    """The ``run(args)`` of the command named ``command`` (its module imported now; a dash in
    the name is an underscore in the module's: ``optimize-taper``)."""
    return importlib.import_module(f"{HANDLERS}.{command.replace('-', '_')}").run


def _run(args) -> int:
    try:
        return int(handler(args.command)(args) or 0)
    except REPORTED_ERRORS as error:
        print(f"hpbuffer {args.command}: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:  # a path that cannot be read or written: name it, no traceback
        where = error.filename if error.filename is not None else "output"
        print(f"hpbuffer {args.command}: error: {where}: {error.strerror or error}",
              file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
