"""Try a gait while reading: sliders for θ, a gait menu and a profile menu, one trial per change.

In JupyterLab, ``explore()`` shows sliders for ω, X, R_l and R_r (within the paper's bounds), a menu
of the four named gaits (choosing one sets the sliders to its defaults) and one of the simulator
profiles. Every change runs one trial (:func:`hexlib.evaluate`, 1 s on flat ground by default) and
shows its θ, speed, drift, turn and energy in readable units (:mod:`hexlib.readout`) with the
chassis path seen from above, and, when *video* is ticked, a short off-screen video of the same
trial (:func:`hexlib.render.trial_frames`).

Without a front end to show widgets, as under papermill (``hexlib reproduce``) and nbval, it shows
one static example instead: the trial of the starting θ, its numbers and its path. Whether widgets
are shown is decided by :func:`front_end_shows_widgets`, or explicitly by ``interactive``.
"""
from __future__ import annotations

import os

import numpy as np

from hexlib.gaits import NAMED_GAITS, PARAM_BOUNDS, PARAM_NAMES, check_params, default_params
from hexlib.profiles import DEFAULT_PROFILE, PROFILES, resolve_profile
from hexlib.readout import SYMBOLS, theta_text, trial_lines

#: Set by jupyter_server in the environment of every kernel it starts (the notebook's path); nbclient,
#: papermill and nbval start kernels without it, and ``hexlib reproduce`` removes it from its kernels'.
SESSION_ENV = "JPY_SESSION_NAME"
#: Slider step per parameter (rad/s, rad, ratio, ratio).
STEPS = (0.5, 0.01, 0.01, 0.01)
VIDEO_FPS, VIDEO_SIZE = 20, (240, 320)


def explore(gait: str = "tripod", params=None, profile: str | None = None, duration: float = 1.0,
            video: bool = False, interactive: bool | None = None) -> None:
    """Show sliders for θ and menus for the gait and profile, each change running one trial (static without a front end)."""
    from IPython.display import display

    params = check_params(gait, default_params(gait) if params is None else params)[0]
    profile = profile or DEFAULT_PROFILE
    if interactive is None:
        interactive = front_end_shows_widgets()
    if not interactive:
        display(*_shown(gait, params, profile, duration, video=False))
        return
    display(_Explorer(gait, params, profile, duration, video).box)


def front_end_shows_widgets() -> bool:
    """Whether this kernel was started by a Jupyter server (JupyterLab), whose front end draws widgets."""
    return bool(os.environ.get(SESSION_ENV))


def path_figure(trial, title: str = ""):
    """A matplotlib Figure (not pyplot's: nothing accumulates) of the chassis path from above (mm), start
    at the origin, heading along +x."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.2, 3.0), layout="constrained")
    ax = fig.add_subplot()
    x, y = 1e3 * np.asarray(trial.x_m), 1e3 * np.asarray(trial.y_m)
    ax.plot(x, y, color="C0", lw=1.5)
    ax.plot(x[:1], y[:1], "o", color="0.4", ms=4, label="start")
    ax.plot(x[-1:], y[-1:], "o", color="C0", ms=5, label="end")
    ax.set_xlabel("x (mm, start heading)")
    ax.set_ylabel("y (mm, + = left)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(title, fontsize=9)
    return fig


def _shown(gait: str, params: np.ndarray, profile: str, duration: float, video: bool) -> list:
    """What one trial shows: its numbers (text), its path (Figure) and, if asked, its video (HTML)."""
    import io

    from IPython.display import HTML, Image, Pretty

    from hexlib.sim import evaluate

    trial = evaluate(gait, params, duration=duration, profile=profile)
    lines = [f"{gait}, {profile} profile, {duration:g} s on flat ground", theta_text(gait, params)]
    lines += [f"{label:>15s}  {value}" for label, value in trial_lines(trial)]
    png = io.BytesIO()  # a PNG of its own: shown whatever matplotlib backend the kernel has
    path_figure(trial, f"{gait} ({profile}): chassis path over {duration:g} s").savefig(png, format="png", dpi=100)
    out = [Pretty("\n".join(lines)), Image(data=png.getvalue(), format="png")]
    if video:
        out.append(HTML(_video_html(gait, params, profile, duration)))
    return out


def _video_html(gait: str, params: np.ndarray, profile: str, duration: float) -> str:
    import mediapy

    from hexlib.render import _use_bundled_ffmpeg, trial_frames

    _use_bundled_ffmpeg()
    frames = trial_frames(gait, params, duration=duration, fps=VIDEO_FPS, size=VIDEO_SIZE,
                          profile=resolve_profile(profile))
    return mediapy.show_video(frames, fps=VIDEO_FPS, return_html=True)


class _Explorer:
    """The widgets and the trial they run; ``box`` is what the notebook shows."""

    def __init__(self, gait: str, params: np.ndarray, profile: str, duration: float, video: bool):
        import ipywidgets as w

        self.duration, self._resetting = duration, False
        self.gait = w.Dropdown(options=NAMED_GAITS, value=gait, description="gait")
        self.profile = w.Dropdown(options=tuple(PROFILES), value=profile, description="profile")
        self.video = w.Checkbox(value=video, description="video", indent=False)
        self.sliders = [w.FloatSlider(value=float(v), min=lo, max=hi, step=step, continuous_update=False,
                                      description=_label(name), readout_format=".3g",
                                      style={"description_width": "5.5em"}, layout=w.Layout(width="28em"))
                        for name, v, (lo, hi), step in zip(PARAM_NAMES, params, PARAM_BOUNDS, STEPS)]
        self.out = w.Output()
        for control in (self.profile, self.video, *self.sliders):
            control.observe(self._run, names="value")
        self.gait.observe(self._new_gait, names="value")
        self.box = w.VBox([w.HBox([self.gait, self.profile, self.video]), *self.sliders, self.out])
        self._run()

    def _new_gait(self, change) -> None:
        """A new gait starts from its own defaults (one trial, not one per slider moved)."""
        self._resetting = True
        try:
            for slider, value in zip(self.sliders, default_params(change["new"])):
                slider.value = float(value)
        finally:
            self._resetting = False
        self._run()

    def _run(self, change=None) -> None:
        if self._resetting:
            return
        from IPython.display import clear_output, display

        params = np.array([s.value for s in self.sliders])
        with self.out:
            clear_output(wait=True)
            try:
                display(*_shown(self.gait.value, params, self.profile.value, self.duration, self.video.value))
            except ValueError as err:  # a θ the simulator refuses: say so where the numbers would be
                print(f"error: {err}")


def _label(name: str) -> str:
    symbol, unit = SYMBOLS[name]
    return f"{symbol} ({unit})" if unit else symbol
