"""The command line's one entry point: parse, run the command, and turn every failure into its
one line and exit status (never a traceback)."""
from __future__ import annotations

import errno
import os
import signal
import sys
import warnings

from ..case import ParameterError
from .commands import COMMANDS
from .output import one_line_warning
from .parser import NAMED, build_parser


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:        # --help, or a bad argument (already said, in one line): its status
        return done.code
    try:
        with warnings.catch_warnings():
            warnings.showwarning = one_line_warning
            return COMMANDS[args.command](args)
    except ParameterError as exc:
        name = str(exc).split()[0]
        where = f"argument {NAMED[name]}: " if name in NAMED else ""
        print(f"boomdeploy: error: {where}{exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_DFL)    # a second Ctrl-C ends the process at once
        cache = args.cache if args.command == "sweep" else \
            os.path.join(args.out, "cache") if args.command == "reproduce" else None
        kept = f": finished points are in the cache {cache}" if cache else \
            ": no report was written" if args.command == "certify" else ""
        print(f"boomdeploy: interrupted{kept}", file=sys.stderr)
        return 130
    except BrokenPipeError:   # the reader left (| head): no more output, no traceback at exit's flush
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    except Exception as exc:  # the CLI's promise: a message, never a traceback
        what = f"{type(exc).__name__}: " if not isinstance(exc, OSError) else \
            "writing the output: " if exc.errno == errno.ENOSPC and not exc.filename else ""   # stdout, a full disk
        print(f"boomdeploy: error: {what}{exc}", file=sys.stderr)
        return 1
