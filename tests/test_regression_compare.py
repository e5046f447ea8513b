"""Regression of the thesis comparison (issue 8): the six sample figures 3.5-3.10 give the same
numbers as before the performance work.

tests/data/compare_regression.json holds REGRESSION VALUES OF THIS CODE (not the thesis's
figures): the six cases solved once, before the optimisation, on a freshly built workbook.  The
comparison table of ``tripfuel compare`` must stay identical to 0.1 lb and 0.01 nm.  A failure here
is a change of results: find it, do not regenerate the file.
"""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from engine import cli_mission, model, run

DATA = Path(__file__).resolve().parent / "data" / "compare_regression.json"
REG = json.loads(DATA.read_text(encoding="utf-8"))
TOL = {"lb": 0.1, "nm": 0.01, "pct": 0.001, "min": 0.01}
FIELDS = {"fuel_on_board_lb": "lb", "payload_lb": "lb", "brake_release_weight_lb": "lb", "range_nm": "nm",
          "contingency_pct": "pct", "trip_fuel_lb": "lb", "trip_time_min": "min", "block_fuel_lb": "lb",
          "reserve_fuel_lb": "lb"}


@pytest.fixture(scope="module")
def book(fresh_book) -> Path:
    return fresh_book


@pytest.fixture(scope="module")
def solved(book):
    m = model.load(book)
    return {s["figure"]: run.solve(m.aircraft, run.sample_inputs(m.inputs, s), m.refs, with_check=False).result
            for s in run.thesis_samples()}


def test_the_file_says_what_it_holds():
    assert "REGRESSION VALUES OF THIS CODE" in REG["_note"] and "not thesis values" in REG["_note"]
    assert set(REG["cases"]) == {"3.5", "3.6", "3.7", "3.8", "3.9", "3.10"}
    assert REG["tolerance"]["lb"] == TOL["lb"] and REG["tolerance"]["nm"] == TOL["nm"]


@pytest.mark.parametrize("fig", sorted(REG["cases"], key=lambda f: tuple(map(int, f.split(".")))))
def test_solve_equals_regression(fig, solved):
    want, res = REG["cases"][fig], solved[fig]
    assert res.input_type == want["input_type"]
    for name, unit in FIELDS.items():
        got = getattr(res, name)
        assert abs(got - want[name]) <= TOL[unit], f"Figure {fig}: {name} {got!r} vs regression {want[name]!r}"


def test_compare_table_equals_regression(book):
    """The numbers of ``tripfuel compare`` (the comparison with the thesis) themselves."""
    for row in cli_mission.compare_rows(book):
        want, q = REG["cases"][row["figure"]], row["quantities"]
        for key, name, unit in (("fuel_out", "fuel_on_board_lb", "lb"), ("payload_out", "payload_lb", "lb"),
                                ("brw_out", "brake_release_weight_lb", "lb"), ("range_out", "range_nm", "nm"),
                                ("contingency_out", "contingency_pct", "pct")):
            assert abs(q[key]["ours"] - want[name]) <= TOL[unit], f"Figure {row['figure']}: {key}"
        assert abs(row["trip_fuel_lb"] - want["trip_fuel_lb"]) <= TOL["lb"]
        assert abs(row["trip_time_min"] - want["trip_time_min"]) <= TOL["min"]
