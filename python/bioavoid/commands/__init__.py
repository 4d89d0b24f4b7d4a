"""Subcommands of the ``bioavoid`` CLI, one module per command group."""


class CliError(Exception):
    """An error worth one line on stderr and a non-zero exit, without a traceback."""
