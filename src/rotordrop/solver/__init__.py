"""The generic compiled integrator and the contract a model fulfils to use it.

:mod:`.contract` (what a model provides), :mod:`.integrator` (Dormand–Prince 5(4) with dense
output, event location, peak-hold channels and the contact log), :mod:`.run` (a plain
in-memory driver), :mod:`.layout` (the solver's own tables). Nothing here knows a model.
"""
