"""
C++ core of becca_cpp: the S-Learning Engine and the simulated arm world
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ArmBatch', 'ArmParams', 'ArmWorld', 'BitStatistics', 'Chain', 'ChainLimits', 'CoActivation', 'CoarseRecordingView', 'ContextProjection', 'Engine', 'ExplorationSchedule', 'Goal', 'GoalReplay', 'JointRange', 'LearnedProjection', 'LearningParams', 'MAX_BITS', 'MAX_SEQUENCE_LENGTH', 'NativeAgent', 'PCG64Random', 'Plan', 'PlanNarrowing', 'Planner', 'RecordingParams', 'SUBTASK_A', 'SUBTASK_B', 'SequenceInfo', 'SequenceLibrary', 'SimulationError', 'arm_command_increments', 'arm_forward_kinematics', 'arm_hand_positions']
class _SavedBitStatistics:
    """
    A BitStatistics' saved state (opaque).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
class _SavedCoActivation:
    """
    A CoActivation's saved state (opaque).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
class _SavedLearnedProjection:
    """
    A LearnedProjection's saved state (opaque).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
class _SavedGoalReplay:
    """
    A GoalReplay's saved state (opaque).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
class LearningParams:
    """
    Parameters of the learning rules of a SequenceLibrary or Engine (docs/algorithm.md). The
    constructors of both take these fields as keyword arguments.
    
    Fields (keyword arguments):
        max_length: longest stored sequence in states, 2..16 (paper: N = 5).
        initial_weight: weight of a new sequence (> 0).
        reinforce_amount: added to the weight on a success or when an identical sequence is added again (>= 0).
        weaken_factor: multiplies the weight on a failed prediction, in (0, 1).
        drop_threshold: a weakened sequence whose weight falls below this is removed (>= 0, < initial_weight).
        capacity: most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts the
            lowest-weight one (ties: lowest id).
    """
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def field_names() -> list[str]:
        """
        The names of the fields, in order.
        """
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, *, max_length: typing.SupportsInt | typing.SupportsIndex = 5, initial_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, reinforce_amount: typing.SupportsFloat | typing.SupportsIndex = 1.0, weaken_factor: typing.SupportsFloat | typing.SupportsIndex = 0.5, drop_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.2, capacity: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        Validated: ValueError naming the first field out of range.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        The fields as a dict (the keyword arguments of the constructor).
        """
    def validate(self) -> None:
        """
        Raise ValueError naming the first field that is out of range.
        """
    @property
    def capacity(self) -> int:
        """
        most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts the
                lowest-weight one (ties: lowest id).
        """
    @capacity.setter
    def capacity(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def drop_threshold(self) -> float:
        """
        a weakened sequence whose weight falls below this is removed (>= 0, < initial_weight).
        """
    @drop_threshold.setter
    def drop_threshold(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_weight(self) -> float:
        """
        weight of a new sequence (> 0).
        """
    @initial_weight.setter
    def initial_weight(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_length(self) -> int:
        """
        longest stored sequence in states, 2..16 (paper: N = 5).
        """
    @max_length.setter
    def max_length(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def reinforce_amount(self) -> float:
        """
        added to the weight on a success or when an identical sequence is added again (>= 0).
        """
    @reinforce_amount.setter
    def reinforce_amount(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def weaken_factor(self) -> float:
        """
        multiplies the weight on a failed prediction, in (0, 1).
        """
    @weaken_factor.setter
    def weaken_factor(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RecordingParams:
    """
    Parameters of an Engine's continual recording (docs/algorithm.md, "Continual recording").
    Engine() takes these fields as keyword arguments.
    
    Fields (keyword arguments):
        record: continual recording (off by default): windows of 2..max_window states (max_length if
            max_window is 0) that recur are added to the library besides goal-triggered storage.
        recurrence_threshold: sightings after which a window is added (>= 1).
        candidate_capacity: most candidate windows tracked (1..2^31); when full the least recently seen is forgotten.
        forget_after: a candidate not seen for more than this many observes is dropped (0 = never).
        max_window: longest window recorded, in states (0 = max_length; else 2..16).
    """
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def field_names() -> list[str]:
        """
        The names of the fields, in order.
        """
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, *, record: bool = False, recurrence_threshold: typing.SupportsInt | typing.SupportsIndex = 2, candidate_capacity: typing.SupportsInt | typing.SupportsIndex = 4096, forget_after: typing.SupportsInt | typing.SupportsIndex = 0, max_window: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        Validated: ValueError naming the first field out of range.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        The fields as a dict (the keyword arguments of the constructor).
        """
    def validate(self) -> None:
        """
        Raise ValueError naming the first field that is out of range.
        """
    @property
    def candidate_capacity(self) -> int:
        """
        most candidate windows tracked (1..2^31); when full the least recently seen is forgotten.
        """
    @candidate_capacity.setter
    def candidate_capacity(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def forget_after(self) -> int:
        """
        a candidate not seen for more than this many observes is dropped (0 = never).
        """
    @forget_after.setter
    def forget_after(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_window(self) -> int:
        """
        longest window recorded, in states (0 = max_length; else 2..16).
        """
    @max_window.setter
    def max_window(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def record(self) -> bool:
        """
        continual recording (off by default): windows of 2..max_window states (max_length if
                max_window is 0) that recur are added to the library besides goal-triggered storage.
        """
    @record.setter
    def record(self, value: bool) -> None:
        ...
    @property
    def recurrence_threshold(self) -> int:
        """
        sightings after which a window is added (>= 1).
        """
    @recurrence_threshold.setter
    def recurrence_threshold(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class ChainLimits:
    """
    Bounds of one chain search (docs/algorithm.md, "Chained plans"). The chains() methods
    take these fields as keyword arguments.
    
    Fields (keyword arguments):
        max_hops: most sequences per chain (>= 1; 1 = direct plans only).
        node_budget: most expansions (matching queries, the start included; >= 1).
        max_chains: most chains returned (>= 1).
        work_budget: most work units per search (matches valued or looked at, partial chains ordered, 16 per expansion, 1 per 16 words a junction query reads; 0 = no bound).
    """
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def field_names() -> list[str]:
        """
        The names of the fields, in order.
        """
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> dict:
        ...
    def __init__(self, *, max_hops: typing.SupportsInt | typing.SupportsIndex = 3, node_budget: typing.SupportsInt | typing.SupportsIndex = 2000, max_chains: typing.SupportsInt | typing.SupportsIndex = 8, work_budget: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        Validated: ValueError naming the first field out of range.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: dict) -> None:
        ...
    def to_dict(self) -> dict:
        """
        The fields as a dict (the keyword arguments of the constructor).
        """
    def validate(self) -> None:
        """
        Raise ValueError naming the first field that is out of range.
        """
    @property
    def max_chains(self) -> int:
        """
        most chains returned (>= 1).
        """
    @max_chains.setter
    def max_chains(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_hops(self) -> int:
        """
        most sequences per chain (>= 1; 1 = direct plans only).
        """
    @max_hops.setter
    def max_hops(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def node_budget(self) -> int:
        """
        most expansions (matching queries, the start included; >= 1).
        """
    @node_budget.setter
    def node_budget(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def work_budget(self) -> int:
        """
        most work units per search (matches valued or looked at, partial chains ordered, 16 per expansion, 1 per 16 words a junction query reads; 0 = no bound).
        """
    @work_budget.setter
    def work_budget(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class Goal:
    """
    A goal: one or more masks over the state bits; a state satisfies it when any mask is a
    subset of the state (every bit of that mask is set).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __getstate__(self) -> numpy.typing.NDArray[numpy.bool]:
        ...
    def __init__(self, masks: typing.Any) -> None:
        """
        Goal(masks): a list of 1-D 0/1 arrays of one length n_bits (1..1024), a 2-D array
        (n_masks, n_bits), or a single 1-D mask. Each mask needs at least one bit set.
        """
    def __len__(self) -> int:
        """
        Number of masks.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.Any) -> None:
        """
        Pickles as its masks (so copy.deepcopy and multiprocessing work).
        """
    def satisfied(self, state: typing.Any) -> bool:
        """
        Whether any mask is a subset of `state`.
        """
    @property
    def masks(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        The masks as a (n_masks, n_bits) bool array (a copy).
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per mask.
        """
class SequenceInfo:
    """
    Weight and counters of one stored sequence (a snapshot).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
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
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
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
    def next_state(self) -> numpy.typing.NDArray[numpy.bool]:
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
class Chain:
    """
    A chained plan (a snapshot taken by chains()): sequences joined end to start from
    the current state to a goal state. junctions are the last elements of every
    sequence but the final one: the sub-goals the route passes through.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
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
    def junctions(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (hops - 1, n_bits) bool array: the sub-goals.
        """
    @property
    def next_state(self) -> numpy.typing.NDArray[numpy.bool]:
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
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def from_bytes(data: bytes) -> SequenceLibrary:
        """
        A library from bytes made by to_bytes() (or read from a saved file). ValueError if
        they are not a valid library file.
        """
    @staticmethod
    def load(path: typing.Any) -> SequenceLibrary:
        """
        Reads a library saved with save(). Raises ValueError for a damaged or foreign
        file, OSError if it cannot be read or is not a regular file. The file is streamed,
        never read whole, and may have been written at any width that holds its n_bits.
        """
    def __contains__(self, id: typing.Any) -> bool:
        """
        Whether a sequence with this id is stored.
        """
    def __getstate__(self) -> bytes:
        ...
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex, max_length: typing.SupportsInt | typing.SupportsIndex = 5, initial_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, reinforce_amount: typing.SupportsFloat | typing.SupportsIndex = 1.0, weaken_factor: typing.SupportsFloat | typing.SupportsIndex = 0.5, drop_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.2, capacity: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        An empty library. Raises ValueError naming a bad parameter.
        
            n_bits: bits per state, 1..1024.
            max_length: longest stored sequence in states, 2..16 (paper: N = 5).
            initial_weight: weight of a new sequence (> 0).
            reinforce_amount: added to the weight on a success or when an identical sequence is added again (>= 0).
            weaken_factor: multiplies the weight on a failed prediction, in (0, 1).
            drop_threshold: a weakened sequence whose weight falls below this is removed (>= 0, < initial_weight).
            capacity: most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts the
                lowest-weight one (ties: lowest id).
        """
    def __len__(self) -> int:
        """
        Number of stored sequences.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: bytes) -> None:
        """
        Pickles as its file bytes (so copy.deepcopy and multiprocessing work).
        """
    def add(self, states: typing.Any) -> int:
        """
        Stores a sequence (a list of 1-D 0/1 arrays or a 2-D array, oldest state first) and
        returns its id. An identical stored sequence is reinforced instead and its id returned.
        Raises ValueError for a bad state or a length outside 2..max_length.
        """
    def chains(self, state: typing.Any, goal: typing.Any, *, max_hops: typing.SupportsInt | typing.SupportsIndex = 3, node_budget: typing.SupportsInt | typing.SupportsIndex = 2000, max_chains: typing.SupportsInt | typing.SupportsIndex = 8, work_budget: typing.SupportsInt | typing.SupportsIndex = 0) -> list:
        """
        Chained plans from `state` toward `goal` (docs/algorithm.md, "Chained plans").
        
            Chains join stored sequences: the first starts from the state (its first element is a
            subset of it), each next one starts from the previous one's last element (a junction,
            i.e. a sub-goal), and the last reaches the goal. Best-first search by (steps_to_goal,
            -reliability); reliability = product of weight / (weight + 1). Returns a list of Chain,
            best first. A direct plan is a 1-hop chain. Limits (keyword-only; ChainLimits):
            max_hops: most sequences per chain (>= 1; 1 = direct plans only).
            node_budget: most expansions (matching queries, the start included; >= 1).
            max_chains: most chains returned (>= 1).
            work_budget: most work units per search (matches valued or looked at, partial chains ordered, 16 per expansion, 1 per 16 words a junction query reads; 0 = no bound).
        """
    def clear(self) -> None:
        """
        Removes every sequence (ids are still never reused).
        """
    def ids(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        All ids, ascending (int64 array).
        """
    def info(self, id: typing.SupportsInt | typing.SupportsIndex) -> SequenceInfo:
        """
        SequenceInfo (id, length, weight, uses, successes, failures). KeyError if unknown.
        """
    def matching(self, state: typing.Any) -> numpy.typing.NDArray[numpy.int64]:
        """
        Ids (int64 array, ascending) of the sequences whose first element is a subset of `state`.
        """
    def plan_table(self, state: typing.Any, goal: typing.Any, include_failures: bool = True) -> dict:
        """
        The plans as a dict of numpy arrays (keys id, steps_to_goal, reaches_goal, weight, length,
        uses, successes, failures), one entry per plan in ascending id order. Note the default
        include_failures=True, unlike plans().
        """
    def plans(self, state: typing.Any, goal: typing.Any, include_failures: bool = False) -> list:
        """
        Plans from `state` toward `goal` (a Goal or its masks): the matching sequences with an
        element after the first that satisfies the goal, as a list of Plan in ascending id order.
        include_failures=True adds the matching sequences that do not reach the goal.
        """
    def reinforce(self, id: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        weight += reinforce_amount, successes += 1. KeyError if unknown.
        """
    def remove(self, id: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Removes a sequence. KeyError if unknown.
        """
    def remove_within(self, first_view: typing.Any, rest_view: typing.Any) -> int:
        """
        Removes every sequence lying within a view (first element a subset of first_view, each later one a
        subset of rest_view: the windows recorded over that recording view) and returns how many. Raises
        ValueError for a bad mask.
        """
    def replay_windows(self, states: typing.Any, first_view: typing.Any, rest_view: typing.Any, max_window: typing.SupportsInt | typing.SupportsIndex = 5, threshold: typing.SupportsInt | typing.SupportsIndex = 2, episode_starts: typing.Any = None) -> int:
        """
        Replays a stream of states (a 2-D array, oldest first) through the continual-recording rule over
        the view (first_view on a window's first element, rest_view on the others), as if it had been
        recorded over that view all along and no candidate were forgotten: every threshold-th sighting of a
        window of 2..max_window states is add()-ed (a stored window is reinforced). episode_starts (None or
        a 1-D bool array, one flag per state) marks where episodes begin: no window spans one. Returns the
        number of adds. The goal-group replay of docs/algorithm.md. Raises ValueError for a bad array or mask,
        max_window < 2 or above max_length, threshold < 1.
        """
    def save(self, path: typing.Any) -> None:
        """
        Writes the library to `path` atomically (docs/file-formats.md). OSError on failure.
        """
    def sequence(self, id: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.bool]:
        """
        The states of a sequence as a (length, n_bits) bool array (a copy). KeyError if unknown.
        """
    def to_bytes(self) -> bytes:
        """
        The library as the bytes save() writes (docs/file-formats.md).
        """
    def weaken(self, id: typing.SupportsInt | typing.SupportsIndex) -> bool:
        """
        weight *= weaken_factor, failures += 1; removes the sequence if its weight falls below
        drop_threshold. Returns whether it is still stored. KeyError if unknown.
        """
    def weight(self, id: typing.SupportsInt | typing.SupportsIndex) -> float:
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
    def params(self) -> dict:
        """
        The learning parameters as a dict (keyword arguments of the constructor).
        """
class Engine:
    """
    The S-Learning Engine: watches one state per observe(), stores the sequences that reach
    the goal and learns from the plans the Planner follows (docs/algorithm.md).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def from_bytes(data: bytes) -> Engine:
        """
        An engine from bytes made by to_bytes() (or read from a saved file). ValueError if
        they are not a valid engine file.
        """
    @staticmethod
    def load(path: typing.Any) -> Engine:
        """
        Reads an engine saved with save(). Raises ValueError for a damaged or foreign
        file, OSError if it cannot be read or is not a regular file (streamed; any width
        that holds its n_bits, as SequenceLibrary.load). An agent file (Agent.save) gives
        the agent's engine.
        """
    def __getstate__(self) -> bytes:
        ...
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex, max_length: typing.SupportsInt | typing.SupportsIndex = 5, initial_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, reinforce_amount: typing.SupportsFloat | typing.SupportsIndex = 1.0, weaken_factor: typing.SupportsFloat | typing.SupportsIndex = 0.5, drop_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.2, capacity: typing.SupportsInt | typing.SupportsIndex = 0, record: bool = False, recurrence_threshold: typing.SupportsInt | typing.SupportsIndex = 2, candidate_capacity: typing.SupportsInt | typing.SupportsIndex = 4096, forget_after: typing.SupportsInt | typing.SupportsIndex = 0, max_window: typing.SupportsInt | typing.SupportsIndex = 0, record_view: typing.Any = None, record_first_view: typing.Any = None) -> None:
        """
        An engine with an empty library. Raises ValueError naming a bad parameter.
        
            n_bits: bits per state, 1..1024.
            max_length: longest stored sequence in states, 2..16 (paper: N = 5).
            initial_weight: weight of a new sequence (> 0).
            reinforce_amount: added to the weight on a success or when an identical sequence is added again (>= 0).
            weaken_factor: multiplies the weight on a failed prediction, in (0, 1).
            drop_threshold: a weakened sequence whose weight falls below this is removed (>= 0, < initial_weight).
            capacity: most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts the
                lowest-weight one (ties: lowest id).
            record: continual recording (off by default): windows of 2..max_window states (max_length if
                max_window is 0) that recur are added to the library besides goal-triggered storage.
            recurrence_threshold: sightings after which a window is added (>= 1).
            candidate_capacity: most candidate windows tracked (1..2^31); when full the least recently seen is forgotten.
            forget_after: a candidate not seen for more than this many observes is dropped (0 = never).
            max_window: longest window recorded, in states (0 = max_length; else 2..16).
            record_view: None (default: windows of whole states) or a bool mask of n_bits: recorded
                windows keep only these bits of each observed state (counted and stored as such).
                Needs record=True (ValueError otherwise).
            record_first_view: mask for a window's first element (default: record_view); it needs
                a bit set, and record_view. Dropping the command bits there lets a window start
                after any command.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: bytes) -> None:
        """
        Pickles as its file bytes (so copy.deepcopy and multiprocessing work). A pickled
        library view (engine.library) comes back as a library of its own.
        """
    def cancel(self) -> None:
        """
        Stops following the current plan, if any, without judging it.
        """
    def chains(self, goal: typing.Any, *, max_hops: typing.SupportsInt | typing.SupportsIndex = 3, node_budget: typing.SupportsInt | typing.SupportsIndex = 2000, max_chains: typing.SupportsInt | typing.SupportsIndex = 8, work_budget: typing.SupportsInt | typing.SupportsIndex = 0) -> list:
        """
        Chained plans from the last observed state (see SequenceLibrary.chains).
        RuntimeError if nothing has been observed since construction or reset_history().
        
            Chains join stored sequences: the first starts from the state (its first element is a
            subset of it), each next one starts from the previous one's last element (a junction,
            i.e. a sub-goal), and the last reaches the goal. Best-first search by (steps_to_goal,
            -reliability); reliability = product of weight / (weight + 1). Returns a list of Chain,
            best first. A direct plan is a 1-hop chain. Limits (keyword-only; ChainLimits):
            max_hops: most sequences per chain (>= 1; 1 = direct plans only).
            node_budget: most expansions (matching queries, the start included; >= 1).
            max_chains: most chains returned (>= 1).
            work_budget: most work units per search (matches valued or looked at, partial chains ordered, 16 per expansion, 1 per 16 words a junction query reads; 0 = no bound).
        """
    def clear_recording_view(self) -> None:
        """
        Records windows of whole states from now on; clears the candidate table.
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
    def follow(self, plan_id: typing.SupportsInt | typing.SupportsIndex, steps_to_goal: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Starts following sequence `plan_id`, expecting the goal within `steps_to_goal`
        (1..length-1) more states. Errors as for follow(plan); ValueError for bad steps_to_goal.
        """
    def hazard_danger(self, hazard: typing.Any, command_mask: typing.Any, discount_power: typing.Any) -> list:
        """
        The known danger of each command from the last observed state: a list of (command,
        danger), commands in the order first met; danger = the sum, in ascending id order, of
        weight * discount_power[k] over the matching sequences that reach the hazard in k steps
        and whose element 1 holds that command (under command_mask).
        """
    def history(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        The last max_length observed states, oldest first, as an (h, n_bits) bool array.
        """
    def observe(self, state: typing.Any, goal: typing.Any) -> str:
        """
        Takes in the newest state and the current goal (a Goal, its masks, or None for no goal)
        and applies the learning rules. Returns the event: 'none', 'stored', 'following',
        'success' or 'failure'. A bad argument raises ValueError and changes nothing.
        """
    def observe_with_hazard(self, state: typing.Any, goal: typing.Any, hazard: typing.Any, first_view: typing.Any) -> str:
        """
        observe() with a hazard (beyond the paper; docs/algorithm.md, "Hazards"): `hazard` is a Goal
        (or its masks) naming the states to avoid, `goal` a Goal or None, `first_view` a bool mask
        of n_bits (the bits a hazard tail's first element keeps). A state satisfying the goal is
        judged as by observe(); one satisfying the hazard fails the followed plan at once (event
        'failure') or, with no plan, gives the event 'hazard'; either way every tail of the
        history is stored with its first element reduced to first_view.
        """
    def plan_choice(self, goal: typing.Any, command_mask: typing.Any, discount_power: typing.Any, failure_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, max_steps: typing.Any = None, counts: bool = True) -> tuple:
        """
        The Planner's choice among the plans from the last observed state, in one C++ pass
        (bit-identical with Planner.plan_values + its NumPy grouping; docs/agent.md):
        every matching sequence is valued (weight * discount_power[steps_to_goal] if it
        reaches the goal, -failure_weight * weight if not) and each command (element 1 &
        command_mask) scores the sum of its sequences' values, in ascending id order. The
        command chosen is the highest-scoring one that an eligible plan (reaching the goal,
        steps_to_goal < max_steps; None = no bound) starts with, the first met on ties; its
        plan is its most valuable eligible one (ties: lowest id).
        Returns (matches, reaching, chosen): the numbers of matching sequences and of those
        reaching the goal, and None when no plan is eligible, else (command, id,
        steps_to_goal, score, value) with command a bool array of n_bits.
        counts=False (with max_steps): the caller wants only the choice; the matches are
        first searched for an eligible plan and, when there is none, nothing is weighed and
        reaching is returned as None (matches is still counted). The choice is the same.
        ValueError for a bad argument (failure_weight not finite and >= 0, discount_power not
        finite) or a discount_power too short for a steps_to_goal;
        RuntimeError if nothing has been observed since construction or reset_history().
        """
    def plan_table(self, goal: typing.Any, include_failures: bool = True) -> dict:
        """
        The plans from the last observed state as a dict of arrays (see SequenceLibrary.plan_table).
        """
    def plans(self, goal: typing.Any, include_failures: bool = False) -> list:
        """
        The library's plans from the last observed state (see SequenceLibrary.plans).
        RuntimeError if nothing has been observed since construction or reset_history().
        """
    def reset_history(self) -> None:
        """
        Forgets the history and the plan being followed (e.g. between episodes); keeps the library.
        """
    def save(self, path: typing.Any) -> None:
        """
        Writes the engine to `path` atomically: its library, history and plan being followed,
        and its recording (parameters, candidate table, recording view). docs/file-formats.md.
        """
    def set_recording_view(self, record_view: typing.Any, record_first_view: typing.Any = None) -> None:
        """
        Records windows over a view from now on (as the constructor's record_view and
        record_first_view; the first element's mask defaults to record_view). Clears the
        candidate table, whose counts were of the old view; the library is kept. ValueError if
        recording is off, a mask has a bit at or above n_bits, or the first mask has no bit set.
        """
    def to_bytes(self) -> bytes:
        """
        The engine as the bytes save() writes (docs/file-formats.md).
        """
    @property
    def candidate_count(self) -> int:
        """
        Windows currently tracked by continual recording (<= candidate_capacity).
        """
    @property
    def following(self) -> typing.Any:
        """
        Id of the plan being followed, or None.
        """
    @property
    def last_judgement(self) -> typing.Any:
        """
        The plan the last observe() judged, as (plan id, succeeded), or None (it judged
        none; also after reset_history and in an engine loaded from bytes).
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
    def params(self) -> dict:
        """
        The learning parameters as a dict.
        """
    @property
    def recorded(self) -> int:
        """
        New sequences added to the library by continual recording (duplicates that
        reinforced a stored sequence are not counted).
        """
    @property
    def recording(self) -> dict:
        """
        The recording parameters as a dict (record, recurrence_threshold,
        candidate_capacity, forget_after, max_window).
        """
    @property
    def recording_view(self) -> typing.Any:
        """
        None (windows of whole states), or a dict with the bool masks 'first' (a
        recorded window's first element) and 'rest' (its other elements).
        """
    @property
    def steps_followed(self) -> int:
        """
        States observed since follow() (0 when no plan is followed).
        """
class BitStatistics:
    """
    How often each state bit is set: over every observed state, and over the states of goal-reaching
    histories. Its projections keep the bits of a state that recur (and, with min_lift, that are more
    common before the goal than elsewhere): the learned projection of docs/algorithm.md.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Empty statistics over n_bits bits (1..MAX_BITS).
        """
    def __repr__(self) -> str:
        ...
    def _restore(self, saved: _SavedBitStatistics) -> None:
        """
        Restores an opaque saved state (from _saved or bc.NativeAgent._saved).
        """
    def _saved(self) -> _SavedBitStatistics:
        """
        The saved state (an opaque C++ value).
        """
    def end_interval(self) -> None:
        """
        Ends the current goal interval (the states observed since the last call): each bit set in one of
        its states counts an interval, each bit set in all of them an interval throughout. An interval
        with no state is not counted. learn_from_goal_history calls it first, on every goal event.
        """
    def erase_loops(self, history: typing.Any, min_frequency: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_recurrence: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_lift: typing.SupportsFloat | typing.SupportsIndex = 0.0, exclude: typing.Any = None, by_lift: bool = False, max_frequency: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> numpy.typing.NDArray[numpy.bool]:
        """
        Loop erasure of a goal-reaching history (2-D, oldest first): where it returns to a state
        with the same projection, the detour is cut (docs/algorithm.md, "Loop erasure"). The kept
        states as a 2-D bool array; the goal state is never cut.
        min_frequency: bits set in fewer than this fraction of observed states are dropped (0 = off).
        min_recurrence: bits are kept, highest lift first with by_lift else most frequent first, while the
          product of their frequencies (the context's expected recurrence rate) stays >= this; a bit that would
          take it below is skipped (0 = off).
        min_lift: bits whose lift (frequency among goal-history states / frequency among all) is below this are
          dropped (0 = off).
        exclude: a mask of bits never kept (e.g. the command bits), or None.
        by_lift: the order in which min_recurrence takes bits: by lift (True) or by frequency (False).
        max_frequency: bits set in more than this fraction of observed states are dropped (1 = off): a bit
          that is nearly always on tells states apart no better than none.
        """
    def frequencies(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Fraction of observed states with each bit set (float array of n_bits; zeros before any state).
        """
    def get_state(self) -> dict:
        """
        The counts as a dict (for set_state, e.g. in a saved agent).
        """
    def learn_from_goal_history(self, engine: Engine, add_tails: bool = True, erase_loops: bool = False, min_frequency: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_recurrence: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_lift: typing.SupportsFloat | typing.SupportsIndex = 0.0, exclude: typing.Any = None, by_lift: bool = False, max_frequency: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> int:
        """
        The learned projection's step on the history `engine` has just judged (its history(),
        oldest first, the last state the goal state), in one call: a history of fewer than 2
        states is ignored (the goal interval ends either way: end_interval); otherwise its states
        are counted (observe_goal_history), and with
        add_tails it is loop-erased (with erase_loops) and its projected tails are added to
        engine.library. Returns the number of tails added (an identical stored sequence is
        reinforced instead). Raises ValueError if the engine's n_bits differs.
        min_frequency: bits set in fewer than this fraction of observed states are dropped (0 = off).
        min_recurrence: bits are kept, highest lift first with by_lift else most frequent first, while the
          product of their frequencies (the context's expected recurrence rate) stays >= this; a bit that would
          take it below is skipped (0 = off).
        min_lift: bits whose lift (frequency among goal-history states / frequency among all) is below this are
          dropped (0 = off).
        exclude: a mask of bits never kept (e.g. the command bits), or None.
        by_lift: the order in which min_recurrence takes bits: by lift (True) or by frequency (False).
        max_frequency: bits set in more than this fraction of observed states are dropped (1 = off): a bit
          that is nearly always on tells states apart no better than none.
        """
    def lifts(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Each bit's frequency among goal-history states over its frequency among all states, with one
        pseudo-state at the overall frequency (float array; 1 for a bit never seen).
        """
    def observe(self, state: typing.Any) -> None:
        """
        Counts one state of the stream.
        """
    def observe_goal_history(self, states: typing.Any) -> None:
        """
        Counts the states of a goal-reaching history (2-D, oldest first), all but the last (the goal state).
        """
    def project(self, state: typing.Any, min_frequency: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_recurrence: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_lift: typing.SupportsFloat | typing.SupportsIndex = 0.0, exclude: typing.Any = None, by_lift: bool = False, max_frequency: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> numpy.typing.NDArray[numpy.bool]:
        """
        The bits of `state` the rule keeps (bool array; may be empty).
        min_frequency: bits set in fewer than this fraction of observed states are dropped (0 = off).
        min_recurrence: bits are kept, highest lift first with by_lift else most frequent first, while the
          product of their frequencies (the context's expected recurrence rate) stays >= this; a bit that would
          take it below is skipped (0 = off).
        min_lift: bits whose lift (frequency among goal-history states / frequency among all) is below this are
          dropped (0 = off).
        exclude: a mask of bits never kept (e.g. the command bits), or None.
        by_lift: the order in which min_recurrence takes bits: by lift (True) or by frequency (False).
        max_frequency: bits set in more than this fraction of observed states are dropped (1 = off): a bit
          that is nearly always on tells states apart no better than none.
        """
    def projected_tails(self, history: typing.Any, min_frequency: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_recurrence: typing.SupportsFloat | typing.SupportsIndex = 0.0, min_lift: typing.SupportsFloat | typing.SupportsIndex = 0.0, exclude: typing.Any = None, by_lift: bool = False, max_frequency: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> list:
        """
        Every tail (length >= 2) of a goal-reaching history with its first element projected;
        tails whose projection is empty are left out. A list of 2-D bool arrays, longest first.
        min_frequency: bits set in fewer than this fraction of observed states are dropped (0 = off).
        min_recurrence: bits are kept, highest lift first with by_lift else most frequent first, while the
          product of their frequencies (the context's expected recurrence rate) stays >= this; a bit that would
          take it below is skipped (0 = off).
        min_lift: bits whose lift (frequency among goal-history states / frequency among all) is below this are
          dropped (0 = off).
        exclude: a mask of bits never kept (e.g. the command bits), or None.
        by_lift: the order in which min_recurrence takes bits: by lift (True) or by frequency (False).
        max_frequency: bits set in more than this fraction of observed states are dropped (1 = off): a bit
          that is nearly always on tells states apart no better than none.
        """
    def set_state(self, state: dict) -> None:
        """
        Restores counts written by get_state. Raises ValueError on a mismatch.
        """
    def slow_bits(self, min_intervals: typing.SupportsInt | typing.SupportsIndex = 20, min_share: typing.SupportsFloat | typing.SupportsIndex = 0.95) -> numpy.typing.NDArray[numpy.bool]:
        """
        The bits set in at least min_intervals goal intervals and set throughout at least min_share of
        them (bool array): bits that change between goals but not within them (docs/algorithm.md,
        "Slow bits").
        """
    @property
    def goal_states(self) -> int:
        """
        States of goal-reaching histories counted so far.
        """
    @property
    def intervals(self) -> int:
        """
        Goal intervals ended so far (non-empty).
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def states(self) -> int:
        """
        States observed so far.
        """
class PlanNarrowing:
    """
    Narrowing failed plans (docs/algorithm.md, "Narrowing failed plans"): for each plan followed, the bits
    common to every state it succeeded from. When a plan with at least `after` successes fails from a
    state lacking some of those bits (non-command bits; with slow=True only the slow bits of the bit
    statistics, BitStatistics.slow_bits(min_intervals, min_share)), a copy whose first element also
    requires them is added to the engine's library with the weight the plan had when followed.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex, after: typing.SupportsInt | typing.SupportsIndex, command_mask: typing.Any = None, slow: bool = False, min_intervals: typing.SupportsInt | typing.SupportsIndex = 20, min_share: typing.SupportsFloat | typing.SupportsIndex = 0.95) -> None:
        """
        Empty bookkeeping over n_bits bits; after >= 1; command_mask: the bits never required (or None).
        """
    def __repr__(self) -> str:
        ...
    def after_step(self, engine: Engine, statistics: typing.Any = None, follow: typing.Any = None, chain: bool = False) -> bool:
        """
        One step, after engine.observe and the agent's decision: the plan the engine just judged
        (engine.last_judgement) updates its record or is narrowed; then `follow` (a plan id in the
        library) starts being followed from the engine's current state, or with chain=True nothing is
        followed (a chain segment). `statistics` (a BitStatistics) is needed with slow=True. Returns
        whether a narrowed copy was added. Raises KeyError if `follow` is not in the library,
        ValueError for a mismatched engine or statistics.
        """
    def get_state(self) -> dict:
        """
        The bookkeeping as a dict: plans, successes (int64, k, by plan id), starts (bool, k x n_bits),
        followed (None or plan, weight, state) and narrowed.
        """
    def set_state(self, plans: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], successes: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], starts: typing.Annotated[numpy.typing.ArrayLike, numpy.bool], followed_plan: typing.Any = None, followed_weight: typing.SupportsFloat | typing.SupportsIndex = 0.0, followed_state: typing.Any = None, narrowed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        Restores the bookkeeping get_state returned. Raises ValueError on a mismatch.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def narrowed(self) -> int:
        """
        Narrowed copies added so far.
        """
    @property
    def tracking(self) -> bool:
        """
        True while a followed plan waits for its judgement.
        """
class CoActivation:
    """
    How often each pair of state bits is set together, over every observed state (n_bits^2 counters).
    Its coarse_view leaves out the bits that only refine a coarser bit: the coarse recording view of
    docs/algorithm.md.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Empty counts over n_bits bits (1..MAX_BITS).
        """
    def __repr__(self) -> str:
        ...
    def _restore(self, saved: _SavedCoActivation) -> None:
        """
        Restores an opaque saved state (from _saved or bc.NativeAgent._saved).
        """
    def _saved(self) -> _SavedCoActivation:
        """
        The saved state (an opaque C++ value).
        """
    def coarse_view(self, exclude: typing.Any = None, min_support: typing.SupportsInt | typing.SupportsIndex = 30, max_frequency: typing.SupportsFloat | typing.SupportsIndex = 0.8, require_cover: bool = True) -> numpy.typing.NDArray[numpy.bool]:
        """
        Every bit outside `exclude` (a mask, e.g. the command bits, or None) except the bits that refine a
        coarser one: bit a, seen at least min_support times, refines bit b when b is on in every state
        where a is on and b is exactly the union of such bits (never on together, their counts adding
        up to b's); b must be outside `exclude` and set in at most max_frequency of the states. With
        require_cover=False the last condition is dropped: every bit that is only ever on with a coarser
        bit is left out. A bool array of n_bits.
        """
    def get_state(self) -> dict:
        """
        The counts as a dict (for set_state, e.g. in a saved agent).
        """
    def observe(self, state: typing.Any) -> None:
        """
        Counts one state of the stream.
        """
    def one_hot_group(self, bit: typing.SupportsInt | typing.SupportsIndex, exclude: typing.Any = None, node_budget: typing.SupportsInt | typing.SupportsIndex = 100000) -> numpy.typing.NDArray[numpy.bool]:
        """
        The one-hot group holding `bit` (a bool array of n_bits; all False if none is found): bits outside
        `exclude`, `bit` among them, never set together, whose counts add up to the states observed, so
        that exactly one was set in every state (the bins of one sensor). Found by an exact depth-first
        search (most counted bits first) of at most node_budget nodes. All False also when `bit` was never
        seen or is in `exclude`. Raises IndexError for a bit outside 0..n_bits-1.
        """
    def pairs(self) -> numpy.typing.NDArray[numpy.uint64]:
        """
        The counters as an (n_bits, n_bits) uint64 array: entry [a, b] counts the states with both bits
        set; the diagonal counts each bit.
        """
    def set_state(self, state: dict) -> None:
        """
        Restores counts written by get_state. Raises ValueError on a mismatch or inconsistent counts.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def states(self) -> int:
        """
        States observed so far.
        """
class SimulationError(RuntimeError):
    """
    The arm simulation blew up (a NaN, or a joint faster than ArmParams.max_joint_speed); the world must be reset before it is stepped again.
    """
class JointRange:
    """
    A joint range [lower, upper] in rad.
    """
    __hash__: typing.ClassVar[None] = None  # type: ignore[assignment]
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getitem__(self, index: typing.SupportsInt | typing.SupportsIndex) -> float:
        ...
    def __init__(self, lower: typing.SupportsFloat | typing.SupportsIndex, upper: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def __iter__(self) -> collections.abc.Iterator:
        ...
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def lower(self) -> float:
        """
        Lower joint limit, rad.
        """
    @lower.setter
    def lower(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def upper(self) -> float:
        """
        Upper joint limit, rad.
        """
    @upper.setter
    def upper(self, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ArmParams:
    """
    Parameters of the arm world; every field with its unit, default and source is in docs/world.md.
    ArmParams(**fields) starts from the defaults. Values are checked when a world is built (or by
    validate()): a bad one raises ValueError naming it.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def field_names() -> list[str]:
        """
        The names of the fields, in order.
        """
    def __getstate__(self) -> dict:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.Any) -> None:
        ...
    def copy(self) -> ArmParams:
        """
        An independent copy of these parameters.
        """
    def replace(self, **kwargs) -> ArmParams:
        """
        A copy with the given fields changed.
        """
    def to_dict(self) -> dict:
        """
        The fields as a dict (the keyword arguments of the constructor).
        """
    def validate(self) -> None:
        """
        Raise ValueError naming the first field that is out of range.
        """
    @property
    def constraint_cfm(self) -> typing.Any:
        """
        constraint CFM of the hinges and stops (both physics)
        """
    @constraint_cfm.setter
    def constraint_cfm(self, value: typing.Any) -> None:
        ...
    @property
    def constraint_erp(self) -> typing.Any:
        """
        constraint ERP of the hinges and stops (both physics)
        """
    @constraint_erp.setter
    def constraint_erp(self, value: typing.Any) -> None:
        ...
    @property
    def damping(self) -> typing.Any:
        """
        joint viscosity B, N m s/rad (S&MI 1994)
        """
    @damping.setter
    def damping(self, value: typing.Any) -> None:
        ...
    @property
    def elbow_range(self) -> typing.Any:
        """
        elbow joint range (lower, upper), rad
        """
    @elbow_range.setter
    def elbow_range(self, value: typing.Any) -> None:
        ...
    @property
    def forearm_com(self) -> typing.Any:
        """
        m from the elbow (S&MI 1994)
        """
    @forearm_com.setter
    def forearm_com(self, value: typing.Any) -> None:
        ...
    @property
    def forearm_inertia(self) -> typing.Any:
        """
        kg m^2 about the COM (S&MI 1994)
        """
    @forearm_inertia.setter
    def forearm_inertia(self, value: typing.Any) -> None:
        ...
    @property
    def forearm_length(self) -> typing.Any:
        """
        m, forearm + hand to the hand centre (S&MI 1994)
        """
    @forearm_length.setter
    def forearm_length(self, value: typing.Any) -> None:
        ...
    @property
    def forearm_mass(self) -> typing.Any:
        """
        kg (S&MI 1994)
        """
    @forearm_mass.setter
    def forearm_mass(self, value: typing.Any) -> None:
        ...
    @property
    def joint_limits_enabled(self) -> typing.Any:
        """
        hinge stops on (tests may turn them off)
        """
    @joint_limits_enabled.setter
    def joint_limits_enabled(self, value: typing.Any) -> None:
        ...
    @property
    def max_joint_speed(self) -> typing.Any:
        """
        rad/s; faster means the simulation blew up
        """
    @max_joint_speed.setter
    def max_joint_speed(self, value: typing.Any) -> None:
        ...
    @property
    def movement_time(self) -> typing.Any:
        """
        simulated duration of one movement (one BECCA iteration), s
        """
    @movement_time.setter
    def movement_time(self, value: typing.Any) -> None:
        ...
    @property
    def physics(self) -> typing.Any:
        """
        'eigen' (closed-form dynamics) or 'ode' (ODE's dWorldStep, the reference); docs/world.md
        """
    @physics.setter
    def physics(self, value: typing.Any) -> None:
        ...
    @property
    def posture_noise(self) -> typing.Any:
        """
        half-width of the uniform initial-posture draw, rad
        """
    @posture_noise.setter
    def posture_noise(self, value: typing.Any) -> None:
        ...
    @property
    def quick_step_iterations(self) -> typing.Any:
        """
        dWorldQuickStep iterations
        """
    @quick_step_iterations.setter
    def quick_step_iterations(self, value: typing.Any) -> None:
        ...
    @property
    def radial_error_edges(self) -> typing.Any:
        """
        11 bin edges, m; [1] must equal reach_tolerance
        """
    @radial_error_edges.setter
    def radial_error_edges(self, value: typing.Any) -> None:
        ...
    @property
    def reach_tolerance(self) -> typing.Any:
        """
        m, target reached when the hand is closer than this
        """
    @reach_tolerance.setter
    def reach_tolerance(self, value: typing.Any) -> None:
        ...
    @property
    def rest_posture(self) -> typing.Any:
        """
        (shoulder, elbow) rad; reset() draws the posture around it
        """
    @rest_posture.setter
    def rest_posture(self, value: typing.Any) -> None:
        ...
    @property
    def shoulder_position(self) -> typing.Any:
        """
        shoulder joint centre (x, y), m, body frame
        """
    @shoulder_position.setter
    def shoulder_position(self, value: typing.Any) -> None:
        ...
    @property
    def shoulder_range(self) -> typing.Any:
        """
        shoulder joint range (lower, upper), rad
        """
    @shoulder_range.setter
    def shoulder_range(self, value: typing.Any) -> None:
        ...
    @property
    def step_sizes(self) -> typing.Any:
        """
        equilibrium step of each command bit, rad
        """
    @step_sizes.setter
    def step_sizes(self, value: typing.Any) -> None:
        ...
    @property
    def stiffness(self) -> typing.Any:
        """
        joint stiffness K, N m/rad (S&MI 1994)
        """
    @stiffness.setter
    def stiffness(self, value: typing.Any) -> None:
        ...
    @property
    def target_x_edges(self) -> typing.Any:
        """
        11 bin edges, m
        """
    @target_x_edges.setter
    def target_x_edges(self, value: typing.Any) -> None:
        ...
    @property
    def target_y_edges(self) -> typing.Any:
        """
        11 bin edges, m
        """
    @target_y_edges.setter
    def target_y_edges(self, value: typing.Any) -> None:
        ...
    @property
    def time_step(self) -> typing.Any:
        """
        physics step (ODE and eigen), s
        """
    @time_step.setter
    def time_step(self, value: typing.Any) -> None:
        ...
    @property
    def transition_time(self) -> typing.Any:
        """
        minimum-jerk equilibrium transition at the start of a movement, s
        """
    @transition_time.setter
    def transition_time(self, value: typing.Any) -> None:
        ...
    @property
    def upper_arm_com(self) -> typing.Any:
        """
        m from the shoulder (S&MI 1994)
        """
    @upper_arm_com.setter
    def upper_arm_com(self, value: typing.Any) -> None:
        ...
    @property
    def upper_arm_inertia(self) -> typing.Any:
        """
        kg m^2 about the COM (S&MI 1994)
        """
    @upper_arm_inertia.setter
    def upper_arm_inertia(self, value: typing.Any) -> None:
        ...
    @property
    def upper_arm_length(self) -> typing.Any:
        """
        m (Shadmehr & Mussa-Ivaldi 1994)
        """
    @upper_arm_length.setter
    def upper_arm_length(self, value: typing.Any) -> None:
        ...
    @property
    def upper_arm_mass(self) -> typing.Any:
        """
        kg (S&MI 1994)
        """
    @upper_arm_mass.setter
    def upper_arm_mass(self, value: typing.Any) -> None:
        ...
    @property
    def use_quick_step(self) -> typing.Any:
        """
        dWorldQuickStep instead of dWorldStep (ODE physics only)
        """
    @use_quick_step.setter
    def use_quick_step(self, value: typing.Any) -> None:
        ...
    @property
    def velocity_edges(self) -> typing.Any:
        """
        7 bin edges, rad/s
        """
    @velocity_edges.setter
    def velocity_edges(self, value: typing.Any) -> None:
        ...
class ArmWorld:
    """
    The World of the paper's reaching simulation: a two-link human arm, sensed as the 246-bit state
    of Table I. ArmWorld(seed=0, params=None, **fields): fields override params (an ArmParams,
    default ArmParams()); physics="eigen" (closed-form) or "ode" (the reference) picks the
    integration. One step() is one movement. Safe to call from any thread (one lock per world;
    step() releases the GIL). See docs/world.md.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __copy__(self) -> ArmWorld:
        """
        An independent world that continues exactly like this one (replay of the calls since reset).
        """
    def __deepcopy__(self, memo: typing.Any) -> ArmWorld:
        """
        Same as __copy__: a world owns no Python objects.
        """
    def __getstate__(self) -> tuple:
        ...
    def __init__(self, seed: typing.SupportsIndex = 0, params: typing.Any = None, **kwargs) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.Any) -> None:
        ...
    def goal_mask(self) -> numpy.typing.NDArray[numpy.bool]:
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
    def layout(self) -> list:
        """
        The groups of the state in Table I order: dicts with name, start, stop, edges, unit, kind.
        """
    def reset(self, seed: typing.SupportsIndex | None = None) -> numpy.typing.NDArray[numpy.bool]:
        """
        New initial posture (from seed, an int in [0, 2**64), else the last seed), task at its first target; returns the state.
        """
    def sense(self, command: typing.Any = None) -> numpy.typing.NDArray[numpy.bool]:
        """
        The state sensed now (no movement), with the 16 given command bits.
        """
    def set_joint_state(self, angles: typing.Any, velocities: typing.Any = (0.0, 0.0), equilibrium: typing.Any = None) -> None:
        """
        Put the arm at joint angles (rad) with velocities (rad/s); equilibrium defaults to the angles.
        """
    def set_task(self, targets: typing.Any) -> None:
        """
        Replace the task (list of (x, y) in m) and start at its first target.
        """
    def simulate_steps(self, n: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Advance n physics steps (of time_step) with the equilibrium held; n is at most
        10,000,000 (ValueError above: the call cannot be interrupted).
        """
    def step(self, command: typing.Any = None) -> numpy.typing.NDArray[numpy.bool]:
        """
        One movement. command: bool array of 246 (only command bits set) or of the 16 command bits; None = no command. Returns the state sensed at the end.
        """
    @property
    def command_mask(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        True on the 16 command bits.
        """
    @property
    def info(self) -> dict:
        """
        The last step: hand, elbow, joint_angles, joint_velocities, equilibrium, target, target_index, reached, distance, iteration.
        """
    @property
    def joint_angles(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Shoulder and elbow angles now, rad (world internals: for logging, not for the learner).
        """
    @property
    def joint_velocities(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Shoulder and elbow angular velocities now, rad/s (world internals, like joint_angles).
        """
    @property
    def n_bits(self) -> int:
        """
        Bits in a state: 246 (paper, Table I).
        """
    @property
    def params(self) -> ArmParams:
        """
        A copy of the parameters.
        """
    @property
    def physics(self) -> str:
        """
        How the dynamics are integrated: 'eigen' (closed-form) or 'ode' (the reference).
        """
    @property
    def state(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        The last sensed state (1-D bool array of n_bits), as reset()/step() returned it.
        """
    @property
    def step_sizes(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Equilibrium step of each of the 4 command bits per direction, rad.
        """
    @property
    def target_index(self) -> int:
        """
        Index of the target the next step is judged against.
        """
    @property
    def task(self) -> tuple:
        """
        The current task: a tuple of (x, y) targets in metres, body frame.
        """
class ArmBatch:
    """
    n independent arm worlds stepped in one call. ArmBatch(seeds, params=None, **fields): seeds is
    a sequence of seeds (arm i is ArmWorld(seeds[i], params)) or a number n (seeds 0..n-1). step()
    takes an (n, 16) array of command bits and returns the (n, 246) states; arm i's row is exactly
    what ArmWorld(seeds[i]).step would return. Safe to call from any thread. docs/world.md.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __init__(self, seeds: typing.Any, params: typing.Any = None, **kwargs) -> None:
        ...
    def __len__(self) -> int:
        """
        The number of arms.
        """
    def __repr__(self) -> str:
        ...
    def arm_info(self, arm: typing.SupportsInt | typing.SupportsIndex) -> dict:
        """
        ArmWorld.info of one arm.
        """
    def reset(self, seeds: typing.Any = None) -> numpy.typing.NDArray[numpy.bool]:
        """
        Reset every arm (with new seeds, one per arm, else each arm's last seed); returns the (n, 246) states.
        """
    def reset_arm(self, arm: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsIndex | None = None) -> numpy.typing.NDArray[numpy.bool]:
        """
        Reset one arm (with seed, else its last seed); returns its state.
        """
    def set_task(self, targets: typing.Any, arm: typing.Any = None) -> None:
        """
        Replace the task (list of (x, y) in m) of every arm, or of one arm; it starts at its first target.
        """
    def step(self, commands: typing.Any) -> numpy.typing.NDArray[numpy.bool]:
        """
        One movement of every arm: commands (n, 16) command bits (or (n, 246) with only those set); returns the (n, 246) states. If an arm blows up, every other arm still moves, then SimulationError names it.
        """
    @property
    def info(self) -> dict:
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
    def physics(self) -> str:
        """
        'eigen' or 'ode' (the same for every arm).
        """
    @property
    def reached(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (n,) bool: whether each arm's last movement ended within reach_tolerance of its target.
        """
    @property
    def target_index(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (n,) index of the target each arm's next step is judged against.
        """
class PCG64Random:
    """
    numpy's default random generator (np.random.default_rng(seed): SeedSequence seeding, the PCG64
    bit generator, Generator.random()) written anew in C++ (becca::agent::PCG64): for the same seed
    or state it draws numpy's numbers bit for bit. It is the generator of the C++ learner (issue 34);
    its state is numpy's PCG64 state dict, so a numpy Generator's state continues here and back.
    Not thread-safe on its own (as numpy's); pickles and copies by its state.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def from_state(state: dict[str, typing.Any]) -> PCG64Random:
        """
        A generator continuing from numpy's PCG64 state dict (bit_generator.state).
        """
    def __getstate__(self) -> dict:
        ...
    def __init__(self, seed: typing.SupportsIndex | collections.abc.Sequence[typing.SupportsIndex] | None = None) -> None:
        """
        A generator seeded as np.random.default_rng(seed): an int >= 0 (any size), a sequence of
        them, or None (128 bits from the operating system).
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: dict) -> None:
        """
        Pickles as its state dict (so copy.deepcopy and multiprocessing work).
        """
    def advance(self, delta: typing.SupportsIndex) -> None:
        """
        PCG64.advance(delta): jump delta steps ahead (modulo 2**128); a buffered 32-bit half is dropped.
        """
    def jumped(self, jumps: typing.SupportsIndex = 1) -> PCG64Random:
        """
        PCG64.jumped(jumps): a new generator jumps * 210306068529402873165736369884012333109 steps
        ahead (jumps < 2**64).
        """
    def random(self, size: typing.SupportsIndex | None = None) -> float | numpy.typing.NDArray[numpy.float64]:
        """
        Generator.random(): a float in [0, 1) (53 random bits), or a float64 array of `size` of them.
        """
    def random_raw(self, size: typing.SupportsIndex | None = None) -> int | numpy.typing.NDArray[numpy.uint64]:
        """
        PCG64.random_raw(): the next 64-bit output as an int, or a uint64 array of `size` of them.
        """
    @property
    def state(self) -> dict:
        """
        numpy's PCG64 state dict: {'bit_generator': 'PCG64', 'state': {'state', 'inc'}, 'has_uint32',
        'uinteger'}. Setting it checks every field (ValueError/TypeError naming it).
        """
    @state.setter
    def state(self, state: dict[str, typing.Any]) -> None:
        ...
class ExplorationSchedule:
    """
    The Planner's exploration schedule in C++ (becca::agent::ExplorationSchedule): the probability
    of exploring although a good plan exists, end + (start - end) * 0.5 ** (step / half_life).
    Gives bc.ExplorationSchedule's numbers bit for bit; the C++ Planner's schedule.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def constant(epsilon: typing.SupportsFloat | typing.SupportsIndex) -> ExplorationSchedule:
        """
        A schedule that is `epsilon` at every step.
        """
    def __call__(self, step: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        The exploration probability at decision number `step` (0-based, an int >= 0).
        """
    def __getstate__(self) -> tuple[float, float, float]:
        ...
    def __init__(self, start: typing.SupportsFloat | typing.SupportsIndex = 0.3, end: typing.SupportsFloat | typing.SupportsIndex = 0.05, half_life: typing.SupportsFloat | typing.SupportsIndex = 2000.0) -> None:
        """
        start, end: probabilities in [0, 1]; half_life: steps, finite and > 0 (else ValueError).
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: tuple) -> None:
        """
        Pickles as (start, end, half_life).
        """
    @property
    def end(self) -> float:
        """
        Long-run exploration probability.
        """
    @property
    def half_life(self) -> float:
        """
        Steps for the distance to `end` to halve.
        """
    @property
    def start(self) -> float:
        """
        Exploration probability at step 0.
        """
class ContextProjection:
    """
    The context projection (the Agent's context_mask; docs/agent.md, "Context projection"), in C++
    (becca::agent::ContextProjection): when the engine stores a goal-reaching history, every tail of it
    goes to the library with its first element reduced to the mask's bits (an empty one is left out).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex, mask: typing.Any) -> None:
        """
        n_bits: 1..MAX_BITS; mask: a bool array of n_bits with a bit set (else ValueError).
        """
    def __repr__(self) -> str:
        ...
    def after_observe(self, engine: Engine, event: typing.Any) -> int:
        """
        After engine.observe returned `event`: on "stored", adds the projected tails of the engine's
        history to its library. Returns how many were passed to add (0 for any other event). ValueError if
        the engine's n_bits differs.
        """
    @property
    def events(self) -> tuple[str]:
        """
        The engine events after_observe acts on: ("stored",).
        """
    @property
    def mask(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        The context bits (a read-only bool array of n_bits).
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
class CoarseRecordingView:
    """
    The coarse recording view (the Agent's coarse_record_view; docs/algorithm.md, "Coarse recording
    view"), in C++ (becca::agent::CoarseRecordingView): counts the bit pairs of every state (counts, a
    CoActivation) and at steps first_update x 2**k sets the engine's recording view to the non-command
    bits that refine no coarser bit, unless held (by a goal replay with hold_view).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def checked_rule(rule: dict) -> dict:
        """
        `rule` over default_rule(), checked (ValueError naming the key), as a new dict.
        """
    @staticmethod
    def default_rule() -> dict:
        """
        The rule's keys and defaults (the "learned" preset's rule), as a dict.
        """
    def __init__(self, rule: dict, n_bits: typing.SupportsInt | typing.SupportsIndex, command_mask: typing.Any, counts: typing.Any = None) -> None:
        """
        rule: a dict of the keys of default_rule() (missing ones take its values; ValueError naming the key
        otherwise); counts: the CoActivation to count in (None: a new one).
        """
    def __repr__(self) -> str:
        ...
    def before_observe(self, state: typing.Any, engine: Engine, steps: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Counts `state`'s bit pairs; at a due step (the agent's step count), unless held, sets the engine's
        recording view (update).
        """
    def due(self, steps: typing.SupportsInt | typing.SupportsIndex) -> bool:
        """
        True at the steps where the view is recomputed: first_update x 2**k.
        """
    def update(self, engine: Engine) -> None:
        """
        Sets the engine's recording view to the coarse view of the counts (first element: the view; the
        others: the view and the command bits), or with only_if_refined back to whole states when it
        leaves out no bit. Nothing if the view is empty or already set.
        """
    @property
    def counts(self) -> typing.Any:
        """
        The bit-pair counts (a CoActivation).
        """
    @property
    def held(self) -> bool:
        """
        True while a goal replay holds the engine's view (updates are skipped).
        """
    @held.setter
    def held(self, held: bool) -> None:
        ...
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def rule(self) -> dict:
        """
        The rule in effect (a new dict).
        """
class LearnedProjection:
    """
    The learned projection (the Agent's learned_context; docs/agent.md, "The default agent"), in C++
    (becca::agent::LearnedProjection): counts every state's bits (statistics, a BitStatistics); on
    "stored" and "success" counts the judged history as goal-history states and adds its tails with
    their first element reduced to the bits the projection keeps; with per_goal keeps each goal's
    goal-history counts apart; with narrow_after narrows plans that fail (PlanNarrowing).
    """
    SLOW_MIN_INTERVALS: typing.ClassVar[int] = 20
    SLOW_MIN_SHARE: typing.ClassVar[float] = 0.95
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def checked_rule(rule: dict) -> dict:
        """
        `rule` over the off defaults, checked (ValueError naming the key), as a new dict: max_frequency
        only when given, by_lift min_lift > 0 unless given, 'within' as given.
        """
    @staticmethod
    def default_rule() -> dict:
        """
        The "learned" preset's rule (LEARNED_CONTEXT), as a dict.
        """
    def __init__(self, rule: dict, n_bits: typing.SupportsInt | typing.SupportsIndex, command_mask: typing.Any, statistics: typing.Any = None) -> None:
        """
        rule: a dict of the keys of default_rule() and optionally 'within' (a bool mask: the bits a context
        may keep); missing keys are off (ValueError naming a bad key); statistics: the BitStatistics to
        count in (None: new ones).
        """
    def __repr__(self) -> str:
        ...
    def _restore(self, saved: _SavedLearnedProjection) -> None:
        """
        Restores an opaque saved state (from _saved or bc.NativeAgent._saved).
        """
    def _saved(self) -> _SavedLearnedProjection:
        """
        The saved state (an opaque C++ value).
        """
    def after_decision(self, engine: Engine, decision: typing.Any, kind: typing.Any) -> bool:
        """
        narrow_after: learns from the plan the engine has just judged, then notes the plan `decision` starts
        (kind "follow": decision.plan; "follow_chain": a chain segment). Nothing without narrow_after.
        """
    def after_observe(self, engine: Engine, event: typing.Any) -> int:
        """
        Learns from the history the engine has just judged (on "stored" and "success"); returns how many
        tails were passed to library.add.
        """
    def before_observe(self, state: typing.Any) -> None:
        """
        Counts `state`'s bits.
        """
    def get_state(self) -> dict:
        """
        The goals set aside (masks packed as numpy.packbits(axis=1), goal_states, goal_counts), oldest first,
        and with narrow_after the narrowing (plans, successes, starts packed, followed, narrowed).
        """
    def on_goal(self, old_masks: typing.Any, new_masks: typing.Any) -> None:
        """
        The goal changed (bool masks (k, n_bits)): with per_goal, the goal-history counts switch to the new
        goal's.
        """
    def set_state(self, state: typing.Any) -> None:
        """
        Restores what get_state returned; ValueError (and nothing changed) for anything that does not fit.
        """
    @property
    def MAX_GOALS(self) -> int:
        """
        The most goals whose counts are set aside (256); beyond, the one left longest ago is forgotten.
        """
    @MAX_GOALS.setter
    def MAX_GOALS(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def command_mask(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        The command bits (a bool array).
        """
    @property
    def events(self) -> tuple[str, str]:
        """
        The engine events after_observe acts on: ("stored", "success").
        """
    @property
    def exclude(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        The bits a context never keeps: the command bits and those outside 'within'.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def narrow_after(self) -> int:
        """
        The rule's narrow_after (0: no narrowing).
        """
    @property
    def narrow_slow(self) -> bool:
        """
        The rule's narrow_slow.
        """
    @property
    def narrowed(self) -> int:
        """
        Narrowed copies added so far.
        """
    @property
    def rule(self) -> dict:
        """
        The rule in effect (a dict).
        """
    @property
    def statistics(self) -> typing.Any:
        """
        The bit counts (a BitStatistics).
        """
class GoalReplay:
    """
    The goal-group replay (the Agent's goal_replay; docs/algorithm.md, "Goal-group replay"), in C++
    (becca::agent::GoalReplay): keeps the last `history` states; when the goal changes, records them
    again over the union of the goal bits' one-hot groups and (set_view) records over it from then on.
    """
    MAX_HISTORY: typing.ClassVar[int] = 1048576
    MAX_REACHED: typing.ClassVar[int] = 256
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def checked_rule(rule: dict) -> dict:
        """
        `rule` over default_rule(), checked (ValueError naming the key), as a new dict.
        """
    @staticmethod
    def default_rule() -> dict:
        """
        The rule's keys and defaults (the "learned" preset's rule, GOAL_REPLAY), as a dict.
        """
    def __init__(self, rule: dict, n_bits: typing.SupportsInt | typing.SupportsIndex, command_mask: typing.Any, coarse: typing.Any = None) -> None:
        """
        rule: a dict of the keys of default_rule() (missing ones take its values; ValueError naming the key
        otherwise); coarse: the CoarseRecordingView whose counts it shares and holds (None: own counts).
        """
    def __repr__(self) -> str:
        ...
    def _restore(self, saved: _SavedGoalReplay) -> None:
        """
        Restores an opaque saved state (from _saved or bc.NativeAgent._saved).
        """
    def _saved(self) -> _SavedGoalReplay:
        """
        The saved state (an opaque C++ value; its own counts apart).
        """
    def _was_reached(self, goal: typing.Any) -> bool:
        """
        Whether `goal` (a Goal, its masks in order) is among the goals reached.
        """
    def after_observe(self, state: typing.Any, goal: typing.Any) -> None:
        """
        With scoped: notes `goal` (a Goal) as reached once `state` satisfies it.
        """
    def before_observe(self, state: typing.Any) -> None:
        """
        Keeps `state` (and counts it, with own counts).
        """
    def get_state(self) -> dict:
        """
        The kept states (oldest first, packed as numpy.packbits(axis=1)), their flags, seen, next_starts,
        view, coarse_held, reached, goal_reached and, with own counts, the counts.
        """
    def groups(self, masks: typing.Any) -> numpy.typing.NDArray[numpy.bool]:
        """
        G: the union of the one-hot groups of the bits set in `masks` (a goal bit whose group is not found
        counts alone), a bool array.
        """
    def on_goal(self, goal: typing.Any, engine: Engine) -> int:
        """
        The replay for a new goal (a Goal); returns the number of windows added.
        """
    def recent(self) -> tuple:
        """
        The kept states, oldest first, and their episode-start flags (two arrays).
        """
    def reset(self) -> None:
        """
        An episode ends: no replayed window spans this point.
        """
    def set_state(self, state: dict) -> None:
        """
        Restores what get_state returned; ValueError for shapes or values that do not fit.
        """
    @property
    def base_view(self) -> typing.Any:
        """
        The caller's recording view (a RecordingView, or None), restored on leaving a replay's view.
        """
    @base_view.setter
    def base_view(self, view: typing.Any) -> None:
        ...
    @property
    def coarse(self) -> typing.Any:
        """
        The coarse recording view it shares counts with, or None.
        """
    @property
    def counts(self) -> typing.Any:
        """
        The bit-pair counts (a CoActivation).
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def own_counts(self) -> bool:
        """
        True when the replay counts the states itself (no coarse recording view).
        """
    @property
    def reached(self) -> list:
        """
        With scoped: the goals (bool masks (k, n_bits)) an observed state satisfied, oldest first.
        """
    @property
    def rule(self) -> dict:
        """
        The rule in effect (a new dict).
        """
    @property
    def view(self) -> typing.Any:
        """
        The last G replayed (a bool array), or None.
        """
class Planner:
    """
    becca::agent::Planner, the built-in Planner's rule in C++ (bc.Planner uses it; docs/agent.md,
    "The Planner"). choose() returns a `decision_type` (bc.planner.Decision).
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    def __init__(self, decision_type: typing.Any, *, discount: typing.SupportsFloat | typing.SupportsIndex = 0.8, failure_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, min_score: typing.SupportsFloat | typing.SupportsIndex = 0.0, chains: bool = False, max_hops: typing.SupportsInt | typing.SupportsIndex = 3, node_budget: typing.SupportsInt | typing.SupportsIndex = 2000, max_chains: typing.SupportsInt | typing.SupportsIndex = 8, work_budget: typing.SupportsInt | typing.SupportsIndex = 0, replan: bool = False, chain_cache: bool = False, chain_backoff: typing.SupportsInt | typing.SupportsIndex = 0, chain_interval: typing.SupportsInt | typing.SupportsIndex = 0, exploration_start: typing.SupportsFloat | typing.SupportsIndex = 0.3, exploration_end: typing.SupportsFloat | typing.SupportsIndex = 0.05, exploration_half_life: typing.SupportsFloat | typing.SupportsIndex = 2000.0, discount_power: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] | None = None, hazard_weight: typing.SupportsFloat | typing.SupportsIndex = 1.0, hazard_explore_with_goal: bool = True, hazard_goal_explore_horizon: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        A Planner with the given parameters (PlannerConfig; ValueError naming a bad one).
        discount_power: None (std::pow) or the 17 entries of discount ** (k - 1).
        """
    def choose(self, engine: typing.Any, state: typing.Any, goal: typing.Any, commands: typing.Any, rng: typing.Any) -> typing.Any:
        """
        The decision for now (a decision_type): the Engine has observed `state`; `goal` is the
        agent's goal, `commands` the action set, `rng` a numpy Generator (or a PCG64Random).
        """
    def choose_with_hazard(self, engine: typing.Any, state: typing.Any, goal: typing.Any, commands: typing.Any, rng: typing.Any, hazard: typing.Any) -> typing.Any:
        """
        choose() with a hazard (beyond the paper; docs/algorithm.md, "Hazards"): `goal` may be None,
        `hazard` is a Goal or its masks (None: choose() itself, which then needs a goal).
        """
    def drop_chain(self) -> None:
        """
        Forget the chain being followed, the cached empty searches and the search waits.
        """
    def get_state(self) -> dict:
        """
        The state as bc.Planner.get_state returns it.
        """
    def reset(self) -> None:
        """
        Forget the last decision and any chain (caches and the clock are kept).
        """
    def set_exploration(self, start: typing.SupportsFloat | typing.SupportsIndex, end: typing.SupportsFloat | typing.SupportsIndex, half_life: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Replace the exploration schedule.
        """
    def set_state(self, *, steps: typing.SupportsInt | typing.SupportsIndex, last_decision: str | None, last_plan_id: typing.SupportsInt | typing.SupportsIndex | None, subgoal: typing.Any, chain_rest: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], chain_final_steps: typing.SupportsInt | typing.SupportsIndex, chains_started: typing.SupportsInt | typing.SupportsIndex, junctions_reached: typing.SupportsInt | typing.SupportsIndex, follow_steps: typing.SupportsInt | typing.SupportsIndex, replans: typing.SupportsInt | typing.SupportsIndex, empty_searches: typing.SupportsInt | typing.SupportsIndex, skip_searches: typing.SupportsInt | typing.SupportsIndex, next_search: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Restore a state (fields as get_state's; ValueError naming a field out of bounds).
        """
    @property
    def cached_sequences(self) -> int:
        """
        Sequences whose copy the Planner holds.
        """
    @property
    def chain_final_steps(self) -> int:
        """
        Steps to the goal of the chain's last sequence.
        """
    @property
    def chain_rest(self) -> tuple:
        """
        Ids of the chain's sequences still to come (a tuple).
        """
    @property
    def chains_started(self) -> int:
        """
        Chains whose first sequence was followed.
        """
    @property
    def discount_power(self) -> list[float]:
        """
        discount ** (k - 1) for k = 0..16, as a list.
        """
    @property
    def follow_steps(self) -> int:
        """
        steps_to_goal of the direct plan followed.
        """
    @property
    def junctions_reached(self) -> int:
        """
        Sub-goals reached.
        """
    @property
    def last_decision(self) -> typing.Any:
        """
        The last decision's kind, or None.
        """
    @property
    def last_plan_id(self) -> typing.Any:
        """
        The plan the last decision started or continued, or None.
        """
    @property
    def replans(self) -> int:
        """
        Followed plans replaced by a shorter one.
        """
    @property
    def steps(self) -> int:
        """
        Decisions made so far.
        """
    @property
    def subgoal(self) -> typing.Any:
        """
        The sub-goal of the chain segment followed (a bc.Goal), or None.
        """
class NativeAgent:
    """
    The S-Learning Agent in C++ (becca::agent::Agent, cpp/include/becca/agent/agent.hpp): the step, the goal
    and the reset of bc.Agent with its built-in Planner, for a preset ("learned", the default, or "paper").
    For the same seed and states it returns the commands bc.Agent.for_world(world, seed=seed, preset=preset)
    returns (tests/python/agent/test_native_agent.py). Saving, pickling and other Planners are bc.Agent's.
    """
    @staticmethod
    def __reduce_ex__(*args, **kwargs):
        """
        (self: object, protocol: typing.SupportsInt | typing.SupportsIndex) -> object
        
        Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort).
        """
    @staticmethod
    def from_bytes(data: bytes) -> NativeAgent:
        """
        The agent of an agent file (version 2) given as bytes; ValueError naming what is wrong for
        anything else (a damaged file, version 1 or a newer version, another kind of file).
        """
    @staticmethod
    def load(path: typing.Any) -> NativeAgent:
        """
        The agent of the agent file at path (as from_bytes; OSError if it cannot be read).
        """
    @staticmethod
    def preset_config(name: str) -> dict:
        """
        A preset's configuration (AgentConfig::paper() / learned()), as the config dict.
        """
    def __init__(self, n_bits: typing.SupportsInt | typing.SupportsIndex, command_mask: typing.Any, goal: typing.Any, seed: typing.Any = None, preset: str = 'learned', commands: typing.Any = None, discount_power: typing.Any = None, *, engine: typing.Any = None, planner: typing.Any = None, context_mask: typing.Any = None, record_view: typing.Any = None, observation_mask: typing.Any = None, hazard: typing.Any = None, learned_context: typing.Any = None, learned_within: typing.Any = None, coarse_record_view: typing.Any = None, goal_replay: typing.Any = None) -> None:
        """
        n_bits: 1..MAX_BITS; command_mask: bool (n_bits,); goal: a bc.Goal or masks; seed: int >= 0 (numpy's
        default_rng(seed) stream) or None; preset: "learned" (also "default", "auto") or "paper";
        commands: the action set (n_commands, n_bits) or None (the no-op and each command bit);
        discount_power: 17 floats replacing the preset's discount table (AgentConfig's planner.discount_power),
        or None. Keywords over the preset: engine, planner (dicts of bc.Agent's engine and Planner parameters;
        record_view needs engine={'record': True}; a planner discount drops the preset's NumPy table),
        context_mask, record_view, observation_mask (bool masks of n_bits, or None); hazard: the states to
        avoid (a bc.Goal or masks, or None; goal may then be None); learned_context, coarse_record_view,
        goal_replay: the parts' rules (dicts as bc.Agent checks them), False (off) or None (the preset's);
        learned_within: learned_context's within mask or None. ValueError naming the parameter for bad input.
        """
    def _restore(self, name: str, saved: typing.Any) -> None:
        """
        Restore a part from an opaque saved state (a Python part object's _saved).
        """
    def _saved(self, name: str) -> typing.Any:
        """
        A part's saved state, opaque (bit_statistics, co_activation, learned_projection, goal_replay;
        coarse_record_view: its held flag), or None when the part is off.
        """
    def _set_max_goals(self, n: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        The learned projection's MAX_GOALS.
        """
    def drop_chain(self) -> None:
        """
        The Planner's drop_chain.
        """
    def engine_bytes(self) -> bytes:
        """
        The Agent's engine as the bytes _core.Engine.to_bytes() writes (the engine part of an agent
        file; Engine.from_bytes reads them).
        """
    def planner_state(self) -> dict:
        """
        The Planner's state as bc.Planner.get_state returns it.
        """
    def reset(self) -> None:
        """
        A new episode (as bc.Agent.reset).
        """
    def reset_planner(self) -> None:
        """
        The Planner's reset alone.
        """
    def restore(self, goal: typing.Any, hazard: typing.Any, steps: typing.SupportsInt | typing.SupportsIndex, projections_added: typing.SupportsInt | typing.SupportsIndex, last_event: typing.Any) -> None:
        """
        Put back the goal, the hazard and the counters as saved (bc.Agent.set_state): nothing is cancelled.
        """
    def save(self, path: typing.Any, extras: typing.Any = None) -> None:
        """
        Writes to_bytes(extras) to path through a temporary file and a rename (OSError if it cannot).
        """
    def set_commands(self, commands: typing.Any) -> None:
        """
        Replace the action set (bool (n_commands >= 1, n_bits), only command bits; ValueError otherwise).
        """
    def set_exploration(self, start: typing.SupportsFloat | typing.SupportsIndex, end: typing.SupportsFloat | typing.SupportsIndex, half_life: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Replace the Planner's exploration schedule (the clock is kept).
        """
    def set_planner_state(self, *, steps: typing.SupportsInt | typing.SupportsIndex, last_decision: str | None, last_plan_id: typing.SupportsInt | typing.SupportsIndex | None, subgoal: typing.Any, chain_rest: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], chain_final_steps: typing.SupportsInt | typing.SupportsIndex, chains_started: typing.SupportsInt | typing.SupportsIndex, junctions_reached: typing.SupportsInt | typing.SupportsIndex, follow_steps: typing.SupportsInt | typing.SupportsIndex, replans: typing.SupportsInt | typing.SupportsIndex, empty_searches: typing.SupportsInt | typing.SupportsIndex, skip_searches: typing.SupportsInt | typing.SupportsIndex, next_search: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        Restore the Planner's state (bc.Planner.set_state's fields).
        """
    def step(self, state: typing.Any) -> numpy.typing.NDArray[numpy.bool]:
        """
        One step: observe state (bool, n_bits), learn, plan; returns the command (a new bool array).
        """
    def to_bytes(self, extras: typing.Any = None) -> bytes:
        """
        The agent file (version 2) of this agent: everything to continue exactly (the arguments, the
        state, the engine). extras: a dict of str -> bytes kept in the file and given back unread by
        from_bytes / load (file_extras), or None. ValueError for extras beyond the limits.
        """
    @property
    def cached_sequences(self) -> int:
        """
        Sequences whose copy the Planner holds.
        """
    @property
    def chain_rest(self) -> tuple:
        """
        Ids of the chain's sequences still to come (a tuple).
        """
    @property
    def config(self) -> dict:
        """
        The configuration in effect (engine, recording, planner, learned_context,
        coarse_record_view, goal_replay), as a dict.
        """
    @property
    def discount_power(self) -> list[float]:
        """
        The Planner's discount table, discount ** (k - 1) for k = 0..16.
        """
    @property
    def engine(self) -> Engine:
        """
        The Agent's engine: a bc.Engine that is a view of it (live; it keeps the Agent alive and
        shares its lock). Setting a bc.Engine of the same n_bits copies it in (the Planner's caches
        restart).
        """
    @engine.setter
    def engine(self, engine: Engine) -> None:
        ...
    @property
    def file_extras(self) -> dict:
        """
        The extras of the file this agent was loaded from (a dict of str -> bytes;
        empty for an agent made by the constructor).
        """
    @property
    def goal(self) -> typing.Any:
        """
        The goal (a new bc.Goal); setting masks that differ cancels the plan, drops the chain,
        switches the per-goal counts and runs the goal replay, as bc.Agent's setter. None: no goal
        (only with a hazard).
        """
    @goal.setter
    def goal(self, goal: typing.Any) -> None:
        ...
    @property
    def hazard(self) -> typing.Any:
        """
        The states to avoid (a new bc.Goal), or None; as bc.Agent.hazard (changing it cancels
        nothing; None only with a goal).
        """
    @hazard.setter
    def hazard(self, hazard: typing.Any) -> None:
        ...
    @property
    def last_decision(self) -> typing.Any:
        """
        The Planner's last decision ("follow", "continue", ...), or None.
        """
    @property
    def last_event(self) -> typing.Any:
        """
        The engine's event for the last state ("none", "stored", ...), or None.
        """
    @property
    def last_plan_id(self) -> typing.Any:
        """
        Id of the plan the last decision started or continued, or None.
        """
    @property
    def library_size(self) -> int:
        """
        Sequences in the engine's library.
        """
    @property
    def n_bits(self) -> int:
        """
        Bits per state.
        """
    @property
    def projections_added(self) -> int:
        """
        Projected tails passed to the library (as bc.Agent.projections_added).
        """
    @property
    def rng_state(self) -> dict:
        """
        The Agent's PCG64 state as numpy's dict (bc.Agent.rng.bit_generator.state's form; the
        same stream: after the same steps it equals the Python Agent's). Settable from such a dict.
        """
    @rng_state.setter
    def rng_state(self, state: typing.Any) -> None:
        ...
    @property
    def steps(self) -> int:
        """
        Number of step calls.
        """
    @property
    def subgoal(self) -> typing.Any:
        """
        The Planner's sub-goal on a chain segment (a new bc.Goal), or None.
        """
def _write_file(path: typing.Any, data: bytes) -> None:
    """
    Writes `data` to `path` as SequenceLibrary.save and Engine.save write their files: through
    a temporary file beside it, flushed to the disk and renamed over it. Refuses (OSError) a
    target that is not a regular file, and (ValueError) a path with a NUL byte. For the
    Python layer's own files (the agent file).
    """
def arm_command_increments(params: ArmParams) -> numpy.typing.NDArray[numpy.float64]:
    """
    Equilibrium increment (rad; shoulder, elbow) each command bit asks for, before clamping: a (16, 2) array, row i for command bit i (ArmWorld::command_increment).
    """
def arm_forward_kinematics(params: typing.Any, joint_angles: typing.Any) -> dict:
    """
    Shoulder, elbow, hand and the two centres of mass (m, body frame) for joint angles (rad).
    """
def arm_hand_positions(params: ArmParams, shoulder: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], elbow: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Hand centres (m, body frame) for joint angles (rad): shoulder and elbow are 1-D arrays of one length n; returns a (2, n) array (x, y). The world's forward kinematics (arm_world.hpp).
    """
MAX_BITS: int = 1024
MAX_SEQUENCE_LENGTH: int = 16
SUBTASK_A: tuple = ((0.0, 0.15), (0.0, 0.45))
SUBTASK_B: tuple = ((0.1, 0.15), (0.1, 0.45))
__version__: str = '0.1.0'
