"""Discrete plans u~: digits of a number read as actions (Section 3 of the paper)."""

from uniplan.plans.action_map import ActionMap
from uniplan.plans.rich import RichPlan

__all__ = ["ActionMap", "RichPlan"]
