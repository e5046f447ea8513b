"""Issue 15: wind and temperature deviation (ISA + ΔT), the "Done when" lines.

* The temperature identity: at fixed weight, altitude and Mach, CL, CD, F_N/δ and CFF do not change
  with ΔT, so the cruise SAR = TAS/Q scales as θ^0.5/θ^0.6363 = θ^-0.1363 (eqs. 2.1-14, 2.4-6, 2.4-9).
* The wind identity: a cruise-only leg's ground distance is its air distance + W × time; a whole
  mission with a constant wind W over the ground range G burns the still-air trip fuel of the
  equivalent still-air distance G·TAS/(TAS + W) within 1 %.
* Trip fuel rises with headwind and with ΔT above ISA at fixed range (hypothesis).
* A constant wind profile equals the single value to the last bit.
* Bad inputs: ΔT 50 K, a ground speed below 100 kt, a decreasing profile, text in a profile.
(ΔT 0 and still air unchanged: tests/test_regression_compare.py and the rest of the suite.)
"""
from __future__ import annotations

import json
import math

import openpyxl
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from engine import layout, model, run
from macros import subcruise
from macros.errors import FlightError, InputError
from macros.physics import airspeed, isa
from macros.wind import Wind
from recalc_util import build_book, named, run_cli

PROPERTY = settings(max_examples=25, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.too_slow])
UNKNOWN = dict(fuel_in=None, payload_in=None, brw_in=None, range_in=None)


@pytest.fixture(scope="module")
def book(tmp_path_factory):
    return build_book(tmp_path_factory.mktemp("wind") / "aircraft.xlsx")


@pytest.fixture(scope="module")
def mdl(book):
    return model.load(book)


def solve(m, aircraft=None, **given):
    inp = m.inputs.replace(**{**UNKNOWN, **given})
    return run.solve(aircraft or m.aircraft, inp, m.refs, with_check=False).result


# -- physics -----------------------------------------------------------------------------------
def test_theta_dev_and_tas():
    """θ = (T_ISA + ΔT)/T0; δ unchanged; TAS = a0 M √θ; CAS <-> Mach unchanged."""
    for h in (0.0, 20000.0, 40000.0):
        t_isa = isa.temperature_k(h)
        assert isa.theta_dev(h, 15.0) == pytest.approx((t_isa + 15.0) / 288.15, rel=1e-15)
        assert isa.theta_dev(h, 0.0) == isa.theta(h)
        assert airspeed.tas_from_mach(0.8, h, 15.0) == pytest.approx(
            airspeed.tas_from_mach(0.8, h) * math.sqrt((t_isa + 15.0) / t_isa), rel=1e-13)
        assert isa.isa_over_actual(h, -20.0) == pytest.approx(t_isa / (t_isa - 20.0), rel=1e-15)
    # TAS -> CAS at ISA+20 inverts, and the CAS of a Mach does not depend on the temperature
    tas = airspeed.tas_from_cas(290.0, 25000.0, 20.0)
    assert airspeed.cas_from_tas(tas, 25000.0, 20.0) == pytest.approx(290.0, rel=1e-12)
    assert airspeed.mach_from_tas(tas, 25000.0, 20.0) == pytest.approx(airspeed.mach_from_cas(290.0, 25000.0),
                                                                      rel=1e-12)
    with pytest.raises(ValueError):
        isa.theta_dev(10000.0, 41.0)


@pytest.mark.parametrize("alt_ft", [35000.0, 36500.0, 41000.0])
@pytest.mark.parametrize("dt_k", [-20.0, 10.0, 30.0])
def test_temperature_identity(mdl, alt_ft, dt_k):
    """SAR(ΔT)/SAR(ISA) = (θ/θ_ISA)^(0.5 - 0.6363) at fixed W, h, M, to 1e-9 relative."""
    ac, w, mach = mdl.aircraft, 180000.0, 0.78
    p0 = subcruise.point(ac, alt_ft, mach, w)
    p1 = subcruise.point(ac, alt_ft, mach, w, dt_k)
    assert (p1.cl, p1.cd, p1.fn_delta_lb, p1.cff_lb_hr) == (p0.cl, p0.cd, p0.fn_delta_lb, p0.cff_lb_hr)
    ratio = isa.theta_dev(alt_ft, dt_k) / isa.theta(alt_ft)
    assert p1.sar_nm_lb / p0.sar_nm_lb == pytest.approx(ratio ** -0.1363, rel=1e-9)


# -- wind --------------------------------------------------------------------------------------
@pytest.mark.parametrize("w_kt", [-100.0, -50.0, 50.0, 100.0])
def test_wind_identity_cruise_leg(mdl, w_kt):
    """Cruise only: ground distance = air distance + W × time; the air side is the still-air leg's."""
    ac = mdl.aircraft
    still = subcruise.subcruise(ac, 35000.0, 0.8, 2000.0, 220000.0, w2_lb=190000.0)
    windy = subcruise.subcruise(ac, 35000.0, 0.8, 2000.0, 220000.0, w2_lb=190000.0, wind=Wind("test", w_kt))
    assert (windy.distance_nm, windy.time_min, windy.fuel_lb) == (still.distance_nm, still.time_min, still.fuel_lb)
    assert windy.ground_distance_nm == pytest.approx(still.distance_nm + w_kt * still.time_min / 60.0, rel=1e-12)
    # flown to a ground distance: the same identity, and it lands on the distance
    by_d = subcruise.subcruise(ac, 35000.0, 0.8, 2000.0, 220000.0, distance_nm=1500.0, wind=Wind("test", w_kt))
    assert by_d.ground_distance_nm == 1500.0
    assert by_d.distance_nm + w_kt * by_d.time_min / 60.0 == pytest.approx(1500.0, rel=1e-9)


@pytest.mark.parametrize("w_kt", [-100.0, -50.0, 50.0, 100.0])
def test_wind_identity_mission_esad(mdl, w_kt):
    """Trip fuel for ground range G with wind W = still-air trip fuel for G·TAS/(TAS + W), within 1 %."""
    g = 2500.0
    r = solve(mdl, payload_in=40000.0, range_in=g, wind_kt=w_kt)
    cru = next(s for s in r.segments if s.name == "cruise")
    tas = cru.distance_nm / (cru.time_min / 60.0)
    assert r.range_nm == pytest.approx(g, abs=0.02)
    esad = g * tas / (tas + w_kt)
    still = solve(mdl, payload_in=40000.0, range_in=esad)
    assert r.trip_fuel_lb == pytest.approx(still.trip_fuel_lb, rel=0.01)
    assert r.esad_nm == pytest.approx(esad, rel=0.01)
    # ranges over the ground; the air distance is what the aircraft flew through the air
    assert sum(s.ground_distance_nm for s in r.segments[1:6]) == pytest.approx(r.range_nm, rel=1e-12)
    assert r.air_distance_nm == pytest.approx(sum(s.distance_nm for s in r.segments[1:6]), rel=1e-12)
    hold = next(s for s in r.segments if s.name == "hold")
    assert hold.ground_distance_nm == 0.0 and hold.distance_nm == 0.0


@PROPERTY
@given(st.floats(-120.0, 110.0), st.floats(5.0, 60.0))
def test_trip_fuel_rises_with_headwind(mdl, w_kt, more_head_kt):
    a = solve(mdl, payload_in=40000.0, range_in=2000.0, wind_kt=w_kt)
    b = solve(mdl, payload_in=40000.0, range_in=2000.0, wind_kt=w_kt - more_head_kt)
    assert b.trip_fuel_lb > a.trip_fuel_lb


@PROPERTY
@given(st.floats(0.0, 30.0), st.floats(2.0, 10.0))
def test_trip_fuel_rises_with_temperature_above_isa(mdl, dt_k, warmer_k):
    a = solve(mdl, payload_in=40000.0, range_in=2000.0, isa_dev_k=dt_k)
    b = solve(mdl, payload_in=40000.0, range_in=2000.0, isa_dev_k=dt_k + warmer_k)
    assert b.trip_fuel_lb > a.trip_fuel_lb


def _with_profile(src, dst, rows, column="B", policy=None):
    wb = openpyxl.load_workbook(src)
    ws = wb[layout.WIND.name]
    for i, (alt, w) in enumerate(rows):
        ws[f"A{layout.WIND.header_row + 1 + i}"] = alt
        ws[f"{column}{layout.WIND.header_row + 1 + i}"] = w
    if policy:
        ws[layout.POLICY_CELL] = policy
    wb.save(dst)
    return dst


def test_constant_profile_equals_single_value(book, tmp_path):
    """A profile of -50 kt at every altitude flies exactly as wind_kt = -50 (to the last bit)."""
    p = _with_profile(book, tmp_path / "profile.xlsx", [(0, -50), (10000, -50), (25000, -50), (42000, -50)])
    m_prof = model.load(p)
    m_one = model.load(book, {"wind_kt": -50})
    for given_ in (dict(fuel_in=70000.0, payload_in=50000.0), dict(payload_in=40000.0, range_in=2500.0)):
        a, b = solve(m_prof, **given_), solve(m_one, **given_)
        assert a.atmosphere.report()["wind_kt"] is None and b.atmosphere.report()["wind_kt"] == -50.0
        assert (a.range_nm, a.trip_fuel_lb, a.trip_time_min, a.fuel_on_board_lb, a.air_distance_nm) == \
               (b.range_nm, b.trip_fuel_lb, b.trip_time_min, b.fuel_on_board_lb, b.air_distance_nm)
        assert [(s.distance_nm, s.ground_distance_nm, s.fuel_lb) for s in a.segments] == \
               [(s.distance_nm, s.ground_distance_nm, s.fuel_lb) for s in b.segments]


def test_profile_headwind_aloft(book, tmp_path):
    """A headwind growing with height: between the constant winds of its two ends, and said so."""
    p = _with_profile(book, tmp_path / "aloft.xlsx", [(1500, -10), (10000, -30), (35000, -60)])
    m = model.load(p)
    r = solve(m, fuel_in=70000.0, payload_in=50000.0)
    lo = solve(model.load(book, {"wind_kt": -60}), fuel_in=70000.0, payload_in=50000.0)
    hi = solve(model.load(book, {"wind_kt": -10}), fuel_in=70000.0, payload_in=50000.0)
    assert lo.range_nm < r.range_nm < hi.range_nm
    rc, out, err = run_cli("solve", "--workbook", p, "--fuel", 70000, "--payload", 50000, "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["wind_profile"] is True and "wind_kt" not in d


def test_profile_needs_cover_or_extrapolate(book, tmp_path):
    """The climb from 1500 ft outside a profile from 5000 ft: an error by default, a warning when extrapolated."""
    rows = [(5000, -20), (40000, -20)]
    p = _with_profile(book, tmp_path / "short.xlsx", rows)
    with pytest.raises(FlightError, match="Wind"):
        solve(model.load(p), fuel_in=70000.0, payload_in=50000.0)
    p2 = _with_profile(book, tmp_path / "extra.xlsx", rows, policy="extrapolate")
    m = model.load(p2)
    r = run.solve(m.aircraft, m.inputs, m.refs)
    assert any("Wind" in w and "extrapolated" in w for w in r.warnings)


# -- reported ------------------------------------------------------------------------------------
def test_json_and_input_sheet(book, tmp_path):
    rc, out, err = run_cli("solve", "--workbook", book, "--fuel", 70000, "--payload", 50000, "--set", "wind_kt=-50",
                           "--set", "isa_dev_k=15", "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["isa_dev_k"] == 15.0 and d["wind_kt"] == -50.0
    assert d["air_distance_nm"] > d["range_nm"]   # a headwind: more air than ground
    cru = next(s for s in d["segments"] if s["name"] == "cruise")
    assert cru["ground_distance_nm"] == pytest.approx(cru["distance_nm"] - 50.0 * cru["time_min"] / 60.0, rel=1e-9)
    still = json.loads(run_cli("solve", "--workbook", book, "--fuel", 70000, "--payload", 50000, "--json")[1])
    assert still["isa_dev_k"] == 0.0 and still["wind_kt"] == 0.0
    assert still["air_distance_nm"] == still["range_nm"] == still["esad_nm"]
    # the workbook: inputs on the ATMOSPHERE row, results in I27/I28, the status line says so
    p = tmp_path / "book.xlsx"
    p.write_bytes(book.read_bytes())
    wb = openpyxl.load_workbook(p)
    wb["Input"]["C13"], wb["Input"]["D13"] = 15, -50
    wb.save(p)
    rc, _out, err = run_cli("recalc", p)
    assert rc == 0, err
    got = named(p)
    assert got["air_distance_out"] == pytest.approx(d["air_distance_nm"], abs=0.01)
    assert got["range_out"] == pytest.approx(d["range_nm"], abs=0.01)
    assert got["esad_out"] == pytest.approx(d["esad_nm"], abs=0.01)
    assert "ISA+15 K, wind -50 kt" in got["status_out"]
    ws = openpyxl.load_workbook(p)["subcruise"]
    header = [c.value for c in ws[layout.LOG_ROW + 1]]
    assert {"TAS (kt)", "wind (kt)", "ground speed (kt)"} <= set(header)


# -- bad inputs ----------------------------------------------------------------------------------
def test_isa_dev_50_is_an_input_error(book, tmp_path):
    rc, _out, err = run_cli("solve", "--workbook", book, "--fuel", 70000, "--payload", 50000, "--set", "isa_dev_k=50")
    assert rc == 2 and "--set isa_dev_k" in err and "allowed maximum 40 K" in err
    p = tmp_path / "hot.xlsx"
    p.write_bytes(book.read_bytes())
    wb = openpyxl.load_workbook(p)
    wb["Input"]["G13"] = -50
    wb.save(p)
    rc, _out, err = run_cli("recalc", p)
    assert rc == 2 and "Input!G13" in err and "allowed minimum -40 K" in err
    assert named(p)["status_out"].startswith("ERROR: Input!G13")


def test_ground_speed_below_100_kt(mdl, book):
    with pytest.raises(InputError, match=r"Input!D13: .*ground speed of \d+ kt.*below the minimum 100 kt"):
        solve(mdl, fuel_in=70000.0, payload_in=50000.0, wind_kt=-200.0)
    rc, _out, err = run_cli("solve", "--workbook", book, "--fuel", 70000, "--payload", 50000,
                            "--set", "div_wind_kt=-250")
    assert rc == 2 and "--set div_wind_kt" in err and "ground speed" in err


def test_profile_decreasing_and_text(book, tmp_path):
    p = _with_profile(book, tmp_path / "down.xlsx", [(1500, -10), (30000, -30), (20000, -40)])
    rc, _out, err = run_cli("recalc", p)
    assert rc == 2 and "Wind!A10" in err and "increase strictly" in err
    p = _with_profile(book, tmp_path / "text.xlsx", [(1500, -10), (30000, "strong")])
    rc, _out, err = run_cli("recalc", p)
    assert rc == 2 and "Wind!B9" in err and "not a number" in err
    assert named(p)["status_out"].startswith("ERROR: Wind!B9")


def test_take_off_and_approach_stay_isa_sea_level(mdl):
    """A.12/A.13 and the approach allowances do not change with ΔT or wind (docs/ASSUMPTIONS.md)."""
    a = solve(mdl, fuel_in=70000.0, payload_in=50000.0)
    b = solve(mdl, fuel_in=70000.0, payload_in=50000.0, isa_dev_k=25.0, wind_kt=-80.0)
    for name in ("take-off", "approach"):
        sa = next(s for s in a.segments if s.name == name)
        sb = next(s for s in b.segments if s.name == name)
        assert (sa.fuel_lb, sa.time_min, sa.distance_nm, sb.ground_distance_nm) == \
               (sb.fuel_lb, sb.time_min, 0.0, 0.0)


# -- studies -------------------------------------------------------------------------------------
@pytest.mark.slow
def test_payload_range_wind_overlay(book, tmp_path):
    """--wind=-50,0,50: one diagram per wind in the JSON, the PNG and the PayloadRange sheet; the 0 kt
    case is the plain diagram, a headwind shortens every corner's ground range by about W × time."""
    p = tmp_path / "pr.xlsx"
    p.write_bytes(book.read_bytes())
    png = tmp_path / "pr.png"
    rc, out, err = run_cli("payload-range", "--workbook", p, "--points", 6, "--wind=-50,0,50", "--png", png,
                           "--sheet", "--json")
    assert rc == 0, err
    d = json.loads(out)
    cases = {c["wind_kt"]: c for c in d["wind_cases"]}
    assert cases[0.0]["corners"] == d["corners"]
    for k in ("max_payload", "max_fuel", "ferry"):
        still = d["corners"][k]["range_nm"]
        assert cases[-50.0]["corners"][k]["range_nm"] < still < cases[50.0]["corners"][k]["range_nm"]
        # about 50 kt x the airborne time (7 to 10 h): 350 to 500 nm
        assert 300.0 < still - cases[-50.0]["corners"][k]["range_nm"] < 550.0
    assert png.stat().st_size > 10000
    wb = openpyxl.load_workbook(p)
    ws = wb[layout.PAYLOAD_RANGE_SHEET.name]
    col = layout.PAYLOAD_RANGE_WIND_COL
    assert ws.cell(layout.STUDY_HEADER_ROW - 1, col).value == "wind -50 kt"
    assert ws.cell(layout.STUDY_HEADER_ROW + 1, col).value == pytest.approx(cases[-50.0]["points"][0]["range_nm"],
                                                                            abs=0.01)
    assert len(ws._charts) == 1 and len(ws._charts[0].series) == 2 + layout.PAYLOAD_RANGE_WIND_CASES   # built with it


def test_studies_fly_the_workbook_atmosphere(book):
    """The drag study's 0 % row is the plain solve with the workbook's wind and ΔT.  The take-off
    W/δ (247830 lb, as in Figure 3.5) is above Table A.12's grid: the extrapolation is declared."""
    from engine import studies
    from macros.diagnostics import collecting
    m = model.load(book, {"wind_kt": -40, "isa_dev_k": 10})
    with collecting() as c:
        st_ = studies.drag_study(m.aircraft, m.inputs, (0.0, 2.0), fuel_lb=70000.0, payload_lb=50000.0)
        plain = solve(m, fuel_in=70000.0, payload_in=50000.0)
        still = solve(model.load(book), fuel_in=70000.0, payload_in=50000.0)
    assert st_["rows"][0]["range_nm"] == plain.range_nm
    assert plain.range_nm < still.range_nm
    assert any(w.startswith("Table A.12 ") and "w_delta_lb 247830 lb outside" in w for w in c.messages()), c.messages()


def test_isa_and_speed_commands_take_the_deviation():
    rc, out, err = run_cli("isa", "--alt-ft", 35000, "--isa-dev-k", 15, "--json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["temp_k"] == pytest.approx(isa.temperature_k(35000.0) + 15.0, rel=1e-12)
    assert d["delta"] == isa.delta(35000.0) and d["sigma"] == pytest.approx(d["delta"] / d["theta"], rel=1e-12)
    rc, out, err = run_cli("speed", "--alt-ft", 35000, "--mach", 0.8, "--isa-dev-k", 15, "--json")
    d15 = json.loads(out)
    d0 = json.loads(run_cli("speed", "--alt-ft", 35000, "--mach", 0.8, "--json")[1])
    assert d15["cas_kt"] == d0["cas_kt"] and "isa_dev_k" not in d0
    assert d15["tas_kt"] / d0["tas_kt"] == pytest.approx(math.sqrt(d["theta"] / isa.theta(35000.0)), rel=1e-12)
    rc, _out, err = run_cli("isa", "--alt-ft", 35000, "--isa-dev-k", 50)
    assert rc == 2 and "--isa-dev-k" in err
