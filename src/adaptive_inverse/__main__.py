"""``python -m adaptive_inverse``: see :mod:`adaptive_inverse.pipeline.cli`."""

from .pipeline.cli import main

raise SystemExit(main())
