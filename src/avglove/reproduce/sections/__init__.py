"""The sections of the report, one module each, in the thesis's order
(:data:`~avglove.reproduce.scheduler.SECTION_MODULES`).

Each module has ``section(context) -> Section``; it computes its data, draws its figures, writes its text
from that data, and decides the thesis's statements about its figures (its claims, whose quotations are
shipped data: :func:`~avglove.reproduce.claims.quote`). What else a module may declare for the scheduler
is listed in :mod:`avglove.reproduce.scheduler`.
"""
