"""Scenes around the robot, composed with ``mujoco.MjSpec``: flat ground, an incline, a maze.

The robot's MJCF is data (``assets/hexapod.xml``); a scene loads it as a spec and adds the world:
ground (or a tilted plane), walls, lights. Every scene's *ground frame* has its origin under the
robot's start and its x axis along the start heading in the ground plane: trial metrics are
expressed in that frame (for an incline, x runs uphill along the slope).
"""
from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from hexlib.robot import constants as C

if TYPE_CHECKING:
    from hexlib.profiles import Contact

SCENES = ("flat", "incline", "maze")
INCLINE_RANGE_DEG = (0.0, 30.0)
DEFAULT_MAZE = Path(__file__).resolve().parent / "mazes" / "paper.json"  # package data: installed with hexlib


@dataclass(frozen=True)
class Scene:
    """What a trial runs in.

    Attributes:
        kind: "flat", "incline" or "maze".
        incline_deg: slope of the ground (deg); x runs uphill. Only for "incline".
        maze: path of a maze layout (JSON); only for "maze".
    """

    kind: str = "flat"
    incline_deg: float = 0.0
    maze: str | None = None

    def __post_init__(self):
        if self.kind not in SCENES:
            raise ValueError(f"scene must be one of {', '.join(SCENES)}; got {self.kind!r}")
        lo, hi = INCLINE_RANGE_DEG
        if not (np.isfinite(self.incline_deg) and lo <= self.incline_deg <= hi):
            raise ValueError(f"incline_deg must be in [{lo:g}, {hi:g}] degrees; got {self.incline_deg!r}")
        if self.kind != "incline" and self.incline_deg != 0.0:
            raise ValueError(f"incline_deg is only for scene 'incline'; got scene {self.kind!r}")
        if self.kind == "maze" and self.maze is None:
            object.__setattr__(self, "maze", str(DEFAULT_MAZE))
        if self.kind != "maze" and self.maze is not None:
            raise ValueError(f"maze is only for scene 'maze'; got scene {self.kind!r}")

    @property
    def ground_rotation(self) -> np.ndarray:
        """(3, 3) rotation from the ground frame to the world frame."""
        a = math.radians(self.incline_deg)
        # Rotation about world y by −a: the ground's x axis points up the slope (math: the C library's cos and
        # sin on every CPU, see hexlib.libm).
        return np.array([[math.cos(a), 0.0, -math.sin(a)], [0.0, 1.0, 0.0], [math.sin(a), 0.0, math.cos(a)]])


def as_scene(scene: "Scene | str | None" = None, incline_deg: float | None = None) -> Scene:
    """Coerce a scene name (plus optional incline) or a Scene into a Scene."""
    if isinstance(scene, Scene):
        return scene
    if scene is None:
        scene = "incline" if incline_deg else "flat"
    if not isinstance(scene, str):
        raise ValueError(f"scene must be one of {', '.join(SCENES)} or a Scene; got {scene!r}")
    if scene == "incline" and incline_deg is None:
        lo, hi = INCLINE_RANGE_DEG
        raise ValueError(f"incline_deg is required for scene 'incline' (degrees, {lo:g}–{hi:g})")
    return Scene(scene, float(incline_deg or 0.0))


def load_maze(path: str | Path) -> dict:
    """Read a maze layout (JSON: walls as [x0, y0, x1, y1] segments in m, start, goal)."""
    path = Path(path)
    try:
        layout = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ValueError(f"maze layout {path} cannot be read: {err}") from err
    walls = np.asarray(layout.get("walls", []), dtype=float)
    if walls.ndim != 2 or walls.shape[1] != 4 or len(walls) == 0:
        raise ValueError(f"maze layout {path}: 'walls' must be a non-empty list of [x0, y0, x1, y1]")
    layout["walls"] = walls
    return layout


def robot_spec() -> mujoco.MjSpec:
    """A fresh spec of the robot alone (no ground)."""
    return mujoco.MjSpec.from_file(str(C.ROBOT_XML))


def build_spec(scene: Scene, contact: "Contact | None" = None) -> mujoco.MjSpec:
    """The robot plus the world of ``scene``, as a spec (compile with ``.compile()``).

    Args:
        scene: the world.
        contact: a :class:`~hexlib.profiles.Contact` replacing the MJCF's contact and solver
            settings (for ablations), or None to keep them.
    """
    spec = robot_spec()
    world = spec.worldbody
    rot = scene.ground_rotation
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rot.flatten())
    _add_looks(spec)
    world.add_light(name="sun", pos=[0, 0, 0.3], dir=[0, 0, -1],
                    type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, diffuse=[0.5] * 3)
    world.add_geom(name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.5, 0.5, 0.01],
                   quat=quat, material="grid", contype=1, conaffinity=1)
    if scene.kind == "maze":
        _add_walls(world, load_maze(scene.maze))
    # After the robot's own sensors: does the chassis touch the ground (the robot has fallen)?
    belly = spec.add_sensor(name=C.BELLY_SENSOR, type=mujoco.mjtSensor.mjSENS_CONTACT, objtype=mujoco.mjtObj.mjOBJ_GEOM,
                            objname=C.CHASSIS_GEOM, reftype=mujoco.mjtObj.mjOBJ_GEOM, refname="ground")
    belly.intprm[0] = 1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND)
    belly.intprm[2] = 1
    # The robot starts at rest on the ground, heading +x of the ground frame.
    chassis = spec.body(C.ROOT_BODY)
    chassis.pos = rot[:, 2] * C.STANDING_HEIGHT_M
    chassis.quat = quat
    if contact is not None:
        _set_contact(spec, contact)
    return spec


def build_scene_robot_spec(scene: Scene, contact: "Contact | None" = None) -> mujoco.MjSpec:
    """The authors' scene robot (:mod:`hexlib.robot.vrep_walker`) in ``scene``, as a spec.

    The ground is the scene's (friction 1, the robot facing uphill on an incline); a maze's layout, drawn in metres
    at the real scale, is built at the scene's 100 times (:data:`hexlib.robot.bodies.SCENE`'s scale).

    Args:
        scene: the world.
        contact: must be None: the contact is the scene's (the micro body's ablations replace its own).
    """
    from hexlib.robot import bodies
    from hexlib.robot import vrep_walker as V

    if contact is not None:
        raise ValueError(f"contact is for the micro body's ablations; the scene robot has the scene's; got {contact!r}")
    spec = V.walker_spec()
    V.add_ground(spec, scene.incline_deg)
    _add_looks(spec)
    spec.geom(V.GROUND).material = "grid"
    spec.worldbody.add_light(name="sun", pos=[0, 0, 30.0], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
                             diffuse=[0.5] * 3)
    if scene.kind == "maze":
        _add_walls(spec.worldbody, load_maze(scene.maze), bodies.SCENE.scale)
    belly = spec.add_sensor(name=C.BELLY_SENSOR, type=mujoco.mjtSensor.mjSENS_CONTACT, objtype=mujoco.mjtObj.mjOBJ_BODY,
                            objname=V.ROOT_BODY, reftype=mujoco.mjtObj.mjOBJ_GEOM, refname=V.GROUND)
    belly.intprm[0] = 1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND)
    belly.intprm[2] = 1
    return spec


def _set_contact(spec: mujoco.MjSpec, contact) -> None:
    spec.option.cone = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}[contact.cone]
    spec.option.noslip_iterations = int(contact.noslip_iterations)
    spec.option.impratio = float(contact.impratio)
    for geom in spec.geoms:
        geom.solref = list(contact.solref)
        geom.solimp = list(contact.solimp)


@functools.lru_cache(maxsize=64)
def _compiled(scene: Scene, contact, body: str) -> mujoco.MjModel:
    spec = build_spec(scene, contact) if body == "micro" else build_scene_robot_spec(scene, contact)
    return spec.compile()


def build_model(scene: "Scene | str" = "flat", contact: "Contact | None" = None, body: str = "micro") -> mujoco.MjModel:
    """The compiled model of ``body`` ("micro" or "scene") in ``scene`` (cached per scene, contact and body; treat it
    as read-only)."""
    from hexlib.robot.bodies import BODIES

    if body not in BODIES:
        raise ValueError(f"body must be one of {', '.join(BODIES)}; got {body!r}")
    return _compiled(as_scene(scene), contact, body)


def _add_looks(spec: mujoco.MjSpec) -> None:
    spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                     rgb1=[0.92, 0.92, 0.9], rgb2=[0.82, 0.83, 0.85], width=256, height=256)
    # 100 checker pairs across the ground: one square = 5 mm on the micro robot's 1 m plane, 0.5 m (5 real mm) on the
    # scene robot's 100 m plane: a ruler in every frame.
    spec.add_material(name="grid", textures=["", "grid"], texrepeat=[100, 100], reflectance=0.05)
    spec.add_material(name="wall", rgba=[0.75, 0.45, 0.3, 1.0])
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                     rgb1=[0.55, 0.65, 0.8], rgb2=[0.1, 0.12, 0.16], width=128, height=128)


def _add_walls(world, layout: dict, scale: float = 1.0) -> None:
    """The layout's walls (real-scale metres) at ``scale`` model metres per real metre."""
    half_t = 0.5 * scale * float(layout.get("wall_thickness_m", 0.0015))
    half_h = 0.5 * scale * float(layout.get("wall_height_m", 0.008))
    for k, (x0, y0, x1, y1) in enumerate(scale * np.asarray(layout["walls"], dtype=float)):
        length = math.hypot(x1 - x0, y1 - y0)
        yaw = math.atan2(y1 - y0, x1 - x0)
        world.add_geom(name=f"wall{k}", type=mujoco.mjtGeom.mjGEOM_BOX,
                       size=[0.5 * length + half_t, half_t, half_h],
                       pos=[0.5 * (x0 + x1), 0.5 * (y0 + y1), half_h],
                       quat=[math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)],
                       material="wall", contype=1, conaffinity=1)
