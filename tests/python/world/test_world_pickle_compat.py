"""An ArmWorld pickled before its saved layout moved into C++ (becca/arm/arm_world_state.hpp)
still loads, continues like the world it came from, and a world pickles to the same bytes.

The bytes below are pickle.dumps(world, protocol=4) of `history()`'s world, written by the
build before that change (commit 9d4eda3)."""
import base64
import pickle

import numpy as np

import becca_cpp as bc

OLD_PICKLE = base64.b64decode(
    "gASV0AUAAAAAAACMD2JlY2NhX2NwcC5fY29yZZSMCEFybVdvcmxklJOUKYGUKEsBfZQojAdwaHlzaWNzlIwFZWlnZW6UjBFz"
    "aG91bGRlcl9wb3NpdGlvbpRdlChHP8XCj1wo9cNHv6mZmZmZmZpljBB1cHBlcl9hcm1fbGVuZ3RolEc/1R64UeuFH4wOZm9y"
    "ZWFybV9sZW5ndGiURz/Vwo9cKPXDjA51cHBlcl9hcm1fbWFzc5RHP/7hR64UeuGMDGZvcmVhcm1fbWFzc5RHP/hR64UeuFKM"
    "DXVwcGVyX2FybV9jb22URz/FHrhR64UfjAtmb3JlYXJtX2NvbZRHP8hR64UeuFKMEXVwcGVyX2FybV9pbmVydGlhlEc/jOB1"
    "9v0h/4wPZm9yZWFybV9pbmVydGlhlEc/k0BOpKjBVYwOc2hvdWxkZXJfcmFuZ2WUR7/WVxhK50SHRz/5IftURC0YhpSMC2Vs"
    "Ym93X3JhbmdllEc/1lcYSudEh0dABPGmxjjQP4aUjBRqb2ludF9saW1pdHNfZW5hYmxlZJSIjAlzdGlmZm5lc3OUXZQoXZQo"
    "R0AuAAAAAAAAR0AYAAAAAAAAZV2UKEdAGAAAAAAAAEdAMAAAAAAAAGVljAdkYW1waW5nlF2UKF2UKEdAAmZmZmZmZkc/7MzM"
    "zMzMzWVdlChHP+zMzMzMzM1HQAMzMzMzMzNlZYwKc3RlcF9zaXplc5RdlChHP6ZXGErnRIdHP7ZXGErnRIdHP8ZXGErnRIdH"
    "P9ZXGErnRIdljA1tb3ZlbWVudF90aW1llEc/2ZmZmZmZmowPdHJhbnNpdGlvbl90aW1llEc/wzMzMzMzM4wJdGltZV9zdGVw"
    "lEc/UGJN0vGp/IwMcmVzdF9wb3N0dXJllF2UKEc/6SH7VEQtGEc/+SH7VEQtGGWMDXBvc3R1cmVfbm9pc2WURz+2VxhK50SH"
    "jA9yZWFjaF90b2xlcmFuY2WURz+keuFHrhR7jA50YXJnZXRfeF9lZGdlc5RdlChHv8zMzMzMzM1Hv8ZmZmZmZmZHv8AAAAAA"
    "AABHv7MzMzMzMzNHv5mZmZmZmZpHP5mZmZmZmZpHP7MzMzMzMzNHP8AAAAAAAABHP8ZmZmZmZmZHP8zMzMzMzM1HP9GZmZmZ"
    "mZpljA50YXJnZXRfeV9lZGdlc5RdlChHAAAAAAAAAABHP664UeuFHrhHP764UeuFHrhHP8cKPXCj1wpHP864UeuFHrhHP9Mz"
    "MzMzMzNHP9cKPXCj1wpHP9rhR64UeuFHP964UeuFHrhHP+FHrhR64UhHP+MzMzMzMzNljBJyYWRpYWxfZXJyb3JfZWRnZXOU"
    "XZQoRwAAAAAAAAAARz+keuFHrhR7Rz+0euFHrhR7Rz++uFHrhR64Rz/EeuFHrhR7Rz/JmZmZmZmaRz/QAAAAAAAARz/TMzMz"
    "MzMzRz/ZmZmZmZmaRz/gAAAAAAAARz/jMzMzMzMzZYwOdmVsb2NpdHlfZWRnZXOUXZQoR8AAAAAAAAAAR7/wAAAAAAAAR7/Q"
    "AAAAAAAARwAAAAAAAAAARz/QAAAAAAAARz/wAAAAAAAAR0AAAAAAAAAAZYwPbWF4X2pvaW50X3NwZWVklEdAWQAAAAAAAIwO"
    "Y29uc3RyYWludF9lcnCURz/JmZmZmZmajA5jb25zdHJhaW50X2NmbZRHPdt839nXvbuMDnVzZV9xdWlja19zdGVwlImMFXF1"
    "aWNrX3N0ZXBfaXRlcmF0aW9uc5RLFHVLBUMIAQAgAAACCACUXZQojA9zZXRfam9pbnRfc3RhdGWUSwMoRz/jMzMzMzMzRz/z"
    "MzMzMzMzRwAAAAAAAAAARz+5mZmZmZmaRz/jMzMzMzMzRz/zMzMzMzMzdJSHlIwOc2ltdWxhdGVfc3RlcHOUSwNLAoeUjAhz"
    "ZXRfdGFza5RLA0c/uZmZmZmZmkc/3MzMzMzMzYaURwAAAAAAAAAARz/gAAAAAAAAhpSGlIeUZXSUYi4="
)


def history():
    """A world with every kind of saved event: steps, set_joint_state, simulate_steps, set_task."""
    world = bc.ArmWorld(seed=5)
    eye = np.eye(16, dtype=bool)
    for i in (0, 5, 9):
        world.step(eye[i])
    world.set_joint_state((0.6, 1.2), (0.0, 0.1))
    world.simulate_steps(2)
    world.set_task([(0.1, 0.45), (0.0, 0.5)])
    world.step(eye[3])
    return world


def test_a_world_pickled_before_loads_and_continues_like_the_original():
    loaded = pickle.loads(OLD_PICKLE)
    original = history()
    assert loaded.task == original.task
    assert np.array_equal(loaded.state, original.state)
    eye = np.eye(16, dtype=bool)
    for i in (2, 7, 12, 14):
        assert np.array_equal(loaded.step(eye[i]), original.step(eye[i]))
    assert np.array_equal(loaded.joint_angles, original.joint_angles)


def test_a_world_pickles_to_the_same_bytes_as_before():
    assert pickle.dumps(history(), protocol=4) == OLD_PICKLE
