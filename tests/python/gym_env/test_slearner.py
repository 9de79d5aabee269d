"""bc.SLearner: stable-baselines3's calls on the default agent (learn, predict, save, load)."""
import zipfile

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import becca_cpp as bc  # noqa: E402
from becca_cpp.gym import GymWorld, SLearner  # noqa: E402

CARTPOLE = dict(bins=10, low=[-2.4, -3, -0.21, -3], high=[2.4, 3, 0.21, 3])


def frozen_lake():
    return gymnasium.make("FrozenLake-v1", is_slippery=False)


def test_top_level_name_is_the_gym_class():
    assert bc.SLearner is SLearner


def test_learn_counts_steps_and_episodes():
    learner = SLearner("CartPole-v1", seed=3, **CARTPOLE)
    assert learner.learn(600) is learner
    assert learner.num_timesteps == 600
    assert learner.agent.steps == 600
    assert learner.episode_lengths and all(n >= 1 for n in learner.episode_lengths)
    # CartPole pays 1 a step: an episode's return is its length.
    assert learner.episode_returns == [float(n) for n in learner.episode_lengths]
    # A reset step takes no action, so the episodes' steps and the resets add up to the steps.
    assert sum(learner.episode_lengths) <= 600
    learner.learn(100)
    assert learner.num_timesteps == 700


def test_learning_is_seeded():
    a = SLearner(frozen_lake(), seed=1).learn(800)
    b = SLearner(frozen_lake(), seed=1).learn(800)
    assert a.episode_returns == b.episode_returns and a.episode_lengths == b.episode_lengths


def test_callback_returning_false_stops_learn():
    learner = SLearner(frozen_lake(), seed=0)
    seen = []

    def stop_at_50(model):
        seen.append(model.num_timesteps)
        return model.num_timesteps < 50

    learner.learn(1000, callback=stop_at_50)
    assert learner.num_timesteps == 50 and seen == list(range(1, 51))


def test_predict_gives_actions_of_the_space_and_leaves_the_agent_as_it_was():
    learner = SLearner(frozen_lake(), seed=2).learn(2000)
    before = learner.agent.to_bytes()
    env = frozen_lake()
    obs, _ = env.reset(seed=0)
    start = True
    for _ in range(30):
        action, hidden = learner.predict(obs, episode_start=start)
        assert hidden is None and env.action_space.contains(action)
        obs, _, terminated, truncated, _ = env.step(action)
        start = terminated or truncated
        if start:
            obs, _ = env.reset()
    assert learner.agent.to_bytes() == before


def actions(learner, n=40):
    env = frozen_lake()
    obs, _ = env.reset(seed=5)
    out, start = [], True
    for _ in range(n):
        action, _ = learner.predict(obs, episode_start=start, deterministic=True)
        out.append(int(action))
        obs, _, terminated, truncated, _ = env.step(action)
        start = terminated or truncated
        if start:
            obs, _ = env.reset()
    return out


def test_save_and_load_predict_the_same(tmp_path):
    learner = SLearner(frozen_lake(), seed=4).learn(3000)
    path = tmp_path / "lake.zip"
    learner.save(path)
    loaded = SLearner.load(path, env=frozen_lake())
    assert loaded.num_timesteps == 3000
    assert loaded.episode_returns == learner.episode_returns
    # The loaded learner acts as the one that was saved (a lost or untrained agent would not).
    assert actions(loaded) == actions(learner)
    assert loaded.agent.n_bits == learner.agent.n_bits
    # Made from an id, the environment comes back from the file alone.
    by_id = SLearner("CartPole-v1", seed=0, **CARTPOLE).learn(200)
    by_id.save(tmp_path / "pole.zip")
    again = SLearner.load(tmp_path / "pole.zip")
    assert again.world.n_bits == by_id.world.n_bits and again.num_timesteps == 200
    again.learn(50)  # a loaded learner continues learning
    assert again.num_timesteps == 250


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="unknown keyword"):
        SLearner(frozen_lake(), binz=3)
    with pytest.raises(ValueError, match="not a GymWorld"):
        SLearner(GymWorld(frozen_lake()))
    with pytest.raises(ValueError, match="seed"):
        SLearner(frozen_lake(), seed=-1)
    learner = SLearner(frozen_lake())
    with pytest.raises(ValueError, match="total_timesteps"):
        learner.learn(-1)
    with pytest.raises(ValueError, match="callback"):
        learner.learn(10, callback=42)


def test_hostile_files_are_refused(tmp_path):
    learner = SLearner(frozen_lake(), seed=0).learn(100)
    good = tmp_path / "good.zip"
    learner.save(good)
    not_zip = tmp_path / "junk.zip"
    not_zip.write_bytes(b"not a zip at all")
    with pytest.raises(ValueError, match="not an SLearner file"):
        SLearner.load(not_zip, env=frozen_lake())
    truncated = tmp_path / "cut.zip"
    truncated.write_bytes(good.read_bytes()[:200])
    with pytest.raises(ValueError):
        SLearner.load(truncated, env=frozen_lake())
    with zipfile.ZipFile(good) as archive:
        meta, agent = archive.read("slearner.json"), archive.read("agent.becca")

    def write(name, members):
        path = tmp_path / name
        with zipfile.ZipFile(path, "w") as archive:
            for member, data in members.items():
                archive.writestr(member, data)
        return path

    with pytest.raises(ValueError, match="members"):
        SLearner.load(write("extra.zip", {"slearner.json": meta, "agent.becca": agent, "x": b""}), env=frozen_lake())
    with pytest.raises(ValueError, match="version"):
        SLearner.load(write("v9.zip", {"slearner.json": meta.replace(b'"version": 1', b'"version": 9'),
                                       "agent.becca": agent}), env=frozen_lake())
    with pytest.raises(ValueError, match="num_timesteps"):
        SLearner.load(write("neg.zip", {"slearner.json": meta.replace(b'"num_timesteps": 100', b'"num_timesteps": -1'),
                                        "agent.becca": agent}), env=frozen_lake())
    with pytest.raises(ValueError):
        SLearner.load(write("agent.zip", {"slearner.json": meta, "agent.becca": agent[:-10]}), env=frozen_lake())
    # The agent of another environment is refused.
    with pytest.raises(ValueError, match="not the environment it learned"):
        SLearner.load(good, env=gymnasium.make("CliffWalking-v1"))


@pytest.mark.parametrize("hazards", ["terminated", ("below", -50), [("below", -50.0), "negative"]])
def test_every_form_of_hazards_saves_and_loads(tmp_path, hazards):
    learner = SLearner("CliffWalking-v1", seed=0, hazards=hazards).learn(300)
    learner.save(tmp_path / "cliff.zip")
    loaded = SLearner.load(tmp_path / "cliff.zip")
    assert loaded.world.hazards == learner.world.hazards
    assert np.array_equal(loaded.world.hazard_mask(), learner.world.hazard_mask())


def test_a_saved_id_naming_a_module_is_refused(tmp_path):
    learner = SLearner(frozen_lake(), seed=0).learn(10)
    learner.save(tmp_path / "a.zip")
    with zipfile.ZipFile(tmp_path / "a.zip") as archive:
        meta, agent = archive.read("slearner.json"), archive.read("agent.becca")
    for env_id, match in (("json:Nope-v0", "names a module"), ("Nope-v0", "cannot make its environment")):
        path = tmp_path / f"{match[:5]}.zip"
        with zipfile.ZipFile(path, "w") as archive:
            archive.writestr("slearner.json", meta.replace(b'"FrozenLake-v1"', f'"{env_id}"'.encode()))
            archive.writestr("agent.becca", agent)
        with pytest.raises(ValueError, match=match):
            SLearner.load(path)


def test_predict_balances_cartpole_after_learning_it():
    # CartPole pays 1 every step, so every learned state has the "positive" reward bit; predict
    # sets it (it was set in most learned states), and the learned sequences match. Without it
    # predict acted at random (17 steps on seed 10 before the mend; random: about 22).
    learner = SLearner("CartPole-v1", seed=10, goal=None, hazards=("terminated",), **CARTPOLE).learn(20_000)
    assert learner.reward_bit_steps > 19_000 and learner.reward_bit_counts.tolist() == [learner.reward_bit_steps]
    env = gymnasium.make("CartPole-v1")
    lengths = []
    for episode in range(3):
        obs, _ = env.reset(seed=episode)
        start, n = True, 0
        while True:
            action, _ = learner.predict(obs, episode_start=start)
            obs, _, terminated, truncated, _ = env.step(action)
            start, n = False, n + 1
            if terminated or truncated:
                break
        lengths.append(n)
    assert np.mean(lengths) > 60, lengths
