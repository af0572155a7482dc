"""Figures (matplotlib). The only subpackage that imports matplotlib.

Modules: ``grid`` (discrete runs and trials), ``planar`` (continuous runs),
``theory`` (learning, synchronization, certificates, digit statistics) and
``study`` (reports). Every function returns a ``matplotlib.figure.Figure`` and
optionally saves it; nothing here is imported by the core.
"""
