"""Headless rendering: camera frames through ``mujoco.Renderer`` into MP4 with mediapy.

Camera modes: ``overview`` (the room camera ``overview``), ``endoscope`` (the endoscope's left
eye) and ``stereo`` (left and right eyes side by side, so a frame is twice as wide). The video
is encoded by the ffmpeg executable shipped in the ``imageio-ffmpeg`` wheel; no system ffmpeg is
needed.

The OpenGL backend is MuJoCo's ``MUJOCO_GL`` (``egl`` or ``osmesa`` for headless work). It is
chosen by the caller (the ``surgsim`` CLI sets it from ``--gl``), never here. When no backend can
start, :class:`SurgsimError` says what to install. Renderers are closed explicitly: use
:class:`FrameRenderer` as a context manager.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from pathlib import Path
from types import ModuleType, TracebackType
from typing import TYPE_CHECKING, Literal, NamedTuple, Self

import numpy as np
from tqdm import tqdm

from surgsim.errors import SurgsimError

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "CAMERA_MODES",
    "EYE_SIZE",
    "CameraMode",
    "FrameRenderer",
    "StereoOverviewVideo",
    "VideoInfo",
    "gl_help",
    "render_video",
]

CameraMode = Literal["overview", "endoscope", "stereo"]
CAMERA_MODES: tuple[str, ...] = ("overview", "endoscope", "stereo")

Controller = Callable[["mujoco.MjModel", "mujoco.MjData"], None]


def gl_help(error: BaseException | str) -> str:
    """Message for an OpenGL backend that could not start: the cause and what to install."""
    backend = os.environ.get("MUJOCO_GL", "(unset: MuJoCo tries glfw, which needs a display)")
    return (
        f"rendering: the OpenGL backend MUJOCO_GL={backend} could not start ({error}). "
        "For headless rendering use MUJOCO_GL=egl (surgsim --gl egl; needs libEGL and Mesa: "
        "apt-get install libegl1 libgl1-mesa-dri) or MUJOCO_GL=osmesa (surgsim --gl osmesa; "
        "needs apt-get install libosmesa6)"
    )


def _mujoco() -> ModuleType:
    """Import mujoco, turning a backend that fails at import (osmesa missing) into SurgsimError."""
    if not os.environ.get("MUJOCO_GL") and not os.environ.get("DISPLAY"):
        raise SurgsimError(gl_help("no MUJOCO_GL and no DISPLAY"))
    try:
        return importlib.import_module("mujoco")
    except (ImportError, AttributeError, RuntimeError, OSError) as exc:
        raise SurgsimError(gl_help(exc)) from None


class VideoInfo(NamedTuple):
    """What :func:`render_video` wrote: path, frame count, frame size (pixels), frames/s."""

    path: Path
    frames: int
    width: int
    height: int
    fps: float


def _endoscope_cameras(model: mujoco.MjModel) -> tuple[int, int]:
    names = [model.camera(i).name for i in range(model.ncam)]
    left = [i for i, n in enumerate(names) if n.split("/")[-1] == "endoscope_left"]
    right = [i for i, n in enumerate(names) if n.split("/")[-1] == "endoscope_right"]
    if len(left) != 1 or len(right) != 1:
        raise SurgsimError(
            "camera: the model needs exactly one endoscope (cameras ending in endoscope_left "
            f"and endoscope_right); it has cameras {names}"
        )
    return left[0], right[0]


class _Closing:
    """A context manager whose exit calls ``close()`` (the renderers and writers here hold GL
    contexts or open files that must be released, OSMesa raising at exit otherwise)."""

    def close(self) -> None:
        raise NotImplementedError

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


class FrameRenderer(_Closing):
    """Renders RGB frames of one camera mode; a context manager that closes its renderer.

    Args:
        model: the compiled model (its ``visual.global_.offwidth/offheight`` must be at least
            ``width`` x ``height``).
        camera: ``"overview"``, ``"endoscope"`` or ``"stereo"``.
        width: width of one camera image (pixels); a stereo frame is ``2 * width`` wide.
        height: image height (pixels).
        shadows: draw shadows and reflections (on CPU OpenGL they cost about two thirds of a
            frame's time).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str,
        *,
        width: int = 640,
        height: int = 480,
        shadows: bool = True,
    ) -> None:
        if camera not in CAMERA_MODES:
            raise SurgsimError(f"camera: expected one of {', '.join(CAMERA_MODES)}, got {camera!r}")
        for name, value in (("width", width), ("height", height)):
            if not isinstance(value, int) or value < 16 or value % 2:
                raise SurgsimError(f"{name}: expected an even integer >= 16, got {value!r}")
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise SurgsimError(
                f"width/height: {width} x {height} exceeds the model's offscreen buffer "
                f"{model.vis.global_.offwidth} x {model.vis.global_.offheight}"
            )
        mj = _mujoco()
        if camera == "overview":
            index = mj.mj_name2id(model, mj.mjtObj.mjOBJ_CAMERA, "overview")
            if index < 0:
                raise SurgsimError("camera: the model has no camera named 'overview'")
            self._cameras: tuple[int, ...] = (index,)
        else:
            left, right = _endoscope_cameras(model)
            self._cameras = (left,) if camera == "endoscope" else (left, right)
        self.camera = camera
        self.width, self.height = width, height
        try:
            self._renderer = mj.Renderer(model, height=height, width=width)
        except Exception as exc:  # the GL layer raises FatalError, RuntimeError or GLFWError
            raise SurgsimError(gl_help(exc)) from None
        self._renderer.scene.flags[mj.mjtRndFlag.mjRND_SHADOW] = shadows
        self._renderer.scene.flags[mj.mjtRndFlag.mjRND_REFLECTION] = shadows

    @property
    def frame_shape(self) -> tuple[int, int, int]:
        """Shape of one frame: (height, width * eyes, 3)."""
        return (self.height, self.width * len(self._cameras), 3)

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """The current frame of ``data``: uint8 array of shape :attr:`frame_shape`."""
        images = []
        for camera in self._cameras:
            self._renderer.update_scene(data, camera=camera)
            images.append(self._renderer.render())
        return images[0] if len(images) == 1 else np.concatenate(images, axis=1)

    def close(self) -> None:
        """Release the GL context (idempotent)."""
        renderer = getattr(self, "_renderer", None)
        if renderer is not None:
            renderer.close()
            self._renderer = None


#: (width, height) in pixels of each endoscope eye in the demos' videos.
EYE_SIZE = (320, 240)


class StereoOverviewVideo(_Closing):
    """An MP4 whose frames are the endoscope's two eyes side by side above the overview camera
    at twice an eye's size: the layout of the demos' videos, (3 h, 2 w) pixels for eyes of
    ``eye_size`` (w, h). Shadows and reflections are off: each frame is three CPU renders.

    Use it as a context manager; :meth:`add` renders ``data`` and appends the frame.

    Raises:
        SurgsimError: a bad eye size, or no OpenGL backend.
    """

    def __init__(
        self, model: mujoco.MjModel, out: Path, *, fps: int, eye_size: tuple[int, int] = EYE_SIZE
    ) -> None:
        import contextlib

        import imageio_ffmpeg
        import mediapy

        mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
        w, h = eye_size
        self._stack = contextlib.ExitStack()
        try:
            self._eyes = self._stack.enter_context(
                FrameRenderer(model, "stereo", width=w, height=h, shadows=False)
            )
            self._overview = self._stack.enter_context(
                FrameRenderer(model, "overview", width=2 * w, height=2 * h, shadows=False)
            )
            self._writer = self._stack.enter_context(
                mediapy.VideoWriter(Path(out), shape=(3 * h, 2 * w), fps=fps)
            )
        except BaseException:
            self._stack.close()
            raise

    def add(self, data: mujoco.MjData) -> None:
        """Render the state in ``data`` and append it as the next frame."""
        self._writer.add_image(
            np.concatenate([self._eyes.render(data), self._overview.render(data)])
        )

    def close(self) -> None:
        """Finish the file and release the renderers (idempotent)."""
        self._stack.close()


def render_video(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    out: Path,
    *,
    seconds: float,
    camera: str = "overview",
    fps: int = 30,
    width: int = 640,
    height: int = 480,
    controller: Controller | None = None,
    shadows: bool = True,
    progress: bool | None = None,
) -> VideoInfo:
    """Simulate ``seconds`` from the state in ``data`` and write an H.264 MP4 of it.

    Frame ``i`` shows the state at simulated time ``t0 + i / fps``; there are
    ``round(seconds * fps)`` frames. ``controller(model, data)`` (if given) is called before
    every physics step to set ``data.ctrl``. ``data`` is advanced in place.

    Args:
        out: the ``.mp4`` file to write (its folder must exist; it is overwritten: the CLI
            checks ``--force``).
        shadows: see :class:`FrameRenderer`.
        progress: tqdm bar; ``None`` shows it only on a terminal.

    Raises:
        SurgsimError: on bad arguments or when no OpenGL backend starts.
    """
    import imageio_ffmpeg
    import mediapy

    mj = _mujoco()
    if not (np.isfinite(seconds) and seconds > 0):
        raise SurgsimError(f"seconds: expected a positive duration, got {seconds!r}")
    if not isinstance(fps, int) or not 1 <= fps <= 240:
        raise SurgsimError(f"fps: expected an integer 1 .. 240, got {fps!r}")
    out = Path(out)
    if out.suffix.lower() != ".mp4":
        raise SurgsimError(f"out: expected a .mp4 file name, got {out}")
    if not out.parent.is_dir():
        raise SurgsimError(f"out: folder {out.parent} does not exist")
    count = round(seconds * fps)
    if count < 1:
        raise SurgsimError(f"seconds: {seconds} s at {fps} fps gives no frame")
    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
    t0 = data.time
    with (
        FrameRenderer(model, camera, width=width, height=height, shadows=shadows) as renderer,
        mediapy.VideoWriter(out, shape=renderer.frame_shape[:2], fps=fps) as writer,
    ):
        bar = tqdm(range(count), desc=f"render {camera}", unit="frame", disable=_quiet(progress))
        for i in bar:
            # Step until the frame's time (half a step of slack against float drift).
            target = t0 + i / fps
            while data.time < target - 0.5 * model.opt.timestep:
                if controller is not None:
                    controller(model, data)
                mj.mj_step(model, data)
            writer.add_image(renderer.render(data))
        shape = renderer.frame_shape
    return VideoInfo(path=out, frames=count, width=shape[1], height=shape[0], fps=float(fps))


def _quiet(progress: bool | None) -> bool:
    import sys

    return not sys.stderr.isatty() if progress is None else not progress
