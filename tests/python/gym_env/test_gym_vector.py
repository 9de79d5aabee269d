"""The arm in vectorised Gymnasium environments whose workers are separate processes."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium", reason='needs the optional extra: pip install ".[gym]"')

MODULE_ID = "becca_cpp.gym:becca_cpp/ArmReach-v0"


def test_async_vector_env_with_the_module_prefixed_id_steps_in_spawned_workers():
    # "spawn": the workers start a fresh interpreter, so the id must register itself there
    # (what SB3's SubprocVecEnv does with forkserver); the "module:id" form imports becca_cpp.gym.
    envs = gymnasium.make_vec(MODULE_ID, num_envs=2, vectorization_mode="async",
                              vector_kwargs={"context": "spawn"})
    try:
        observations, _ = envs.reset(seed=[0, 1])
        assert observations.shape == (2, 246)
        for _ in range(5):
            observations, rewards, terminated, truncated, _ = envs.step(envs.action_space.sample())
        assert observations.shape == (2, 246) and rewards.shape == (2,)
        assert not terminated.any()
    finally:
        envs.close()


def test_async_vector_env_matches_two_single_envs():
    envs = gymnasium.make_vec(MODULE_ID, num_envs=2, vectorization_mode="async")
    singles = [gymnasium.make(MODULE_ID) for _ in range(2)]
    try:
        vector_obs, _ = envs.reset(seed=[3, 4])
        single_obs = [env.reset(seed=s)[0] for env, s in zip(singles, (3, 4))]
        np.testing.assert_array_equal(vector_obs, np.stack(single_obs))
        actions = np.array([5, 9])
        vector_obs = envs.step(actions)[0]
        single_obs = [env.step(int(a))[0] for env, a in zip(singles, actions)]
        np.testing.assert_array_equal(vector_obs, np.stack(single_obs))
    finally:
        envs.close()
        for env in singles:
            env.close()


def test_sb3_subproc_vec_env_with_the_module_prefixed_id():
    pytest.importorskip("stable_baselines3", reason='needs the rl extra: pip install ".[rl]"')
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # SubprocVecEnv's workers call gymnasium.make(id) themselves (forkserver: no import of the
    # parent's is inherited); the plain id "becca_cpp/ArmReach-v0" is unknown there.
    envs = make_vec_env(MODULE_ID, n_envs=2, vec_env_cls=SubprocVecEnv, seed=0)
    try:
        assert envs.reset().shape == (2, 246)
        observations, rewards, _, _ = envs.step(np.array([1, 2]))
        assert observations.shape == (2, 246) and rewards.shape == (2,)
    finally:
        envs.close()
