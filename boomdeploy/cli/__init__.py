"""The ``boomdeploy`` command: run, compare, sweep, simulate, certify, reproduce.

Exit status: 0 done (``run``: locked; ``certify``: passed), 2 bad input (a one-line message naming
the parameter), 3 ``run`` ended without lock-up, 4 ``run`` failed, 5 ``certify``: the engine did not
pass, 6 ``certify --cases``: the cases given pass but are not the whole table (partial, no
certificate), 1 any other error (one line, no traceback), 130 interrupted (Ctrl-C), 141 stdout
closed early (e.g. piped into ``head``).

The command line is a thin roof over the public API: ``parser`` reads the words, ``inputs`` checks
them into Cases and engines, ``commands`` calls the API, ``output`` prints, ``entry`` turns every
failure into its one line and exit status.
"""
from .commands import EXIT, NOT_CERTIFIED, PARTIAL
from .entry import main
from .output import format_table
from .parser import ENGINE_WORDS, FLAGS, NAMED, POST_LOCK  # noqa: F401  deprecated alias, issue 23

__all__ = ["main", "format_table", "EXIT", "NOT_CERTIFIED", "PARTIAL"]
