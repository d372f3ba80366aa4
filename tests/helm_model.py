"""A model factory for the graph tests with a helm steering: the config's vessel and a fixed
plan (a timed heading leg, then a goto leg), so the helm's steering and its leg switch cross
the node graph. Node processes import it by module name (tests/ is on their path)."""
from __future__ import annotations

from typing import Sequence

from wavefoil_twin.core.helm import PlanLeg
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_steppers

HEADING_STEPS = 300
PLAN = (PlanLeg(kind='timed', max_steps=HEADING_STEPS, heading_rad=0.6),
        PlanLeg(kind='goto', waypoints_m=((30.0, -10.0),), max_steps=100_000))


def steppers(config_file: str, overrides: Sequence[str] = ()) -> list:
    """The config's steppers with a helm following PLAN."""
    return build_steppers(load_config(config_file, list(overrides)), plan=PLAN)
