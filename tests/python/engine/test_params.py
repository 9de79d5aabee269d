"""The engine's parameter structs as Python classes, and the limits as module constants.

One definition: the C++ structs hold the defaults and the checks; the classes, the Engine and
SequenceLibrary keyword arguments and the chains() limits all come from them."""

import pickle
import re

import numpy as np
import pytest

import becca_cpp as bc

CLASSES = [bc.LearningParams, bc.RecordingParams, bc.ChainLimits]


def test_the_limits_are_module_constants():
    assert bc.MAX_BITS == 1024 and bc.MAX_SEQUENCE_LENGTH == 16
    bc.Engine(bc.MAX_BITS, max_length=bc.MAX_SEQUENCE_LENGTH)
    with pytest.raises(ValueError, match="n_bits"):
        bc.Engine(bc.MAX_BITS + 1)
    with pytest.raises(ValueError, match="max_length"):
        bc.Engine(8, max_length=bc.MAX_SEQUENCE_LENGTH + 1)


def defaults_of(function, names):
    """The defaults pybind11's signature line (the docstring's first line) shows for `names`."""
    signature = function.__doc__.splitlines()[0]
    return {name: re.search(rf"\b{name}: [^=]*= ([^,)]+)", signature).group(1) for name in names}


@pytest.mark.parametrize("cls, function", [(bc.LearningParams, bc.Engine.__init__),
                                           (bc.RecordingParams, bc.Engine.__init__),
                                           (bc.LearningParams, bc.SequenceLibrary.__init__),
                                           (bc.ChainLimits, bc.Engine.chains),
                                           (bc.ChainLimits, bc.SequenceLibrary.chains)])
def test_keyword_arguments_are_the_fields_with_the_structs_defaults(cls, function):
    fields = cls().to_dict()
    assert list(fields) == cls.field_names()
    shown = defaults_of(function, fields)
    assert shown == {name: repr(value) for name, value in fields.items()}


@pytest.mark.parametrize("cls", CLASSES)
def test_a_class_round_trips_through_its_dict_and_pickle(cls):
    p = cls()
    assert cls(**p.to_dict()) == p
    assert pickle.loads(pickle.dumps(p)) == p
    assert repr(p).startswith(cls.__name__ + "(")


@pytest.mark.parametrize("kwargs", [{"max_length": 1}, {"initial_weight": 0.0}, {"weaken_factor": 1.0},
                                    {"drop_threshold": 2.0}, {"capacity": -1}])
def test_the_engine_and_the_class_raise_the_same_error(kwargs):
    name = next(iter(kwargs))
    with pytest.raises(ValueError, match=name) as from_class:
        bc.LearningParams(**kwargs)
    with pytest.raises(ValueError, match=name) as from_engine:
        bc.Engine(8, **kwargs)
    assert str(from_class.value) == str(from_engine.value)


@pytest.mark.parametrize("kwargs", [{"recurrence_threshold": 0}, {"candidate_capacity": 0}, {"max_window": 1},
                                    {"max_window": 17}, {"forget_after": -1}])
def test_recording_parameters_are_checked_once(kwargs):
    name = next(iter(kwargs))
    with pytest.raises(ValueError, match=name):
        bc.RecordingParams(**kwargs)
    with pytest.raises(ValueError, match=name):
        bc.Engine(8, record=True, **kwargs)


def test_chain_limits_are_the_ones_chains_checks():
    engine = bc.Engine(4)
    engine.observe(np.ones(4, dtype=bool), None)
    goal = bc.Goal([np.eye(4, dtype=bool)[0]])
    assert engine.chains(goal, max_hops=1) == []
    for kwargs in ({"max_hops": 0}, {"node_budget": 0}, {"max_chains": 0}):
        with pytest.raises(ValueError, match=next(iter(kwargs))):
            bc.ChainLimits(**kwargs)
        with pytest.raises(ValueError, match=next(iter(kwargs))):
            engine.chains(goal, **kwargs)


def test_properties_convert_and_validate_checks():
    p = bc.LearningParams()
    p.max_length = 9
    assert p.max_length == 9 and p.to_dict()["max_length"] == 9
    with pytest.raises(ValueError, match="capacity"):
        p.capacity = -3
    p.drop_threshold = 5.0  # checked when used, as ArmParams
    with pytest.raises(ValueError, match="drop_threshold"):
        p.validate()


@pytest.mark.parametrize("cls", CLASSES)
def test_an_uninitialised_instance_raises_type_error(cls):
    p = cls.__new__(cls)
    with pytest.raises(TypeError):
        p.to_dict()
