"""The command line's exit codes, in a module that loads nothing else."""

__all__ = ["EXIT_USAGE", "EXIT_INTERNAL", "EXIT_INTERRUPTED"]

EXIT_USAGE = 2
"""The exit code of a usage error (a bad option, value or input file): one line naming it."""
EXIT_INTERNAL = 1
"""The exit code of an internal error (a bug): one line, no traceback."""
EXIT_INTERRUPTED = 130
"""The exit code after Ctrl-C (as a shell reports SIGINT)."""
