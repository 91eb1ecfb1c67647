"""The law checker's verdicts under strong bisimilarity (generated; do not edit).

Regenerate with ``rs laws --update``; ``tests/algebra`` checks that a fresh run of the
checker agrees.  The rewriter uses a law only if it is ``"equal"`` here.
"""

from __future__ import annotations

STRONG: dict[str, str] = {}
