"""subtakeoff: fuel and time from brake release to 1500 ft (thesis ch. 3.3.4, Tables A.12, A.13).

The tables are by weight/δ; the airport is at sea level in ISA (δ = 1), so W/δ equals the weight
in lb.  The backward form (A.13) starts from the weight at 1500 ft.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TakeoffResult:
    fuel_lb: float     # fuel from brake release to 1500 ft
    time_min: float    # time from brake release to 1500 ft
    weight_lb: float   # the weight at the other end (1500 ft forwards, brake release backwards)


def takeoff(aircraft, brw_lb: float, airport_delta: float = 1.0) -> TakeoffResult:
    """Forward: from the brake release weight (lb) to 1500 ft, Table A.12 by W/δ (lb)."""
    x = brw_lb / airport_delta
    fuel = aircraft.takeoff(x, "fuel_lb")
    return TakeoffResult(fuel, aircraft.takeoff(x, "time_min"), brw_lb - fuel)


def takeoff_backward(aircraft, w1500_lb: float, airport_delta: float = 1.0) -> TakeoffResult:
    """Backward: from the weight at 1500 ft (lb) back to brake release, Table A.13 by W/δ (lb)."""
    x = w1500_lb / airport_delta
    fuel = aircraft.takeoff_back(x, "fuel_lb")
    return TakeoffResult(fuel, aircraft.takeoff_back(x, "time_min"), w1500_lb + fuel)
