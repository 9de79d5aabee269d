"""Type stubs of becca_cpp._core, the compiled module: the S-Learning Engine and the arm World.

Written from the pybind11 bindings (cpp/bindings/); tests/python/test_typing.py checks that
every public name of the compiled module is declared here.
"""
from __future__ import annotations

import collections.abc
import os
import typing

import numpy
import numpy.typing

# A state: a 1-D array (or sequence) of 0/1 of n_bits; bool, integer or float arrays of 0/1.
_StateLike: typing.TypeAlias = numpy.typing.ArrayLike
# Several states: a 2-D array (n, n_bits) or a sequence of states.
_StatesLike: typing.TypeAlias = numpy.typing.ArrayLike
# A goal: a Goal, one mask, or several masks.
_GoalLike: typing.TypeAlias = typing.Union["Goal", numpy.typing.ArrayLike]
_PathLike: typing.TypeAlias = typing.Union[str, "os.PathLike[str]"]
# (x, y) or two angles.
_Vec2Like: typing.TypeAlias = typing.Union[numpy.typing.ArrayLike, typing.Sequence[float]]
# A list of (x, y) targets, m.
_TargetsLike: typing.TypeAlias = typing.Union[numpy.typing.ArrayLike, typing.Sequence[typing.Sequence[float]]]
__all__: list[str] = ['ArmBatch', 'ArmParams', 'ArmWorld', 'Chain', 'Engine', 'Goal', 'JointRange', 'Plan', 'SUBTASK_A', 'SUBTASK_B', 'SequenceInfo', 'SequenceLibrary', 'SimulationError', 'arm_command_increments', 'arm_forward_kinematics', 'arm_hand_positions']
class SequenceInfo:
    """
    Weight and counters of one stored sequence (a snapshot).
    """
    def __repr__(self) -> str:
        ...
    @property
    def failures(self) -> int:
        """
        Times it was weakened.
        """
    @property
    def id(self) -> int:
        """
        The sequence's id.
        """
    @property
    def length(self) -> int:
        """
        Number of states.
        """
    @property
    def successes(self) -> int:
        """
        Times it was reinforced.
        """
    @property
    def uses(self) -> int:
        """
        Times an engine followed it as a plan.
        """
    @property
    def weight(self) -> float:
        """
        Current weight.
        """
class Plan:
    """
    A matching sequence offered as a plan (a snapshot taken by plans()).
    
    steps_to_goal is the index (>= 1) of the first element satisfying the goal; for a
    sequence that does not reach it (reaches_goal False, include_failures=True) it is
    length - 1, the horizon over which the sequence predicts no goal.
    """
    def __repr__(self) -> str:
        ...
    @property
    def failures(self) -> int:
        """
        Times it was weakened.
        """
    @property
    def id(self) -> int:
        """
        Id of the sequence.
        """
    @property
    def length(self) -> int:
        """
        Number of states of the sequence.
        """
    @property
    def next_state(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        Element 1, the state the sequence predicts next (bool array).
        """
    @property
    def reaches_goal(self) -> bool:
        """
        Whether an element after the first satisfies the goal.
        """
    @property
    def steps_to_goal(self) -> int:
        """
        States until the goal (see the class doc).
        """
    @property
    def successes(self) -> int:
        """
        Times it was reinforced.
        """
    @property
    def uses(self) -> int:
        """
        Times it was followed.
        """
    @property
    def weight(self) -> float:
        """
        Weight of the sequence.
        """
class Goal:
    """
    A goal: one or more masks over the state bits; a state satisfies it when any mask is a
    subset of the state (every bit of that mask is set).
    """
    def __init__(self, masks: _StatesLike) -> None:
        """
        Goal(masks): a list of 1-D 0/1 arrays of one length n_bits (1..1024), a 2-D array
        (n_masks, n_bits), or a single 1-D mask. Each mask needs at least one bit set.
        """
    def __getstate__(self) -> numpy.typing.NDArray[numpy.bool_]: ...
    def __setstate__(self, state: numpy.typing.ArrayLike) -> None: ...
    def __len__(self) -> int:
        """
        Number of masks.
        """
    def __repr__(self) -> str:
        ...
    def satisfied(self, state: _StateLike) -> bool:
        """
        Whether any mask is a subset of `state`.
        """
    @property
    def masks(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        The masks as a (n_masks, n_bits) bool array (a copy).
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per mask.
        """
class Chain:
    """
    A chained plan (a snapshot taken by chains()): sequences joined end to start from
    the current state to a goal state. junctions are the last elements of every
    sequence but the final one: the sub-goals the route passes through.
    """
    def __repr__(self) -> str:
        ...
    @property
    def hop_steps(self) -> list[int]:
        """
        Steps each sequence contributes: length - 1, and for the last the index of its goal element.
        """
    @property
    def hops(self) -> int:
        """
        Number of sequences.
        """
    @property
    def ids(self) -> list[int]:
        """
        Ids of the sequences, in order (list of int).
        """
    @property
    def junctions(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        (hops - 1, n_bits) bool array: the sub-goals.
        """
    @property
    def next_state(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        Element 1 of the first sequence (bool array).
        """
    @property
    def reliability(self) -> float:
        """
        Product over the sequences of weight / (weight + 1).
        """
    @property
    def steps_to_goal(self) -> int:
        """
        States until the goal: the sum of hop_steps.
        """
class SequenceLibrary:
    """
    The sequence library of the S-Learning Engine: stored state sequences with weights.
    
    Sequences have 2..max_length states and get ids 0, 1, ... that are never reused.
    The rules are in docs/algorithm.md.
    """
    @staticmethod
    def load(path: _PathLike) -> SequenceLibrary:
        """
        Reads a library saved with save(). Raises ValueError for a damaged or foreign
        file, OSError if it cannot be read or is not a regular file. The file is streamed,
        never read whole, and may have been written at any width that holds its n_bits.
        """
    @staticmethod
    def from_bytes(data: bytes) -> SequenceLibrary:
        """
        A library from bytes made by to_bytes() (or read from a saved file). ValueError if
        they are not a valid library file.
        """
    def to_bytes(self) -> bytes:
        """
        The library as the bytes save() writes (docs/file-formats.md).
        """
    def __getstate__(self) -> bytes: ...
    def __setstate__(self, state: bytes) -> None: ...
    def __contains__(self, id: object) -> bool:
        """
        Whether a sequence with this id is stored.
        """
    def __init__(self, n_bits: int, max_length: int = 5, initial_weight: float = 1.0, reinforce_amount: float = 1.0, weaken_factor: float = 0.5, drop_threshold: float = 0.2, capacity: int = 0) -> None:
        """
        An empty library. Raises ValueError naming a bad parameter.
        
            n_bits: bits per state, 1..1024.
            max_length: longest stored sequence in states, 2..16 (paper: N = 5).
            initial_weight: weight of a new sequence (> 0).
            reinforce_amount: added to the weight on a success or when an identical sequence is added
                again (>= 0).
            weaken_factor: multiplies the weight on a failed prediction, in (0, 1).
            drop_threshold: a weakened sequence whose weight falls below this is removed
                (>= 0, < initial_weight).
            capacity: most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts
                the lowest-weight one (ties: lowest id).
        """
    def __len__(self) -> int:
        """
        Number of stored sequences.
        """
    def __repr__(self) -> str:
        ...
    def add(self, states: _StatesLike) -> int:
        """
        Stores a sequence (a list of 1-D 0/1 arrays or a 2-D array, oldest state first) and
        returns its id. An identical stored sequence is reinforced instead and its id returned.
        Raises ValueError for a bad state or a length outside 2..max_length.
        """
    def clear(self) -> None:
        """
        Removes every sequence (ids are still never reused).
        """
    def ids(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        All ids, ascending (int64 array).
        """
    def info(self, id: int) -> SequenceInfo:
        """
        SequenceInfo (id, length, weight, uses, successes, failures). KeyError if unknown.
        """
    def matching(self, state: _StateLike) -> numpy.typing.NDArray[numpy.int64]:
        """
        Ids (int64 array, ascending) of the sequences whose first element is a subset of `state`.
        """
    def plan_table(self, state: _StateLike, goal: _GoalLike, include_failures: bool = True) -> dict[str, numpy.typing.NDArray[typing.Any]]:
        """
        The plans as a dict of numpy arrays (keys id, steps_to_goal, reaches_goal, weight, length,
        uses, successes, failures), one entry per plan in ascending id order. Note the default
        include_failures=True, unlike plans().
        """
    def chains(self, state: _StateLike, goal: _GoalLike, *, max_hops: int = 3, node_budget: int = 2000, max_chains: int = 8) -> list[Chain]:
        """
        Chained plans from `state` toward `goal` (docs/algorithm.md, "Chained plans").

            Chains join stored sequences: the first starts from the state (its first element is a
            subset of it), each next one starts from the previous one's last element (a junction,
            i.e. a sub-goal), and the last reaches the goal. Best-first search by (steps_to_goal,
            -reliability); reliability = product of weight / (weight + 1). max_hops: most sequences
            per chain (>= 1); node_budget: most expansions (matching queries, the start included;
            >= 1); max_chains: most chains returned (>= 1). Returns a list of Chain, best first.
            A direct plan is a 1-hop chain.
        """
    def plans(self, state: _StateLike, goal: _GoalLike, include_failures: bool = False) -> list[Plan]:
        """
        Plans from `state` toward `goal` (a Goal or its masks): the matching sequences with an
        element after the first that satisfies the goal, as a list of Plan in ascending id order.
        include_failures=True adds the matching sequences that do not reach the goal.
        """
    def reinforce(self, id: int) -> None:
        """
        weight += reinforce_amount, successes += 1. KeyError if unknown.
        """
    def remove(self, id: int) -> None:
        """
        Removes a sequence. KeyError if unknown.
        """
    def save(self, path: _PathLike) -> None:
        """
        Writes the library to `path` atomically (docs/file-formats.md). OSError on failure.
        """
    def sequence(self, id: int) -> numpy.typing.NDArray[numpy.bool_]:
        """
        The states of a sequence as a (length, n_bits) bool array (a copy). KeyError if unknown.
        """
    def weaken(self, id: int) -> bool:
        """
        weight *= weaken_factor, failures += 1; removes the sequence if its weight falls below
        drop_threshold. Returns whether it is still stored. KeyError if unknown.
        """
    def weight(self, id: int) -> float:
        """
        The weight of a sequence. KeyError if unknown.
        """
    @property
    def max_length(self) -> int:
        """
        Longest sequence accepted, in states.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def params(self) -> dict[str, typing.Any]:
        """
        The learning parameters as a dict (keyword arguments of the constructor).
        """
class Engine:
    """
    The S-Learning Engine: watches one state per observe(), stores the sequences that reach
    the goal and learns from the plans the Planner follows (docs/algorithm.md).
    """
    @staticmethod
    def load(path: _PathLike) -> Engine:
        """
        Reads an engine saved with save(). Raises ValueError for a damaged or foreign
        file, OSError if it cannot be read or is not a regular file (streamed; any width
        that holds its n_bits, as SequenceLibrary.load). An agent file (Agent.save) gives
        the agent's engine.
        """
    @staticmethod
    def from_bytes(data: bytes) -> Engine:
        """
        An engine from bytes made by to_bytes() (or read from a saved file). ValueError if
        they are not a valid engine file.
        """
    def to_bytes(self) -> bytes:
        """
        The engine as the bytes save() writes (docs/file-formats.md).
        """
    def __getstate__(self) -> bytes: ...
    def __setstate__(self, state: bytes) -> None: ...
    def __init__(self, n_bits: int, max_length: int = 5, initial_weight: float = 1.0, reinforce_amount: float = 1.0, weaken_factor: float = 0.5, drop_threshold: float = 0.2, capacity: int = 0, record: bool = False, recurrence_threshold: int = 2, candidate_capacity: int = 4096, forget_after: int = 0, max_window: int = 0, record_view: _StateLike | None = None, record_first_view: _StateLike | None = None) -> None:
        """
        An engine with an empty library. Raises ValueError naming a bad parameter.
        
            n_bits: bits per state, 1..1024.
            max_length: longest stored sequence in states, 2..16 (paper: N = 5).
            initial_weight: weight of a new sequence (> 0).
            reinforce_amount: added to the weight on a success or when an identical sequence is added
                again (>= 0).
            weaken_factor: multiplies the weight on a failed prediction, in (0, 1).
            drop_threshold: a weakened sequence whose weight falls below this is removed
                (>= 0, < initial_weight).
            capacity: most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts
                the lowest-weight one (ties: lowest id).
            record: continual recording (off by default): windows of 2..max_length observed states
                that recur are added to the library besides the goal-triggered storage.
            recurrence_threshold: sightings after which a window is added (>= 1; default 2).
            candidate_capacity: most candidate windows tracked (>= 1; default 4096); when full the
                least recently seen is forgotten.
            forget_after: a candidate not seen for more than this many observes is dropped
                (>= 0; 0 = never).
            max_window: longest window recorded, in states (0 = max_length, the default; else 2..16).
            record_view: None (default: windows of whole states) or a bool mask of n_bits: recorded
                windows keep only these bits of each observed state (counted and stored as such).
            record_first_view: mask for a window's first element (default: record_view); it needs
                a bit set. Dropping the command bits there lets a window start after any command.
        """
    def __repr__(self) -> str:
        ...
    def cancel(self) -> None:
        """
        Stops following the current plan, if any, without judging it.
        """
    @property
    def candidate_count(self) -> int:
        """
        Windows currently tracked by continual recording (<= candidate_capacity).
        """
    def chains(self, goal: _GoalLike, *, max_hops: int = 3, node_budget: int = 2000, max_chains: int = 8) -> list[Chain]:
        """
        Chained plans from the last observed state (see SequenceLibrary.chains).
        RuntimeError if nothing has been observed since construction or reset_history().

            Chains join stored sequences: the first starts from the state (its first element is a
            subset of it), each next one starts from the previous one's last element (a junction,
            i.e. a sub-goal), and the last reaches the goal. Best-first search by (steps_to_goal,
            -reliability); reliability = product of weight / (weight + 1). max_hops: most sequences
            per chain (>= 1); node_budget: most expansions (matching queries, the start included;
            >= 1); max_chains: most chains returned (>= 1). Returns a list of Chain, best first.
            A direct plan is a 1-hop chain.
        """
    @property
    def recorded(self) -> int:
        """
        New sequences added to the library by continual recording (duplicates that
        reinforced a stored sequence are not counted).
        """
    @property
    def recording(self) -> dict[str, typing.Any]:
        """
        The recording parameters as a dict (record, recurrence_threshold,
        candidate_capacity, forget_after, max_window).
        """
    @property
    def recording_view(self) -> dict[str, numpy.typing.NDArray[numpy.bool_]] | None:
        """
        None (windows of whole states), or a dict with the bool masks 'first' (a
        recorded window's first element) and 'rest' (its other elements).
        """
    @typing.overload
    def follow(self, plan: Plan) -> None:
        """
        Starts following `plan` (a Plan from plans()), expecting the goal within
        plan.steps_to_goal more states. Replaces any plan being followed, which is then neither
        reinforced nor weakened. KeyError if the sequence is gone; ValueError if its first
        element is not a subset of the current state; RuntimeError if nothing was observed.
        """
    @typing.overload
    def follow(self, plan_id: int, steps_to_goal: int) -> None:
        """
        Starts following sequence `plan_id`, expecting the goal within `steps_to_goal`
        (1..length-1) more states. Errors as for follow(plan); ValueError for bad steps_to_goal.
        """
    def history(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        The last max_length observed states, oldest first, as an (h, n_bits) bool array.
        """
    def observe(self, state: _StateLike, goal: _GoalLike | None) -> str:
        """
        Takes in the newest state and the current goal (a Goal, its masks, or None for no goal)
        and applies the learning rules. Returns the event: 'none', 'stored', 'following',
        'success' or 'failure'. A bad argument raises ValueError and changes nothing.
        """
    def plan_table(self, goal: _GoalLike, include_failures: bool = True) -> dict[str, numpy.typing.NDArray[typing.Any]]:
        """
        The plans from the last observed state as a dict of arrays (see SequenceLibrary.plan_table).
        """
    def plans(self, goal: _GoalLike, include_failures: bool = False) -> list[Plan]:
        """
        The library's plans from the last observed state (see SequenceLibrary.plans).
        RuntimeError if nothing has been observed since construction or reset_history().
        """
    def reset_history(self) -> None:
        """
        Forgets the history and the plan being followed (e.g. between episodes); keeps the library.
        """
    def save(self, path: _PathLike) -> None:
        """
        Writes the engine (library, history, plan being followed) to `path` atomically.
        """
    @property
    def following(self) -> int | None:
        """
        Id of the plan being followed, or None.
        """
    @property
    def library(self) -> SequenceLibrary:
        """
        The engine's SequenceLibrary: a live view (changes through it change the engine)
        that keeps the engine's data alive.
        """
    @property
    def max_length(self) -> int:
        """
        Longest sequence stored, and the number of states of history kept.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def params(self) -> dict[str, typing.Any]:
        """
        The learning parameters as a dict.
        """
    @property
    def steps_followed(self) -> int:
        """
        States observed since follow() (0 when no plan is followed).
        """
class SimulationError(RuntimeError):
    """The arm simulation became unstable (a joint faster than ArmParams.max_joint_speed)."""
class JointRange:
    """
    A joint range [lower, upper] in rad.
    """
    __hash__: typing.ClassVar[None]  # type: ignore[assignment]  # unhashable: it defines __eq__
    def __eq__(self, other: object) -> bool:
        ...
    def __getitem__(self, index: int) -> float:
        ...
    def __init__(self, lower: float, upper: float) -> None:
        """The range [lower, upper], rad."""
    def __iter__(self) -> collections.abc.Iterator[float]:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def lower(self) -> float:
        """Lower limit, rad."""
    @lower.setter
    def lower(self, value: float) -> None:
        ...
    @property
    def upper(self) -> float:
        """Upper limit, rad."""
    @upper.setter
    def upper(self, value: float) -> None:
        ...
class ArmParams:
    """
    Parameters of the arm world; every field with its unit, default and source is in docs/world.md.
    ArmParams(**fields) starts from the defaults. Values are checked when a world is built (or by
    validate()): a bad one raises ValueError naming it.
    """
    @staticmethod
    def field_names() -> list[str]:
        """The names of all fields, in docs/world.md order."""
    def __init__(self, **fields: typing.Any) -> None:
        """The default parameters, with the given fields changed (ValueError for an unknown name)."""
    def __repr__(self) -> str:
        ...
    def __getstate__(self) -> dict[str, typing.Any]:
        """The fields as plain Python values (pickle; copy.copy and copy.deepcopy go through it)."""
    def __setstate__(self, state: dict[str, typing.Any]) -> None:
        """Rebuild from __getstate__'s dict (TypeError/ValueError for a bad one)."""
    def copy(self) -> ArmParams:
        """An independent copy."""
    def replace(self, **fields: typing.Any) -> ArmParams:
        """
        A copy with the given fields changed.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The fields as a dict (numbers, numpy arrays, JointRange).
        """
    def validate(self) -> None:
        """
        Raise ValueError unless the parameters can be simulated.
        """
    @property
    def physics(self) -> typing.Literal["eigen", "ode"]:
        """
        'eigen' (closed-form dynamics, the default) or 'ode' (ODE's dWorldStep, the reference); docs/world.md
        """
    @physics.setter
    def physics(self, value: typing.Literal["eigen", "ode"]) -> None:
        ...
    @property
    def constraint_cfm(self) -> float:
        """
        constraint CFM of the hinges and stops (both physics)
        """
    @constraint_cfm.setter
    def constraint_cfm(self, value: float) -> None:
        ...
    @property
    def constraint_erp(self) -> float:
        """
        constraint ERP of the hinges and stops (both physics)
        """
    @constraint_erp.setter
    def constraint_erp(self, value: float) -> None:
        ...
    @property
    def damping(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        joint viscosity B, N m s/rad (S&MI 1994)
        """
    @damping.setter
    def damping(self, value: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def elbow_range(self) -> JointRange:
        """
        elbow joint range (lower, upper), rad
        """
    @elbow_range.setter
    def elbow_range(self, value: JointRange | _Vec2Like) -> None:
        ...
    @property
    def forearm_com(self) -> float:
        """
        m from the elbow (S&MI 1994)
        """
    @forearm_com.setter
    def forearm_com(self, value: float) -> None:
        ...
    @property
    def forearm_inertia(self) -> float:
        """
        kg m^2 about the COM (S&MI 1994)
        """
    @forearm_inertia.setter
    def forearm_inertia(self, value: float) -> None:
        ...
    @property
    def forearm_length(self) -> float:
        """
        m, forearm + hand to the hand centre (S&MI 1994)
        """
    @forearm_length.setter
    def forearm_length(self, value: float) -> None:
        ...
    @property
    def forearm_mass(self) -> float:
        """
        kg (S&MI 1994)
        """
    @forearm_mass.setter
    def forearm_mass(self, value: float) -> None:
        ...
    @property
    def joint_limits_enabled(self) -> bool:
        """
        hinge stops on (tests may turn them off)
        """
    @joint_limits_enabled.setter
    def joint_limits_enabled(self, value: bool) -> None:
        ...
    @property
    def max_joint_speed(self) -> float:
        """
        rad/s; faster means the simulation blew up
        """
    @max_joint_speed.setter
    def max_joint_speed(self, value: float) -> None:
        ...
    @property
    def movement_time(self) -> float:
        """
        simulated duration of one movement (one BECCA iteration), s
        """
    @movement_time.setter
    def movement_time(self, value: float) -> None:
        ...
    @property
    def posture_noise(self) -> float:
        """
        half-width of the uniform initial-posture draw, rad
        """
    @posture_noise.setter
    def posture_noise(self, value: float) -> None:
        ...
    @property
    def quick_step_iterations(self) -> int:
        """
        dWorldQuickStep iterations
        """
    @quick_step_iterations.setter
    def quick_step_iterations(self, value: int) -> None:
        ...
    @property
    def radial_error_edges(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        11 bin edges, m; [1] must equal reach_tolerance
        """
    @radial_error_edges.setter
    def radial_error_edges(self, value: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def reach_tolerance(self) -> float:
        """
        m, target reached when the hand is closer than this
        """
    @reach_tolerance.setter
    def reach_tolerance(self, value: float) -> None:
        ...
    @property
    def rest_posture(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (shoulder, elbow) rad; reset() draws the posture around it
        """
    @rest_posture.setter
    def rest_posture(self, value: _Vec2Like) -> None:
        ...
    @property
    def shoulder_position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        shoulder joint centre (x, y), m, body frame
        """
    @shoulder_position.setter
    def shoulder_position(self, value: _Vec2Like) -> None:
        ...
    @property
    def shoulder_range(self) -> JointRange:
        """
        shoulder joint range (lower, upper), rad
        """
    @shoulder_range.setter
    def shoulder_range(self, value: JointRange | _Vec2Like) -> None:
        ...
    @property
    def step_sizes(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        equilibrium step of each command bit, rad
        """
    @step_sizes.setter
    def step_sizes(self, value: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def stiffness(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        joint stiffness K, N m/rad (S&MI 1994)
        """
    @stiffness.setter
    def stiffness(self, value: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def target_x_edges(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        11 bin edges, m
        """
    @target_x_edges.setter
    def target_x_edges(self, value: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def target_y_edges(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        11 bin edges, m
        """
    @target_y_edges.setter
    def target_y_edges(self, value: numpy.typing.ArrayLike) -> None:
        ...
    @property
    def time_step(self) -> float:
        """
        physics step (ODE and eigen), s
        """
    @time_step.setter
    def time_step(self, value: float) -> None:
        ...
    @property
    def transition_time(self) -> float:
        """
        minimum-jerk equilibrium transition at the start of a movement, s
        """
    @transition_time.setter
    def transition_time(self, value: float) -> None:
        ...
    @property
    def upper_arm_com(self) -> float:
        """
        m from the shoulder (S&MI 1994)
        """
    @upper_arm_com.setter
    def upper_arm_com(self, value: float) -> None:
        ...
    @property
    def upper_arm_inertia(self) -> float:
        """
        kg m^2 about the COM (S&MI 1994)
        """
    @upper_arm_inertia.setter
    def upper_arm_inertia(self, value: float) -> None:
        ...
    @property
    def upper_arm_length(self) -> float:
        """
        m (Shadmehr & Mussa-Ivaldi 1994)
        """
    @upper_arm_length.setter
    def upper_arm_length(self, value: float) -> None:
        ...
    @property
    def upper_arm_mass(self) -> float:
        """
        kg (S&MI 1994)
        """
    @upper_arm_mass.setter
    def upper_arm_mass(self, value: float) -> None:
        ...
    @property
    def use_quick_step(self) -> bool:
        """
        dWorldQuickStep instead of dWorldStep (ODE physics only)
        """
    @use_quick_step.setter
    def use_quick_step(self, value: bool) -> None:
        ...
    @property
    def velocity_edges(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        7 bin edges, rad/s
        """
    @velocity_edges.setter
    def velocity_edges(self, value: numpy.typing.ArrayLike) -> None:
        ...
class ArmWorld:
    """
    The World of the paper's reaching simulation: a two-link human arm, sensed as the 246-bit state
    of Table I. ArmWorld(seed=0, params=None, **fields): fields override params (an ArmParams,
    default ArmParams()); physics="eigen" (closed-form) or "ode" (the reference) picks the
    integration. One step() is one movement. Safe to call from any thread (one lock per world;
    step() releases the GIL). See docs/world.md.
    """
    def __init__(self, seed: int = 0, params: ArmParams | None = None, **fields: typing.Any) -> None:
        """A world seeded with `seed` (initial posture draws), parameters `params` with `fields` changed."""
    def __repr__(self) -> str:
        ...
    def __copy__(self) -> ArmWorld:
        """An independent world that continues exactly like this one (replay of the calls since reset)."""
    def __deepcopy__(self, memo: dict[int, typing.Any]) -> ArmWorld:
        """Same as __copy__: a world owns no Python objects."""
    def __getstate__(self) -> tuple[int, dict[str, typing.Any], int, bytes, list[tuple[str, int, typing.Any]]]:
        """
        (version, params, reset seed, step commands as 2 bytes each, other calls since reset): pickle.
        Raises SimulationError if the simulation failed since the last reset.
        """
    def __setstate__(self, state: tuple[int, dict[str, typing.Any], int, bytes, list[tuple[str, int, typing.Any]]]) -> None:
        """Rebuild by replaying __getstate__'s tuple (TypeError/ValueError for a bad one)."""
    def goal_mask(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        True on the one bit meaning 'hand within reach_tolerance of the target' (radial-error bin 0).
        """
    def group(self, name: str) -> slice:
        """
        The slice of the state holding group `name`.
        """
    def kinetic_energy(self) -> float:
        """
        Kinetic energy of the two links, J (from ODE's bodies, or 1/2 q'^T M q' with eigen).
        """
    def layout(self) -> list[dict[str, typing.Any]]:
        """
        The groups of the state in Table I order: dicts with name, start, stop, edges, unit, kind.
        """
    def reset(self, seed: int | None = None) -> numpy.typing.NDArray[numpy.bool_]:
        """
        New initial posture (from seed, an int in [0, 2**64), else the last seed), task at its first target; returns the state.
        """
    def sense(self, command: _StateLike | None = None) -> numpy.typing.NDArray[numpy.bool_]:
        """
        The state sensed now (no movement), with the 16 given command bits.
        """
    def set_joint_state(self, angles: _Vec2Like, velocities: _Vec2Like = (0.0, 0.0), equilibrium: _Vec2Like | None = None) -> None:
        """
        Put the arm at joint angles (rad) with velocities (rad/s); equilibrium defaults to the angles.
        """
    def set_task(self, targets: _TargetsLike) -> None:
        """
        Replace the task (list of (x, y) in m) and start at its first target.
        """
    def simulate_steps(self, n: int) -> None:
        """
        Advance n physics steps (of time_step) with the equilibrium held.
        """
    def step(self, command: _StateLike | None = None) -> numpy.typing.NDArray[numpy.bool_]:
        """
        One movement. command: bool array of 246 (only command bits set) or of the 16 command bits; None = no command. Returns the state sensed at the end.
        """
    @property
    def command_mask(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        True on the 16 command bits.
        """
    @property
    def physics(self) -> typing.Literal["eigen", "ode"]:
        """
        How the dynamics are integrated: 'eigen' (closed-form) or 'ode' (the reference).
        """
    @property
    def info(self) -> dict[str, typing.Any]:
        """
        The last step: hand, elbow, joint_angles, joint_velocities, equilibrium, target, target_index, reached, distance, iteration.
        """
    @property
    def joint_angles(self) -> numpy.typing.NDArray[numpy.float64]:
        """(shoulder, elbow) now, rad."""
    @property
    def joint_velocities(self) -> numpy.typing.NDArray[numpy.float64]:
        """(shoulder, elbow) now, rad/s."""
    @property
    def n_bits(self) -> int:
        """Bits per state: 246."""
    @property
    def params(self) -> ArmParams:
        """
        A copy of the parameters.
        """
    @property
    def state(self) -> numpy.typing.NDArray[numpy.bool_]:
        """The last state returned by reset() or step() (bool array of 246)."""
    @property
    def step_sizes(self) -> numpy.typing.NDArray[numpy.float64]:
        """The equilibrium step of each command bit's size (4,), rad."""
    @property
    def target_index(self) -> int:
        """
        Index of the target the next step is judged against.
        """
    @property
    def task(self) -> tuple[tuple[float, float], ...]:
        """The current task's targets, (x, y) in m."""
class ArmBatch:
    """
    n independent arm worlds stepped in one call. ArmBatch(seeds, params=None, **fields): seeds is
    a sequence of seeds (arm i is ArmWorld(seeds[i], params)) or a number n (seeds 0..n-1). step()
    takes an (n, 16) array of command bits and returns the (n, 246) states; arm i's row is exactly
    what ArmWorld(seeds[i]).step would return. Safe to call from any thread. docs/world.md.
    """
    def __init__(self, seeds: int | typing.Sequence[int], params: ArmParams | None = None, **fields: typing.Any) -> None:
        """One arm per seed (or seeds 0..n-1 for a number n), all with `params` and `fields` changed."""
    def __len__(self) -> int:
        """
        The number of arms.
        """
    def __repr__(self) -> str:
        ...
    def arm_info(self, arm: int) -> dict[str, typing.Any]:
        """
        ArmWorld.info of one arm.
        """
    def reset(self, seeds: typing.Sequence[int] | None = None) -> numpy.typing.NDArray[numpy.bool_]:
        """
        Reset every arm (with new seeds, one per arm, else each arm's last seed); returns the (n, 246) states.
        """
    def reset_arm(self, arm: int, seed: int | None = None) -> numpy.typing.NDArray[numpy.bool_]:
        """
        Reset one arm (with seed, else its last seed); returns its state.
        """
    def set_task(self, targets: _TargetsLike, arm: int | None = None) -> None:
        """
        Replace the task (list of (x, y) in m) of every arm, or of one arm; it starts at its first target.
        """
    def step(self, commands: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.bool_]:
        """
        One movement of every arm: commands (n, 16) command bits (or (n, 246) with only those set); returns the (n, 246) states. If an arm blows up, every other arm still moves, then SimulationError names it.
        """
    @property
    def info(self) -> dict[str, numpy.typing.NDArray[typing.Any]]:
        """
        The last step of every arm as arrays with one row per arm: hand, elbow, joint_angles, joint_velocities, equilibrium, target (n, 2); target_index, reached, distance, iteration (n,).
        """
    @property
    def n_arms(self) -> int:
        """
        The number of arms.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits in a state: 246.
        """
    @property
    def params(self) -> ArmParams:
        """
        A copy of the parameters (the same for every arm).
        """
    @property
    def physics(self) -> typing.Literal["eigen", "ode"]:
        """
        'eigen' or 'ode' (the same for every arm).
        """
    @property
    def reached(self) -> numpy.typing.NDArray[numpy.bool_]:
        """
        (n,) bool: whether each arm's last movement ended within reach_tolerance of its target.
        """
    @property
    def target_index(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (n,) index of the target each arm's next step is judged against.
        """

def _write_file(path: _PathLike, data: bytes) -> None:
    """
    Writes `data` to `path` as SequenceLibrary.save and Engine.save write their files (a
    temporary file beside it, flushed and renamed over it). For the agent file.
    """
class BitStatistics:
    """How often each state bit is set, over every observed state and over the states of
    goal-reaching histories; its projections are the learned projection (docs/algorithm.md)."""

    def __init__(self, n_bits: int) -> None:
        """Empty statistics over n_bits bits (1..1024)."""
    @property
    def n_bits(self) -> int:
        """Bits per state."""
    @property
    def states(self) -> int:
        """States observed so far."""
    @property
    def goal_states(self) -> int:
        """States of goal-reaching histories counted so far."""
    def observe(self, state: _StateLike) -> None:
        """Counts one state of the stream."""
    def observe_goal_history(self, states: _StatesLike) -> None:
        """Counts the states of a goal-reaching history (2-D, oldest first), all but the last."""
    def frequencies(self) -> numpy.typing.NDArray[numpy.float64]:
        """Fraction of observed states with each bit set."""
    def lifts(self) -> numpy.typing.NDArray[numpy.float64]:
        """Each bit's frequency among goal-history states over its frequency among all states."""
    def project(self, state: _StateLike, min_frequency: float = 0.0, min_recurrence: float = 0.0,
                min_lift: float = 0.0, exclude: typing.Optional[_StateLike] = None,
                by_lift: bool = False) -> numpy.typing.NDArray[numpy.bool_]:
        """The bits of ``state`` the projection rule keeps (may be empty)."""
    def projected_tails(self, history: _StatesLike, min_frequency: float = 0.0, min_recurrence: float = 0.0,
                        min_lift: float = 0.0, exclude: typing.Optional[_StateLike] = None,
                by_lift: bool = False) -> list[numpy.typing.NDArray[numpy.bool_]]:
        """Every tail (length >= 2) of a goal-reaching history with its first element projected."""
    def erase_loops(self, history: _StatesLike, min_frequency: float = 0.0, min_recurrence: float = 0.0,
                    min_lift: float = 0.0, exclude: typing.Optional[_StateLike] = None,
                by_lift: bool = False) -> numpy.typing.NDArray[numpy.bool_]:
        """Loop erasure of a goal-reaching history: detours back to a state with the same projection are cut."""
    def get_state(self) -> dict[str, typing.Any]:
        """The counts as a dict (for set_state)."""
    def set_state(self, state: dict[str, typing.Any]) -> None:
        """Restores counts written by get_state."""
def arm_forward_kinematics(params: ArmParams, joint_angles: _Vec2Like) -> dict[str, numpy.typing.NDArray[numpy.float64]]:
    """
    Shoulder, elbow, hand and the two centres of mass (m, body frame) for joint angles (rad).
    """
def arm_hand_positions(params: ArmParams, shoulder: numpy.typing.ArrayLike, elbow: numpy.typing.ArrayLike) -> numpy.typing.NDArray[numpy.float64]:
    """
    Hand centres (m, body frame) for joint angles (rad): shoulder and elbow are 1-D arrays of one length n; returns a (2, n) array (x, y). The world's forward kinematics (arm_world.hpp).
    """
def arm_command_increments(params: ArmParams) -> numpy.typing.NDArray[numpy.float64]:
    """
    Equilibrium increment (rad; shoulder, elbow) each command bit asks for, before clamping: a (16, 2) array, row i for command bit i (ArmWorld::command_increment).
    """
SUBTASK_A: tuple[tuple[float, float], ...]
"""Subtask A of the paper: targets (0, 0.15) and (0, 0.45), m."""
SUBTASK_B: tuple[tuple[float, float], ...]
"""Subtask B of the paper: targets (0.10, 0.15) and (0.10, 0.45), m."""
__version__: str
"""The package version."""

