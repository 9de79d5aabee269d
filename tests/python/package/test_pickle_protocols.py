"""Every class of the compiled module pickles with protocols 0 and 1 as with 2, or refuses with a
TypeError; protocols below 2 used to end the process (copyreg made a bare pybind11 instance)."""
import inspect
import pickle
import subprocess
import sys

import pytest

import becca_cpp as bc
from becca_cpp import _core

CLASSES = [c for _, c in inspect.getmembers(_core, inspect.isclass)
           if c.__module__ == _core.__name__ and not issubclass(c, BaseException)]


def test_every_class_has_the_guard():
    assert CLASSES and all("__reduce_ex__" in vars(c) for c in CLASSES)


@pytest.mark.parametrize("protocol", [0, 1])
def test_old_protocols_pickle_as_protocol_2(protocol):
    world = bc.ArmWorld(seed=3)
    world.reset(seed=3)
    copy = pickle.loads(pickle.dumps(world, protocol=protocol))
    assert pickle.dumps(copy, protocol=2) == pickle.dumps(world, protocol=2)
    goal = bc.Goal([world.goal_mask()])
    assert pickle.loads(pickle.dumps(goal, protocol=protocol)).n_bits == goal.n_bits


def test_a_class_that_cannot_pickle_says_so_in_a_subprocess():
    # In a child process, so that a regression (an abort) fails this test instead of the run.
    code = ("import pickle, becca_cpp as bc\n"
            "from becca_cpp import _core\n"
            "w = bc.ArmWorld(seed=1)\n"
            "a = _core.NativeAgent(int(w.n_bits), w.command_mask, w.goal_mask(), seed=1)\n"
            "for p in (0, 1):\n"
            "    try:\n"
            "        pickle.dumps(a, protocol=p)\n"
            "    except TypeError:\n"
            "        pass\n"
            "    else:\n"
            "        raise SystemExit('pickled')\n"
            "print('ok')\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "ok", result.stderr
