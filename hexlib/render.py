"""Off-screen rendering of trials: stills and videos (mediapy + the ffmpeg of imageio-ffmpeg).

Rendering replays a trial step by step with ``mujoco.mj_step`` from the same initial state and
the same controls as :func:`hexlib.sim.evaluate`, so the video shows exactly the trial measured.
Headless by default: :mod:`hexlib` sets ``MUJOCO_GL=egl`` unless the user chose a backend.
"""
from __future__ import annotations

from pathlib import Path

import mediapy
import mujoco
import numpy as np

from hexlib import progress, timing
from hexlib.gaits import check_gait, check_params, default_params
from hexlib.profiles import AUTHORS, Profile
from hexlib.robot.bodies import body, motor_qpos
from hexlib.robot.scene import Scene, as_scene, build_model
from hexlib.sim import _check_duration, control, initial_state, law_every, trial_controls

DEFAULT_SIZE = (480, 640)  # (height, width) in pixels
#: Frame rates a video may have (frames/s); frames are taken from a 1 kHz simulation.
FPS_RANGE = (1, 240)


def renderer(model: mujoco.MjModel, size=DEFAULT_SIZE) -> mujoco.Renderer:
    """An off-screen ``mujoco.Renderer`` of ``size`` (height, width) for hexlib's scenes, shadows off.

    MuJoCo's shadow map cannot resolve a 13 mm robot on a half-metre floor: it drew dark floating
    marks across the background and washed out the floor seen from straight above. Without shadows
    the floor keeps its 5 mm checker everywhere; its faint reflection still shows where the feet touch.
    """
    r = mujoco.Renderer(model, *size)
    r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
    return r


def _use_bundled_ffmpeg() -> None:
    import imageio_ffmpeg

    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())


def _camera(model: mujoco.MjModel, view: str, distance: float | None = None, name: str = "micro") -> mujoco.MjvCamera:
    """A view of the body ``name``: distances in units of its length (the micro robot's 13 mm: 45, 30 mm)."""
    cam = mujoco.MjvCamera()
    root = 1  # the robot's root body: the first after the world
    scale = body(name).length_m * body(name).scale / 0.013
    if view == "track":
        cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        cam.trackbodyid = root
        cam.distance, cam.azimuth, cam.elevation = distance or 0.045 * scale, 135.0, -28.0
    elif view == "top":
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:], cam.distance, cam.azimuth, cam.elevation = (0, 0, 0), distance or 0.03 * scale, 90.0, -90.0
    elif view == "side":
        cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        cam.trackbodyid = root
        cam.distance, cam.azimuth, cam.elevation = distance or 0.03 * scale, 90.0, -2.0
    else:
        raise ValueError(f"view must be one of track, top, side; got {view!r}")
    return cam


def still(scene: "Scene | str" = "flat", view: str = "track", size=DEFAULT_SIZE,
          distance: float | None = None, profile: Profile = AUTHORS) -> np.ndarray:
    """(H, W, 3) uint8 image of the profile's robot at rest in ``scene``."""
    model = build_model(as_scene(scene), profile.contact, profile.body)
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model, profile), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    mujoco.mj_forward(model, data)
    with renderer(model, size) as r:
        r.update_scene(data, camera=_camera(model, view, distance, profile.body))
        return r.render()


def trial_frames(gait: str, params=None, scene: "Scene | str" = "flat", duration: float = 1.0,
                 fps: int = 30, size=DEFAULT_SIZE, view: str = "track", distance: float | None = None,
                 incline_deg: float | None = None, profile: Profile = AUTHORS) -> np.ndarray:
    """Frames of a trial (settle and walk), one every 1/fps s of simulated time, under ``profile``.

    Returns:
        (F, H, W, 3) uint8 frames.
    """
    with timing.timed("video"):
        return _trial_frames(gait, params, scene, duration, fps, size, view, distance, incline_deg, profile)


def _trial_frames(gait, params, scene, duration, fps, size, view, distance, incline_deg, profile) -> np.ndarray:
    check_gait(gait)
    p = check_params(gait, default_params(gait) if params is None else params)
    if p.shape[0] != 1:
        raise ValueError(f"params must be one parameter vector for a video; got {p.shape[0]}")
    fps = check_fps(fps)
    scene = as_scene(scene, incline_deg)
    prof = profile
    model = build_model(scene, prof.contact, prof.body)
    adr, law = motor_qpos(model, prof.body), law_every(model) if prof.body == "scene" else 1  # as walking.py
    controls, _ = trial_controls(gait, p, model, _check_duration(duration), prof)
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, initial_state(model, prof), mujoco.mjtState.mjSTATE_FULLPHYSICS)
    every = max(1, int(round(1.0 / (fps * model.opt.timestep))))
    frames = []
    with renderer(model, size) as r, \
            progress.bar(total=-(-len(controls[0]) // every), desc=f"rendering {gait}", unit="frame", leave=False) as bar:
        cam = _camera(model, view, distance, prof.body)
        for k, u in enumerate(controls[0]):
            if k % every == 0:
                mujoco.mj_forward(model, data)
                r.update_scene(data, camera=cam)
                frames.append(r.render())
                bar.update()
            if k % law == 0:
                data.ctrl[:] = control(prof, u, data.qpos[adr])
            mujoco.mj_step(model, data)
    return np.stack(frames)


def check_fps(fps) -> int:
    """``fps`` if it is a whole number of frames per second in :data:`FPS_RANGE`, else ValueError."""
    lo, hi = FPS_RANGE
    if isinstance(fps, bool) or not isinstance(fps, (int, np.integer)) or not lo <= fps <= hi:
        raise ValueError(f"fps must be a whole number in [{lo}, {hi}] frames/s; got {fps!r}")
    return int(fps)


def check_video_path(path: "str | Path") -> Path:
    """``path`` if an mp4 can be written there, else ValueError naming the problem.

    It must end in .mp4 and not be a folder, and its folder must exist and take a new file: the file is
    opened for appending (created if missing, then removed), so a folder that refuses files even to
    root, such as /proc or /sys, is found out before a frame is rendered. Nothing is left behind.
    """
    path = Path(path)
    folder = path.parent
    if path.is_dir():
        raise ValueError(f"output {str(path)!r} is a folder; name an .mp4 file inside it")
    if path.suffix.lower() != ".mp4":
        raise ValueError(f"output must be an .mp4 file; got {str(path)!r}")
    if not folder.is_dir():
        raise ValueError(f"output folder {str(folder)!r} does not exist")
    existed = path.exists()
    try:
        with open(path, "ab"):  # never truncates a file that is there
            pass
    except OSError as err:
        raise ValueError(f"output {str(path)!r} cannot be written ({err.strerror or err})") from None
    if not existed:
        path.unlink(missing_ok=True)
    return path


def write_video(path: "str | Path", frames: np.ndarray, fps: int = 30) -> Path:
    """Write (F, H, W, 3) frames as an H.264 mp4 with the bundled ffmpeg; returns the path.

    Raises:
        ValueError: see :func:`check_video_path` and :func:`check_fps`.
    """
    path, fps = check_video_path(path), check_fps(fps)
    _use_bundled_ffmpeg()
    mediapy.write_video(path, frames, fps=fps)
    return path


def video(path: "str | Path", gait: str, params=None, scene: "Scene | str" = "flat", duration: float = 2.0,
          fps: int = 30, **kwargs) -> Path:
    """Render a trial of ``gait`` to an mp4 at ``path`` (checked before anything is rendered)."""
    check_video_path(path)
    return write_video(path, trial_frames(gait, params, scene, duration, fps, **kwargs), fps=fps)


def show_trial(gait: str, params=None, scene: "Scene | str" = "flat", duration: float = 2.0, fps: int = 30,
               **kwargs) -> None:
    """Show a trial's video inline in a notebook."""
    _use_bundled_ffmpeg()
    mediapy.show_video(trial_frames(gait, params, scene, duration, fps, **kwargs), fps=fps)


def show_frames(frames: np.ndarray, fps: int = 30, title: str | None = None) -> None:
    """Show (F, H, W, 3) frames as a video in a notebook."""
    _use_bundled_ffmpeg()
    mediapy.show_video(frames, fps=fps, title=title)


def show_trials(trials: dict, duration: float = 2.0, fps: int = 30, size=(240, 320), **kwargs) -> None:
    """Show videos side by side in a notebook: ``{title: (gait, params)}`` (params None: defaults)."""
    _use_bundled_ffmpeg()
    videos = {title: trial_frames(g, p, duration=duration, fps=fps, size=size, **kwargs) for title, (g, p) in trials.items()}
    mediapy.show_videos(videos, fps=fps)


#: What notebook 00's figure of the bodies calls each one.
BODY_TITLES = {"micro": "the micro walker (13 mm, 200 mg)", "scene": "the authors' V-REP scene robot (1.8 m, 10.2 kg)"}


def figure_bodies(profiles: "tuple[Profile, ...]", views=("track", "side", "top"), size=(300, 400)):
    """A matplotlib figure of each profile's robot at rest on flat ground, one row per profile, one column per view
    (for the report and the README; the notebook also shows the stills themselves)."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(profiles), len(views), figsize=(3.2 * len(views), 2.6 * len(profiles)), squeeze=False)
    for row, prof in zip(axes, profiles):
        for ax, view in zip(row, views):
            ax.imshow(still(view=view, size=size, profile=prof))
            ax.set_axis_off()
            ax.set_title(view, fontsize=8)
        row[0].text(-0.04, 0.5, f"{prof.name}:\n{BODY_TITLES[prof.body]}", transform=row[0].transAxes, ha="right",
                    va="center", fontsize=8)
    fig.tight_layout()
    return fig


def show_gaits(gaits, duration: float = 2.0, fps: int = 30, size=(240, 320), **kwargs) -> None:
    """Show one video per gait at its default parameters, side by side in a notebook."""
    show_trials({g: (g, None) for g in gaits}, duration, fps, size, **kwargs)
