"""highToLow / lowToHigh translation with the shipped rehabilitation catalogues and by identity."""

from __future__ import annotations

import pytest

from pelea_py.core.catalogue import CatalogueError, HighToLow, LowToHigh
from pelea_py.core.payloads import Command, Reading, Step
from tests.conftest import ROOT

CATALOGUES = ROOT / "catalogues" / "rehabilitation"


def test_greet_patient_becomes_speech_and_a_wave():
    commands = HighToLow(CATALOGUES / "high_to_low.yaml").translate(Step("greet-patient", ["nao", "p1"]))
    assert commands == [Command("say", ["Hello, p1!"]), Command("wave", ["right-arm"])]


def test_an_unlisted_action_goes_through_by_identity():
    assert HighToLow(CATALOGUES / "high_to_low.yaml").translate(Step("restore-island-1", ["nao"])) == [
        Command("restore-island-1", ["nao"])
    ]
    assert HighToLow().translate(Step("pick-up", ["a"])) == [Command("pick-up", ["a"])]


def test_wrong_argument_count_is_a_catalogue_error():
    with pytest.raises(CatalogueError, match="expects 2"):
        HighToLow(CATALOGUES / "high_to_low.yaml").translate(Step("greet-patient", ["nao"]))


def test_tracker_readings_become_predicates_and_back():
    catalogue = LowToHigh(CATALOGUES / "low_to_high.yaml")
    assert catalogue.to_atom(Reading("person-tracker/in-zone", ["p1", "gym"])) == ("at-training-area", "p1", "gym")
    assert catalogue.to_atom(Reading("person-tracker/detected", ["nao", "p1"])) == ("detected-patient", "nao", "p1")
    assert catalogue.to_reading(("patient-left", "p1")) == Reading("person-tracker/left-zone", ["p1"])
    # a raw predicate name is not a reading when the catalogue maps that predicate
    assert catalogue.to_atom(Reading("at-training-area", ["p1", "gym"])) is None


def test_a_strict_catalogue_refuses_what_it_does_not_list(tmp_path):
    path = tmp_path / "strict.yaml"
    path.write_text("format: 1\ndefault: none\nactions: {}\n")
    with pytest.raises(CatalogueError, match="no highToLow mapping"):
        HighToLow(path).translate(Step("wave", []))


@pytest.mark.parametrize("text", ["format: 2\n", "- a list\n", "actions:\n  greet: {parameters: [r]}\n", ": : :\n"])
def test_bad_catalogue_files_are_reported(tmp_path, text):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(CatalogueError, match=str(path)):
        HighToLow(path)
