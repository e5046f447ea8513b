# tripfuel - every target creates the virtual environment .venv when it is missing.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
BOOK   ?= workbook/aircraft.xlsx
STAMP  := $(VENV)/.installed

.PHONY: run test test-fast workbook compare sensitivity studies bench clean lo lo-install lo-uninstall

# LibreOffice extension (README "LibreOffice"): PROFILE=DIR installs into that user profile
# (tests, CI) instead of the user's own.
OXT     := build/tripfuel.oxt
UNOPKG  ?= unopkg
LO_ID   := org.tripfuel.extension
LO_ENV   = $(if $(PROFILE),-env:UserInstallation=file://$(abspath $(PROFILE)))
LO_PY   ?= /usr/bin/python3
# unopkg refuses a user install as root (CI): then the same ExtensionManager call through a headless soffice
LO_PKG   = $(if $(filter 0,$(shell id -u)),$(LO_PY) lo/session.py,)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/tripfuel recalc $(BOOK)

test: $(STAMP)
	$(PY) -m pytest

# The fast subset: everything but the tests marked slow (LibreOffice, SIGKILL, hypothesis at full
# size, the tests of more than about 2 s; tests/conftest.py), on every core (pytest-xdist).
# About 1.5 min on 2 cores, where the whole suite (`make test`, one process) takes 9 min.
test-fast: $(STAMP)
	$(PY) -m pytest -m "not slow" -n auto

workbook: $(STAMP)
	$(PY) -m engine.build -o workbook/aircraft.xlsx

compare: $(STAMP)
	$(VENV)/bin/tripfuel compare

sensitivity: $(STAMP)
	$(PY) scripts/sensitivity.py

studies: $(STAMP)
	$(VENV)/bin/tripfuel payload-range --png docs/payload_range.png
	$(VENV)/bin/tripfuel drag-study --payload 40000 --range 2500 --png docs/drag_study.png
	$(VENV)/bin/tripfuel redispatch --png docs/redispatch.png
	$(VENV)/bin/tripfuel cruise-study --png docs/cruise_study.png

bench: $(STAMP)
	$(PY) bench/run.py

lo: $(STAMP)
	$(PY) scripts/build_oxt.py -o $(OXT)

lo-install: lo
	$(if $(LO_PKG),$(LO_PKG) install $(OXT) $(if $(PROFILE),--profile $(PROFILE)),$(UNOPKG) add --force $(LO_ENV) $(OXT))
	@echo "installed $(LO_ID) into $(if $(PROFILE),the profile $(PROFILE),your LibreOffice profile); restart LibreOffice to see the tripfuel menu"

lo-uninstall:
	$(if $(LO_PKG),$(LO_PKG) remove $(LO_ID) $(if $(PROFILE),--profile $(PROFILE)),$(UNOPKG) remove $(LO_ENV) $(LO_ID))

clean:
	rm -rf $(VENV) .pytest_cache build
