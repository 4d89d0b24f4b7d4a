"""`python -m bioavoid` runs the CLI."""

from bioavoid.cli import main

raise SystemExit(main())
