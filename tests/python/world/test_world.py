"""Specification of bc.ArmWorld from Python: the state layout, the encoding (checked against a
small pure-Python model of it), commands, the task, parameters, errors and determinism."""

import math

import numpy as np
import pytest

import becca_cpp as bc

TABLE_I = [
    ("command_shoulder_flexion", 4), ("command_shoulder_extension", 4),
    ("command_elbow_flexion", 4), ("command_elbow_extension", 4),
    ("target_x", 10), ("target_y", 10), ("target_radial_error", 10),
    ("target_angular_error", 8), ("target_angular_error_fine", 36),
    ("shoulder_coarse", 11), ("elbow_coarse", 13), ("shoulder_fine", 55), ("elbow_fine", 65),
    ("shoulder_velocity", 6), ("elbow_velocity", 6),
]


def babble(world, n, seed):
    """n random movements; yields (command16, state, info)."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        command = rng.random(16) < 0.15
        state = world.step(command)
        yield command, state, world.info


def inverse_kinematics(params, point):
    """Joint angles (elbow flexed) that put the hand on point, from the documented conventions."""
    dx, dy = np.asarray(point, float) - np.asarray(params.shoulder_position)
    l1, l2 = params.upper_arm_length, params.forearm_length
    elbow = math.acos((dx * dx + dy * dy - l1 * l1 - l2 * l2) / (2 * l1 * l2))
    shoulder = math.atan2(dy, dx) - math.atan2(l2 * math.sin(elbow), l1 + l2 * math.cos(elbow))
    return np.array([shoulder, elbow])


def expected_bin(edges, value):
    """The documented binning: bin i is [edges[i], edges[i+1]); outside values go to the ends."""
    n = len(edges) - 1
    return int(np.clip(np.searchsorted(edges, value, side="right") - 1, 0, n - 1))


def model_state(world, command, info):
    """The state a pure-Python reading of docs/world.md predicts for this info."""
    error = np.asarray(info["target"]) - np.asarray(info["hand"])
    direction = math.atan2(error[1], error[0]) % (2 * math.pi)
    values = {
        "target_x": info["target"][0], "target_y": info["target"][1],
        "target_radial_error": info["distance"],
        "target_angular_error": direction, "target_angular_error_fine": direction,
        "shoulder_coarse": info["joint_angles"][0], "shoulder_fine": info["joint_angles"][0],
        "elbow_coarse": info["joint_angles"][1], "elbow_fine": info["joint_angles"][1],
        "shoulder_velocity": info["joint_velocities"][0], "elbow_velocity": info["joint_velocities"][1],
    }
    state = np.zeros(world.n_bits, bool)
    state[:16] = command
    for group in world.layout():
        if group["kind"] == "sensor":
            state[group["start"] + expected_bin(group["edges"], values[group["name"]])] = True
    return state


def test_layout_follows_table_i():
    world = bc.ArmWorld(seed=0)
    layout = world.layout()
    assert [(g["name"], g["stop"] - g["start"]) for g in layout] == TABLE_I
    assert world.n_bits == 246 == layout[-1]["stop"]
    for before, after in zip(layout, layout[1:]):
        assert before["stop"] == after["start"]
    for g in layout:
        assert world.group(g["name"]) == slice(g["start"], g["stop"], 1)
        if g["kind"] == "sensor":
            assert len(g["edges"]) == g["stop"] - g["start"] + 1
            assert np.all(np.diff(g["edges"]) > 0)
            assert g["unit"] in ("m", "rad", "rad/s")
        else:
            assert g["step_sizes"] == pytest.approx(list(world.step_sizes))
    with pytest.raises(KeyError):
        world.group("elbow_medium")


def test_masks():
    world = bc.ArmWorld(seed=0)
    assert world.command_mask.dtype == bool and world.command_mask.shape == (246,)
    assert np.flatnonzero(world.command_mask).tolist() == list(range(16))
    goal = world.goal_mask()
    assert np.flatnonzero(goal).tolist() == [world.group("target_radial_error").start]


def test_states_match_a_python_model_of_the_encoding():
    world = bc.ArmWorld(seed=1)
    state = world.reset()
    np.testing.assert_array_equal(state, model_state(world, np.zeros(16, bool), world.info))
    for command, state, info in babble(world, 300, seed=2):
        assert state.dtype == bool and state.shape == (246,)
        np.testing.assert_array_equal(state, model_state(world, command, info))


def test_every_sensor_group_is_one_hot():
    world = bc.ArmWorld(seed=3)
    for _, state, _ in babble(world, 200, seed=4):
        for g in world.layout():
            if g["kind"] == "sensor":
                assert state[world.group(g["name"])].sum() == 1, g["name"]


def test_known_posture_gives_known_bins():
    world = bc.ArmWorld(seed=0)
    world.set_joint_state(np.radians([45.0, 91.0]))
    state = world.sense()
    hot = lambda name: int(np.flatnonzero(state[world.group(name)])[0])  # noqa: E731
    # shoulder range [-20, 90] deg, elbow [20, 150] deg; 10 deg coarse, 2 deg fine
    assert (hot("shoulder_coarse"), hot("shoulder_fine")) == (6, 32)
    assert (hot("elbow_coarse"), hot("elbow_fine")) == (7, 35)
    assert (hot("shoulder_velocity"), hot("elbow_velocity")) == (3, 3)
    assert (hot("target_x"), hot("target_y")) == (4, 2)  # target (0, 0.15)


def test_command_bits_move_the_equilibrium():
    world = bc.ArmWorld(seed=0)
    sizes = world.step_sizes
    np.testing.assert_allclose(sizes, np.radians([2.5, 5, 10, 20]))
    eq0 = world.info["equilibrium"]
    command = np.zeros(16, bool)
    command[[0, 3]] = True      # shoulder flexion 2.5 + 20 deg
    command[[12, 13]] = True    # elbow extension 2.5 + 5 deg
    state = world.step(command)
    np.testing.assert_array_equal(state[:16], command)
    np.testing.assert_allclose(world.info["equilibrium"] - eq0, [sizes[0] + sizes[3], -(sizes[0] + sizes[1])])
    # Flexion and extension together net out.
    eq1 = world.info["equilibrium"]
    command = np.zeros(246, bool)
    command[[2, 6]] = True
    world.step(command)
    np.testing.assert_allclose(world.info["equilibrium"], eq1)


def test_bad_commands_raise_value_error():
    world = bc.ArmWorld(seed=0)
    with pytest.raises(ValueError, match="command"):
        world.step(np.zeros(100, bool))
    bad = np.zeros(246, bool)
    bad[100] = True
    with pytest.raises(ValueError, match="bit 100"):
        world.step(bad)
    with pytest.raises(ValueError):
        world.step(np.full(16, 2))
    with pytest.raises(ValueError):
        world.step("up")


@pytest.mark.parametrize("params, name", [
    (dict(upper_arm_mass=-1.0), "upper_arm_mass"),
    (dict(forearm_inertia=0.0), "forearm_inertia"),
    (dict(upper_arm_length=float("nan")), "upper_arm_length"),
    (dict(elbow_range=(2.0, 1.0)), "elbow_range"),
    (dict(stiffness=[[1.0, 2.0, 3.0]]), "stiffness"),
    (dict(step_sizes=[0.1, 0.2]), "step_sizes"),
    (dict(transition_time=5.0), "transition_time"),
    (dict(reach_tolerance=0.05), "radial_error_edges"),
    (dict(joint_limits_enabled="yes"), "joint_limits_enabled"),
    (dict(elbow_flexibility=1.0), "elbow_flexibility"),
])
def test_bad_parameters_raise_value_error_naming_them(params, name):
    with pytest.raises(ValueError, match=name):
        bc.ArmWorld(seed=0, **params)


def test_parameters_from_keywords_and_arm_params():
    world = bc.ArmWorld(seed=0, movement_time=0.3, stiffness=np.eye(2) * 20)
    assert world.params.movement_time == 0.3
    np.testing.assert_array_equal(world.params.stiffness, np.eye(2) * 20)
    params = bc.ArmParams(elbow_range=bc.JointRange(0.5, 2.5), posture_noise=0.0)
    params.forearm_mass = 1.6
    world = bc.ArmWorld(seed=0, params=params, upper_arm_mass=2.0)
    p = world.params
    assert (p.forearm_mass, p.upper_arm_mass, tuple(p.elbow_range)) == (1.6, 2.0, (0.5, 2.5))
    np.testing.assert_allclose(world.info["joint_angles"], p.rest_posture)  # no posture noise
    defaults = bc.ArmParams()
    assert (defaults.upper_arm_length, defaults.forearm_length) == (0.33, 0.34)
    assert (defaults.upper_arm_mass, defaults.forearm_mass) == (1.93, 1.52)
    np.testing.assert_array_equal(defaults.damping, [[2.3, 0.9], [0.9, 2.4]])
    assert set(bc.ArmParams.field_names()) == set(defaults.to_dict())


def test_same_seed_gives_identical_runs_and_different_seeds_differ():
    a, b, c = bc.ArmWorld(seed=7), bc.ArmWorld(seed=7), bc.ArmWorld(seed=8)
    np.testing.assert_array_equal(a.state, b.state)
    assert not np.array_equal(a.info["joint_angles"], c.info["joint_angles"])
    runs = [[s for _, s, _ in babble(w, 100, seed=9)] for w in (a, b)]
    np.testing.assert_array_equal(runs[0], runs[1])
    first = a.reset(seed=7)
    np.testing.assert_array_equal(first, bc.ArmWorld(seed=7).state)
    np.testing.assert_array_equal([s for _, s, _ in babble(a, 100, seed=9)], runs[0])


@pytest.mark.parametrize("task", [bc.SUBTASK_A, bc.SUBTASK_B])
def test_targets_switch_when_the_hand_ends_within_4_cm(task):
    world = bc.ArmWorld(seed=0)
    world.set_task(task)
    assert world.task == tuple(tuple(t) for t in task)
    goal = world.goal_mask()
    for lap in range(2):
        for i, target in enumerate(task):
            assert world.target_index == i
            far = task[(i + 1) % len(task)]
            world.set_joint_state(inverse_kinematics(world.params, far))
            state = world.step()
            assert not world.info["reached"] and not state[goal].any()
            assert world.target_index == i
            world.set_joint_state(inverse_kinematics(world.params, np.add(target, [-0.03, 0.01])))
            state = world.step()
            info = world.info
            assert info["reached"] and state[goal].all()
            assert tuple(info["target"]) == tuple(target) and info["target_index"] == i
            assert info["distance"] == pytest.approx(math.hypot(0.03, 0.01), abs=1e-3)
            assert world.target_index == (i + 1) % len(task)


def test_subtask_constants():
    assert bc.SUBTASK_A == ((0.0, 0.15), (0.0, 0.45))
    assert bc.SUBTASK_B == ((0.10, 0.15), (0.10, 0.45))


def test_bad_tasks_raise_value_error():
    world = bc.ArmWorld(seed=0)
    with pytest.raises(ValueError):
        world.set_task([])
    with pytest.raises(ValueError):
        world.set_task([(0.0, float("inf"))])
    with pytest.raises(ValueError):
        world.set_task([1.0, 2.0, 3.0])


def test_info_is_consistent_with_the_geometry():
    world = bc.ArmWorld(seed=5)
    p = world.params
    for _, _, info in babble(world, 50, seed=6):
        s, e = info["joint_angles"]
        hand = (np.asarray(p.shoulder_position)
                + p.upper_arm_length * np.array([math.cos(s), math.sin(s)])
                + p.forearm_length * np.array([math.cos(s + e), math.sin(s + e)]))
        np.testing.assert_allclose(info["hand"], hand, atol=1e-12)
        assert info["distance"] == pytest.approx(np.linalg.norm(info["target"] - info["hand"]))
        assert p.shoulder_range.lower - 0.01 <= s <= p.shoulder_range.upper + 0.01
        assert p.elbow_range.lower - 0.01 <= e <= p.elbow_range.upper + 0.01
    assert info["iteration"] == 50


def test_energy_is_conserved_without_control():
    world = bc.ArmWorld(seed=0, stiffness=np.zeros((2, 2)), damping=np.zeros((2, 2)), joint_limits_enabled=False)
    world.set_joint_state([0.3, 1.0], [-1.5, 2.5])
    e0 = world.kinetic_energy()
    energies = []
    for _ in range(100):  # 10 s
        world.simulate_steps(100)
        energies.append(world.kinetic_energy())
    assert np.max(np.abs(np.array(energies) / e0 - 1)) < 1e-3


def test_blow_up_raises_simulation_error():
    assert issubclass(bc.SimulationError, RuntimeError)
    world = bc.ArmWorld(seed=0, stiffness=np.eye(2) * 5e4, damping=np.zeros((2, 2)), time_step=0.01,
                        joint_limits_enabled=False)
    command = np.zeros(16, bool)
    command[[3, 11]] = True
    with pytest.raises(bc.SimulationError, match="blew up"):
        for _ in range(50):
            world.step(command)
    with pytest.raises(bc.SimulationError):
        world.step()
    world.reset()
    world.sense()


def test_save_arm_figure_writes_a_png_atomically(tmp_path):
    drawing = pytest.importorskip("becca_cpp.arm.drawing")
    world = bc.ArmWorld(seed=0)
    hands = [world.info["hand"]] + [info["hand"] for _, _, info in babble(world, 5, seed=1)]
    out = tmp_path / "arm.png"
    assert drawing.save_arm_figure(out, world, target=world.info["target"], hand_path=np.array(hands)) == str(out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["arm.png"]  # no temporary left behind
    params = bc.ArmParams()
    ax = drawing.draw_arm(params, [0.5, 1.5], target=(0.0, 0.45))
    # Some drawn line ends at the hand the documented kinematics give for that posture.
    hand = (np.asarray(params.shoulder_position) + 0.33 * np.array([math.cos(0.5), math.sin(0.5)])
            + 0.34 * np.array([math.cos(2.0), math.sin(2.0)]))
    ends = [np.array([line.get_xdata()[-1], line.get_ydata()[-1]]) for line in ax.lines]
    assert any(np.allclose(end, hand) for end in ends)
    with pytest.raises(ValueError):
        drawing.draw_arm(params, [0.5])
    with pytest.raises(ValueError):
        drawing.draw_arm("arm", [0.5, 1.0])
