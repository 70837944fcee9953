"""voxgrasp: multi-fingered grasp planning from one depth image, from numpy.

    import numpy as np, voxgrasp
    camera = voxgrasp.Camera.from_yaml("scene/camera.yaml")
    planner = voxgrasp.Planner("models/small", starts=4, seed=0)   # models loaded once
    plan = planner.plan(depth, camera, prior="mdn", grasp_type="side")
    plan.theta, plan.palm_pose["camera"], plan.success_probability

Depth images are numpy arrays [height, width]: uint16 millimetres (0 = no reading) or float32
metres, C-contiguous. Errors of the library raise voxgrasp.Error with the messages of the command
line; bad arrays raise TypeError or ValueError. The GIL is released while perceiving, planning and
simulating; one Planner plans for one thread at a time, so give each thread its own.
"""
import os as _os

from . import _voxgrasp
from ._voxgrasp import Camera, Error, Perception, PlanResult, __version__, read_depth  # noqa: F401

# Shipped configs and hands: <prefix>/share/voxgrasp for an installed package (_paths.py, written
# by `cmake --install`), else the source tree the module was built from (compiled in).
try:
    from . import _paths

    _voxgrasp.set_shipped_roots([_os.path.normpath(_os.path.join(_os.path.dirname(__file__), _paths.SHARE))])
except ImportError:
    _voxgrasp.set_shipped_roots([])


def _settings(settings, prefix=""):
    """Keyword settings -> ["KEY=VALUE", ...] as `--set` takes them (nested dicts: dotted keys)."""
    out = []
    for key, value in settings.items():
        name = prefix + key
        if isinstance(value, dict):
            out += _settings(value, name + ".")
        elif isinstance(value, bool):
            out.append(f"{name}={'true' if value else 'false'}")
        elif isinstance(value, (list, tuple)):
            out.append(f"{name}=[{', '.join(repr(v) for v in value)}]")
        else:
            out.append(f"{name}={value!r}" if isinstance(value, float) else f"{name}={value}")
    return out


def _hand_yaml(hand):
    """A hand YAML path, or the name of a shipped hand ("allegro_right")."""
    hand = _os.fspath(hand)
    if hand.endswith((".yaml", ".yml")) or _os.sep in hand:
        return hand
    return _voxgrasp.shipped_hand(hand)


def perceive(depth, camera, **perception_settings):
    """The object `voxgrasp plan` takes in a depth image (the graspable object on the supporting
    plane nearest the image centre; docs/perception.md "Scenes"): object frame
    (camera_from_object, world_from_object), size (metres), the partial 32^3 voxel grid (uint8,
    index i, j, k along object x, y, z), its points. Settings are the `perception:` keys of the
    configs (e.g. above_table_margin=0.008)."""
    return _voxgrasp._perceive(depth, camera, _settings(perception_settings, "perception."))


class Planner(_voxgrasp._Planner):
    """Plans grasps with the models of `models_dir` (classifier.h5, mdn.h5, gmm.h5 as
    `voxgrasp plan --models` reads them), loaded once.

    hand: the name of a shipped hand ("allegro_right") or a hand YAML path.
    plan_settings: the `plan:` keys of `voxgrasp plan` (prior_weight, starts, max_replacements,
    collision_barrier, start_draws, start_lift, collision_geometry, table_clearance, box_margin,
    collision_tolerance, position_margin, palm_above_table, max_iterations), seed, and
    perception={...} for the `perception:` keys.
    """

    def __init__(self, models_dir, hand="allegro_right", **plan_settings):
        perception = plan_settings.pop("perception", {})
        settings = _settings(plan_settings, "plan.") + _settings(perception, "perception.")
        super().__init__(_os.fspath(models_dir), _hand_yaml(hand), settings)

    def plan(self, depth, camera, prior="mdn", grasp_type="side", object=None):
        """A grasp for the object in `depth` (or for `object`, a voxgrasp.perceive result; depth
        may then be None). prior: mdn, gmm or uniform; grasp_type: side or overhead. Returns a
        PlanResult: theta (14, as plan.json's config), joints (dict), palm_pose (4x4 in the object, camera and world
        frames; world is None without a camera pose), success_probability, status, timings."""
        return super().plan(depth, camera, prior, grasp_type, object)


def simulate(plan, scene_dir, judge="both", simulator_config=None, physics_config=None):
    """The simulated outcome of `plan` on the true mesh of a scene folder written by
    `voxgrasp render` (scene.yaml, camera.yaml): {"quasi_static": {...}, "mujoco": {...}} for the
    judges run (judge: quasi_static, mujoco or both), each with outcome and held."""
    return _voxgrasp._simulate(plan, _os.fspath(scene_dir), judge,
                               _os.fspath(simulator_config) if simulator_config else "",
                               _os.fspath(physics_config) if physics_config else "")


__all__ = ["Camera", "Error", "Perception", "PlanResult", "Planner", "perceive", "read_depth", "simulate", "__version__"]
