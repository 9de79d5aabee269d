"""ArmReachVectorEnv (n arms in one C++ call) and its stable-baselines3 adapter."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import becca_cpp as bc  # noqa: E402
from becca_cpp.gym import ARM_REACH_ID, ArmReachEnv, ArmReachVectorEnv  # noqa: E402


def test_each_arm_steps_exactly_as_its_own_ArmReachEnv():
    seeds = [4, 0, 9]
    vector = ArmReachVectorEnv(3)
    obs, _ = vector.reset(seed=seeds)
    singles = [ArmReachEnv() for _ in seeds]
    for env, seed in zip(singles, seeds):
        env.reset(seed=0)
        env.world.reset(seed=seed)
    rng = np.random.default_rng(0)
    for _ in range(60):
        actions = rng.integers(0, 17, size=3)
        obs, rewards, terminations, truncations, infos = vector.step(actions)
        for i, env in enumerate(singles):
            o, r, te, tr, info = env.step(int(actions[i]))
            np.testing.assert_array_equal(obs[i], o)
            assert rewards[i] == r and terminations[i] == te and truncations[i] == tr
            np.testing.assert_array_equal(infos["hand"][i], info["hand"])
            assert infos["reached"][i] == info["reached"]


def test_observations_and_spaces_match_the_single_env():
    vector = ArmReachVectorEnv(2)
    obs, _ = vector.reset(seed=1)
    assert obs.shape == (2, 246) and obs.dtype == np.int8
    assert vector.single_observation_space == ArmReachEnv().observation_space
    assert vector.single_action_space == gymnasium.spaces.Discrete(17)
    assert vector.observation_space.contains(obs)


def test_reset_with_an_int_seed_is_reproducible():
    a, b = ArmReachVectorEnv(3), ArmReachVectorEnv(3)
    np.testing.assert_array_equal(a.reset(seed=7)[0], b.reset(seed=7)[0])
    np.testing.assert_array_equal(a.step(np.arange(3))[0], b.step(np.arange(3))[0])


def test_truncated_arms_reset_in_the_same_step_and_report_their_last_observation():
    vector = ArmReachVectorEnv(2, max_episode_steps=3)
    vector.reset(seed=0)
    for _ in range(2):
        _, _, _, truncations, infos = vector.step(np.array([1, 2]))
        assert not truncations.any() and "final_obs" not in infos
    last_iteration = vector.batch.info["iteration"].copy() + 1
    obs, _, _, truncations, infos = vector.step(np.array([1, 2]))
    assert truncations.all()
    assert infos["_final_obs"].all() and infos["final_obs"][0].shape == (246,)
    np.testing.assert_array_equal(infos["final_info"]["iteration"], last_iteration)
    np.testing.assert_array_equal(vector.batch.info["iteration"], [0, 0])  # reset in this step
    np.testing.assert_array_equal(obs[:, :16], 0)  # a fresh state carries no command


def test_make_vec_builds_the_vector_env_from_the_registered_id():
    env = gymnasium.make_vec(ARM_REACH_ID, num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(env.unwrapped, ArmReachVectorEnv) and env.num_envs == 2


def test_bad_actions_and_sizes_raise_valueerror():
    vector = ArmReachVectorEnv(2)
    with pytest.raises(RuntimeError, match="reset"):
        vector.step(np.array([0, 0]))
    vector.reset(seed=0)
    for bad in (np.array([0]), np.array([0, 17]), np.array([0.0, 1.0]), np.array([-1, 0])):
        with pytest.raises(ValueError, match="actions"):
            vector.step(bad)
    with pytest.raises(ValueError, match="num_envs"):
        ArmReachVectorEnv(0)
    with pytest.raises(ValueError, match="seed"):
        vector.reset(seed=[1, 2, 3])


def test_set_task_switches_every_arm_or_one():
    vector = ArmReachVectorEnv(2)
    vector.reset(seed=0)
    vector.set_task("B")
    vector.step(np.array([0, 0]))
    np.testing.assert_allclose(vector.batch.info["target"], [bc.SUBTASK_B[0]] * 2)
    vector.set_task("A", arm=1)
    vector.step(np.array([0, 0]))
    np.testing.assert_allclose(vector.batch.info["target"][1], bc.SUBTASK_A[0])


def test_the_sb3_adapter_gives_the_same_dqn_run_as_sb3_over_ArmReachEnv():
    sb3 = pytest.importorskip("stable_baselines3")
    pytest.importorskip("torch")
    from stable_baselines3.common.callbacks import BaseCallback

    from becca_cpp.gym import sb3_vec_env

    class WorldSeedReset(gymnasium.Wrapper):
        """The former deep_rl path: ArmReachEnv whose world is reset with the world seed."""

        def reset(self, *, seed=None, options=None):
            _, info = self.env.reset(seed=3, options=options)
            return self.env.unwrapped.world.reset(seed=3).astype(np.int8), info

    class Log(BaseCallback):
        def __init__(self):
            super().__init__()
            self.hands = []

        def _on_step(self):
            self.hands.append(np.asarray(self.locals["infos"][0]["hand"]).copy())
            return True

    params = dict(learning_starts=300, buffer_size=1000, train_freq=4, target_update_interval=100,
                  exploration_fraction=0.5, learning_rate=1e-3)
    runs = []
    for env in (WorldSeedReset(ArmReachEnv()), sb3_vec_env(ArmReachVectorEnv(1), world_seeds=[3])):
        log = Log()
        model = sb3.DQN("MlpPolicy", env, seed=11, device="cpu", verbose=0, **params)
        model.learn(total_timesteps=600, callback=log)
        runs.append(np.array(log.hands))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_a_reset_arms_infos_are_its_reset_info_as_in_gymnasium():
    vector = ArmReachVectorEnv(2, max_episode_steps=2)
    vector.reset(seed=0)
    vector.step(np.array([1, 2]))
    _, _, _, truncations, infos = vector.step(np.array([1, 2]))
    assert truncations.all()
    np.testing.assert_array_equal(infos["iteration"], [0, 0])  # the new episodes'
    np.testing.assert_array_equal(infos["final_info"]["iteration"], [2, 2])  # the last step's
    assert not infos["reached"].any() and not infos["target_reached"].any()


@pytest.mark.parametrize("seed", ["12", [1.9, 2.9], 1.5, True, [True, False]])
def test_reset_refuses_seeds_that_are_not_ints(seed):
    # A str used to be split into digits, floats truncated.
    with pytest.raises(TypeError, match="seed"):
        ArmReachVectorEnv(2).reset(seed=seed)


def test_num_envs_is_bounded():
    with pytest.raises(ValueError, match="num_envs"):
        ArmReachVectorEnv(10 ** 9)
