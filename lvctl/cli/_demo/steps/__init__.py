"""The demo's steps, one module each."""

from lvctl.cli._demo.steps.design import design
from lvctl.cli._demo.steps.filter import bending_filter
from lvctl.cli._demo.steps.loads import loads
from lvctl.cli._demo.steps.pogo import pogo
from lvctl.cli._demo.steps.schedule import schedule
from lvctl.cli._demo.steps.stability import stability
from lvctl.cli._demo.steps.trajectory import trajectory
from lvctl.cli._demo.steps.vehicles import vehicles
from lvctl.cli._demo.steps.winds import winds

__all__ = ["vehicles", "trajectory", "design", "schedule", "bending_filter", "stability", "winds",
           "loads", "pogo"]
