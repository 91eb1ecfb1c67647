"""The browser view of runs, counterexamples and LTSs (``rs view``; ``docs/view.md``).

One self-contained HTML page per trace: :func:`trace_page` (and :func:`write_page`);
:func:`state_at` is the written rule of what the page shows at a selected event;
:func:`plan_tree` ties the plan's term to the places of a trace; :func:`lts_data` is
the LTS page's data; :class:`LiveServer` serves a run live on 127.0.0.1.
"""

from __future__ import annotations

from .lts import lts_data as lts_data
from .page import page_html as page_html
from .page import trace_data as trace_data
from .page import trace_page as trace_page
from .page import write_page as write_page
from .serve import LiveServer as LiveServer
from .serve import PageServer as PageServer
from .state import state_at as state_at
from .tree import plan_tree as plan_tree

__all__ = ["LiveServer", "PageServer", "lts_data", "page_html", "plan_tree", "state_at",
           "trace_data", "trace_page", "write_page"]
