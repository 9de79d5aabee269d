"""The arm as a Gymnasium environment: becca_cpp/ArmReach-v0 (becca_cpp.gym.ArmReachEnv)."""

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason='needs the optional extra: pip install ".[gym]"')

from gymnasium.utils.env_checker import check_env  # noqa: E402

import becca_cpp as bc  # noqa: E402
from becca_cpp.baselines import OracleAgent  # noqa: E402
from becca_cpp.gym import ARM_REACH_ID, ArmReachEnv, register_envs  # noqa: E402


def action_of(env, command):
    """The Discrete action whose command row equals ``command``."""
    rows = np.flatnonzero((env.commands == np.asarray(command, dtype=bool)).all(axis=1))
    assert rows.size == 1
    return int(rows[0])


def test_registered_env_passes_the_gymnasium_checker_without_warnings():
    env = gymnasium.make(ARM_REACH_ID, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)


def test_raw_env_passes_the_gymnasium_checker():
    check_env(ArmReachEnv(task="B"), skip_render_check=True)


def test_registered_env_has_a_200_step_time_limit_and_never_terminates():
    env = gymnasium.make(ARM_REACH_ID)
    env.reset(seed=0)
    for t in range(200):
        _, _, terminated, truncated, _ = env.step(0)
        assert not terminated
        assert truncated == (t == 199)


def test_register_is_idempotent():
    register_envs()
    register_envs()
    assert gymnasium.spec(ARM_REACH_ID).max_episode_steps == 200


def test_registered_id_points_at_the_arm_package():
    spec = gymnasium.spec(ARM_REACH_ID)
    assert spec.entry_point == "becca_cpp.arm.gym_env:ArmReachEnv"
    assert spec.vector_entry_point == "becca_cpp.arm.gym_vector_env:ArmReachVectorEnv"


def test_moved_modules_fail_naming_their_new_place():
    with pytest.raises(ImportError, match=r"becca_cpp\.gym\.arm_reach moved to becca_cpp\.arm\.gym_env"):
        from becca_cpp.gym import arm_reach  # noqa: F401
    with pytest.raises(ImportError, match=r"becca_cpp\.gym\.arm_reach_vector moved to becca_cpp\.arm\.gym_vector_env"):
        from becca_cpp.gym import arm_reach_vector  # noqa: F401


def test_make_with_module_prefix_imports_the_package_itself():
    # gymnasium 1.x has no plugin entry points; "module:id" imports the module first.
    code = ("import gymnasium; e = gymnasium.make('becca_cpp.gym:becca_cpp/ArmReach-v0'); "
            "print(e.observation_space, e.action_space)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ),
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["MultiBinary(246)", "Discrete(17)"]


def test_spaces_are_the_agents_state_and_command_set():
    env = ArmReachEnv()
    assert env.observation_space == gymnasium.spaces.MultiBinary(246)
    assert env.action_space == gymnasium.spaces.Discrete(17)
    np.testing.assert_array_equal(env.commands, bc.single_bit_commands(env.world.command_mask))
    obs, _ = env.reset(seed=3)
    assert obs.dtype == np.int8 and obs.shape == (246,)
    np.testing.assert_array_equal(obs.astype(bool), env.world.state)


def test_observation_command_bits_show_the_action_taken():
    env = ArmReachEnv()
    env.reset(seed=0)
    obs, *_ = env.step(5)
    np.testing.assert_array_equal(obs.astype(bool) & env.world.command_mask, env.commands[5])


def test_same_seed_same_trajectory_other_seed_other_start():
    def trajectory(seed):
        env = ArmReachEnv()
        first, _ = env.reset(seed=seed)
        observations = [first] + [env.step(a)[0] for a in (1, 5, 9, 13, 0)]
        second, _ = env.reset()  # unseeded: continues the seeded generator
        return np.array(observations), second

    a, a_next = trajectory(7)
    b, b_next = trajectory(7)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a_next, b_next)
    env = ArmReachEnv()
    joints = []
    for seed in (7, 8):
        env.reset(seed=seed)
        joints.append(env.world.joint_angles)
    assert not np.allclose(joints[0], joints[1])


def test_task_option_and_set_task_switch_the_targets():
    env = ArmReachEnv(task="B")
    _, info = env.reset(seed=0)
    assert tuple(info["target"]) == pytest.approx(bc.SUBTASK_B[0])
    env.unwrapped.set_task("A")
    _, _, _, _, info = env.step(0)
    assert tuple(info["target"]) == pytest.approx(bc.SUBTASK_A[0])
    _, info = env.reset(seed=0, options={"task": [(0.05, 0.3)]})
    assert env.task == ((0.05, 0.3),)
    assert tuple(info["target"]) == pytest.approx((0.05, 0.3))
    with pytest.raises(ValueError, match="task"):
        env.set_task("C")


def test_oracle_earns_reward_exactly_when_the_target_is_reached():
    env = gymnasium.make(ARM_REACH_ID)
    obs, _ = env.reset(seed=0)
    oracle = OracleAgent(env.unwrapped.world)
    rewards, reached = [], []
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(action_of(env.unwrapped, oracle.step(obs.astype(bool))))
        rewards.append(reward)
        reached.append(info["target_reached"])
        assert info["target_reached"] == info["reached"]
        assert info["distance"] < env.unwrapped.world.params.reach_tolerance or reward == 0.0
    assert np.array_equal(np.array(rewards) == 1.0, np.array(reached))
    assert sum(rewards) >= 5  # the oracle reaches a target every ~4 movements (measured: 50 in 200)
    assert set(rewards) <= {0.0, 1.0}


def test_max_episode_steps_in_the_class_truncates():
    env = ArmReachEnv(max_episode_steps=3)
    env.reset(seed=0)
    assert [env.step(0)[3] for _ in range(3)] == [False, False, True]
    with pytest.raises(ValueError, match="max_episode_steps"):
        ArmReachEnv(max_episode_steps=0)


def test_render_returns_an_rgb_image():
    env = ArmReachEnv(render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.std() > 0  # not a blank canvas
    with pytest.raises(ValueError, match="render_mode"):
        ArmReachEnv(render_mode="human")


def test_bad_action_and_step_before_reset_are_errors():
    env = ArmReachEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(17)
