"""The library without the lab extra: ``pip install becca-cpp`` needs numpy only.

Each test runs a fresh interpreter whose imports of matplotlib, scipy and tqdm fail (a
``sys.meta_path`` finder placed first raises ImportError for them, as if they were not
installed), then uses the library: ``import becca_cpp``, an Agent on a world, the loop, the
worlds, the Gymnasium adapter (when gymnasium is installed). What needs the extra says so
with the install command.
"""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import becca_cpp

BLOCK = textwrap.dedent("""
    import sys

    class NoLab:
        BLOCKED = ("matplotlib", "scipy", "tqdm")

        def find_spec(self, name, path=None, target=None):
            if name.split(".")[0] in self.BLOCKED:
                raise ImportError(f"No module named {name!r} (blocked by the test)", name=name)
            return None

    for name in list(sys.modules):
        if name.split(".")[0] in NoLab.BLOCKED:
            del sys.modules[name]
    sys.meta_path.insert(0, NoLab())
""")


def run_without_lab(code: str) -> subprocess.CompletedProcess:
    package_root = str(Path(becca_cpp.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [package_root, os.environ.get("PYTHONPATH")]))}
    return subprocess.run([sys.executable, "-c", BLOCK + textwrap.dedent(code)], capture_output=True, text=True,
                          env=env, timeout=300)


def test_the_blocker_blocks():
    result = run_without_lab("import scipy\n")
    assert result.returncode != 0 and "blocked by the test" in result.stderr


def test_an_agent_learns_on_a_world_without_the_lab_extra():
    result = run_without_lab("""
        import numpy as np
        import becca_cpp as bc
        from becca_cpp import worlds

        world = bc.ArmWorld(seed=0)
        agent = bc.Agent.for_world(world, seed=0)
        record = bc.run(world, agent, 200, seed=0)
        assert len(record) == 200

        corridor = worlds.Corridor(6)
        agent = bc.Agent.for_world(corridor, seed=1)
        record = bc.run(corridor, agent, 300, seed=1)
        assert record.reached.sum() > 0, "no goal reached on a 6-cell corridor in 300 steps"

        paper = bc.Agent.for_world(world, seed=2, preset="paper")
        state = world.reset(seed=2)
        for _ in range(20):
            state = world.step(paper.step(state))
        assert not any(m.split(".")[0] in ("matplotlib", "scipy", "tqdm") for m in sys.modules)
        print("ok")
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("ok")


def test_the_gym_adapter_imports_without_the_lab_extra():
    pytest.importorskip("gymnasium")
    result = run_without_lab("""
        import becca_cpp as bc
        env = bc.gym.ArmReachEnv()
        observation, info = env.reset(seed=0)
        env.step(env.action_space.sample())
        world = bc.gym.GymWorld(env)
        print("ok")
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("ok")


def test_the_cli_parser_and_the_experiment_modules_import_without_the_lab_extra():
    result = run_without_lab("""
        from becca_cpp import cli, sweep
        from becca_cpp.experiments import goals, reach, worlds
        cli.build_parser().parse_args(["reach", "--seeds", "2"])
        print("ok")
    """)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("code, needs", [
    ("from becca_cpp.experiments import reach\n"
     "reach.run_experiment(['random'], [0], OUT, reach.Protocol.paper(scale=0.01), progress=False, figures=False)\n",
     "becca reach needs matplotlib, scipy"),
    ("from becca_cpp.experiments import goals\n"
     "goals.run_goals_experiment(['random'], [0], OUT, goals.GoalsProtocol.scaled(0.01), figures=False)\n",
     "becca goals needs scipy"),
    ("import becca_cpp as bc\n"
     "world = bc.ArmWorld(seed=0)\n"
     "bc.run(world, bc.Agent.for_world(world), 10, progress=True)\n",
     "run(..., progress=True) needs tqdm"),
    ("from becca_cpp.experiments import statistics\n"
     "statistics.one_sided_paired_test([1.0, 2.0, 3.0, 4.0, 5.0])\n",
     "statistics needs scipy"),
])
def test_what_needs_the_lab_extra_names_its_install_command(tmp_path, code, needs):
    out = tmp_path / "out"
    result = run_without_lab(f"OUT = {str(out)!r}\n" + code)
    assert result.returncode != 0
    assert needs in result.stderr and 'pip install "becca-cpp[lab]"' in result.stderr, result.stderr
    assert not out.exists()  # refused before anything was written


def test_becca_reach_without_the_lab_extra_exits_1_with_the_install_command(tmp_path):
    result = run_without_lab(f"""
        import sys
        from becca_cpp import cli
        sys.exit(cli.main(["reach", "--seeds", "1", "--scale", "0.01", "--quiet", "--out", {str(tmp_path / 'out')!r}]))
    """)
    assert result.returncode == 1, result.stderr
    assert 'becca reach: error: becca reach needs matplotlib, scipy' in result.stderr
    assert 'pip install "becca-cpp[lab]"' in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()
