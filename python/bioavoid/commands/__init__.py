"""Subcommands of the ``bioavoid`` CLI, one module per command group."""
