"""Cruise planning (macros.cruiseplan) in a wind and at ISA + ΔT (issues 15 and 17 together).

* a step-climb mission at a fixed range burns more fuel in a 50 kt headwind than in still air, and
  every level and step climb covers its air distance + W × its time over the ground (macros.wind);
* an LRC schedule flies at ISA + 15 K: each cruise step's Mach is the schedule's at its weight
  (ΔT does not move it, macros.cruiseplan._pt), its TAS that of ISA + 15 K, and the trip burns
  more fuel than at ISA (SAR ∝ θ^0.5 / θ_T^0.6363, eq. 2.4-6).
"""
from __future__ import annotations

import pytest

from engine import model, run
from macros import cruisespeeds
from macros.cruiseplan import LevelCruise
from macros.diagnostics import collecting
from macros.physics import airspeed


@pytest.fixture(scope="module")
def m(fresh_book):
    return model.load(fresh_book)


def _solve(m, **k):
    inp = m.inputs.replace(**{"fuel_in": None, "payload_in": None, "brw_in": None, "range_in": None,
                              "cruise_alt_ft": 31000.0, **k})
    with collecting():
        return run.solve(m.aircraft, inp, m.refs).result


def _flown(res):
    return [s for s in res.segments if s.name.startswith(("cruise", "step climb"))]


def test_step_climbs_headwind_burn_more_at_fixed_range(m):
    still = _solve(m, payload_in=40000.0, range_in=3000.0, step_climb_ft=2000.0)
    head = _solve(m, payload_in=40000.0, range_in=3000.0, step_climb_ft=2000.0, wind_kt=-50.0)
    assert still.range_nm == pytest.approx(3000.0, abs=1.0) and head.range_nm == pytest.approx(3000.0, abs=1.0)
    assert any(s.name.startswith("step climb") for s in head.segments)
    # 50 kt against about 460 kt TAS: roughly 10 % more air distance, so clearly more fuel
    assert head.trip_fuel_lb > still.trip_fuel_lb * 1.05
    assert head.air_distance_nm > head.range_nm + 200.0
    for s in _flown(head):   # ground = air + W × time on every level and step climb (W = -50 kt)
        assert s.ground_distance_nm == pytest.approx(s.distance_nm - 50.0 * s.time_min / 60.0, abs=0.05), s.name
    for s in _flown(still):
        assert s.ground_distance_nm == s.distance_nm


def test_step_climbs_headwind_forward_range_shorter(m):
    still = _solve(m, fuel_in=60000.0, payload_in=40000.0, step_climb_ft=2000.0)
    head = _solve(m, fuel_in=60000.0, payload_in=40000.0, step_climb_ft=2000.0, wind_kt=-50.0)
    assert head.trip_fuel_lb == pytest.approx(still.trip_fuel_lb, rel=0.02)
    assert head.range_nm < still.range_nm - 0.08 * still.range_nm * 50.0 / 460.0


def test_lrc_at_isa_plus_15_flies(m):
    isa = _solve(m, payload_in=40000.0, range_in=2500.0, cruise_mach="LRC")
    warm = _solve(m, payload_in=40000.0, range_in=2500.0, cruise_mach="LRC", isa_dev_k=15.0)
    assert warm.range_nm == pytest.approx(2500.0, abs=1.0)
    assert warm.trip_fuel_lb > isa.trip_fuel_lb
    levels = [s.detail for s in warm.segments if isinstance(s.detail, LevelCruise)]
    assert levels and levels[0].isa_dev_k == 15.0
    for p in levels[0].steps[:: max(1, len(levels[0].steps) // 5)]:
        with collecting():   # as in the solve: the cubic's neighbouring tables are a model note
            mach = cruisespeeds.schedule_mach(m.aircraft, 31000.0, p.weight_lb, "LRC")
        assert p.mach == pytest.approx(mach, abs=1e-12)
        assert p.tas_kt == pytest.approx(airspeed.tas_from_mach(mach, 31000.0, 15.0), rel=1e-12)


def test_lrc_step_climbs_wind_and_temperature(m):
    res = _solve(m, payload_in=40000.0, range_in=3000.0, cruise_mach="LRC", step_climb_ft=2000.0,
                 wind_kt=-50.0, isa_dev_k=15.0)
    assert res.range_nm == pytest.approx(3000.0, abs=1.0)
    for s in _flown(res):
        assert s.ground_distance_nm == pytest.approx(s.distance_nm - 50.0 * s.time_min / 60.0, abs=0.05), s.name


@pytest.mark.parametrize("dt_k", [-20.0, 15.0, 35.0])
def test_isa_deviation_scales_sar_alike_at_every_mach(m, dt_k):
    """Why the MRC/LRC Mach is that of ISA: SAR(ISA + ΔT)/SAR(ISA) is one factor for every Mach."""
    from macros.subcruise import point
    r = [point(m.aircraft, 35000.0, mach, 200000.0, dt_k).sar_nm_lb / point(m.aircraft, 35000.0, mach, 200000.0).sar_nm_lb
         for mach in (0.70, 0.75, 0.80, 0.85)]
    assert max(r) - min(r) < 1e-12
    assert r[0] != pytest.approx(1.0, abs=1e-4)   # ΔT changes the SAR itself
