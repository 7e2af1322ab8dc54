"""Every vehicle kind has its entry in every per-kind registry (docs/architecture.md,
"Adding a vehicle kind"): the parameter class of ``auvopt.vehicle`` (with the kind's
attributes), the vehicle file schema, the baseline's leg rule, the NLP model and the
verifier's record. A kind missing from one of them fails here, not in a planner."""

from __future__ import annotations

import dataclasses
import typing

import pytest

from auvopt.baseline.planner import LEG_RULES
from auvopt.nlp.candidates import KIND_GUESSES
from auvopt.nlp.models import MODELS, model_for
from auvopt.vehicle import Kind, ModelParams, bundled_vehicles, load_vehicle
from auvopt.vehicle.files import _schema
from auvopt.vehicle.params import MODEL_CLASS
from auvopt.verify import kinds as verify_kinds

KINDS = list(Kind)
#: what every parameter class answers for its kind (docs/architecture.md)
FLAGS = ("independent_heave", "pitch_state", "surge_acceleration")
METHODS = ("limits_text", "propulsion_power", "vertical_speed_bound", "pitch_limit",
           "cubic_cruise", "relaxed_for_rules")


def test_every_kind_has_one_parameter_class_in_the_model_union() -> None:
    assert set(MODEL_CLASS) == set(KINDS)
    classes = list(MODEL_CLASS.values())
    assert len(set(classes)) == len(classes)
    assert set(typing.get_args(ModelParams)) == set(classes)


@pytest.mark.parametrize("kind", KINDS, ids=str)
def test_the_parameter_class_defines_the_kind_attributes(kind: Kind) -> None:
    cls = MODEL_CLASS[kind]
    for name in FLAGS:
        assert isinstance(cls.__dict__.get(name), bool), f"{cls.__name__}.{name}"
    for name in METHODS:
        assert callable(cls.__dict__.get(name)), f"{cls.__name__}.{name}"


@pytest.mark.parametrize("kind", KINDS, ids=str)
def test_the_vehicle_file_schema_fills_every_parameter(kind: Kind) -> None:
    attrs = {key.attr for key in _schema(kind)}
    fields = {f.name for f in dataclasses.fields(MODEL_CLASS[kind])}
    assert fields <= attrs, sorted(fields - attrs)


def test_every_kind_has_a_leg_rule_and_an_nlp_model() -> None:
    assert set(LEG_RULES) == set(KINDS)
    assert set(MODELS) == set(KINDS)
    assert set(KIND_GUESSES) == set(KINDS)
    for kind, model in MODELS.items():
        assert model.kind is kind, type(model).__name__


def test_every_kind_has_a_verifier_record() -> None:
    assert {r.params for r in verify_kinds.kinds()} == set(MODEL_CLASS.values())


@pytest.mark.parametrize("name", bundled_vehicles())
def test_a_bundled_vehicle_finds_its_kind_everywhere(name: str) -> None:
    vehicle = load_vehicle(name)
    assert verify_kinds.checks_of(vehicle).params is type(vehicle.model)
    assert model_for(vehicle).kind is vehicle.kind
    assert vehicle.kind in LEG_RULES
