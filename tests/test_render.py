"""Headless rendering: clips decode with the right frames, camera modes, errors, the CLI."""

from __future__ import annotations

import ctypes.util
import itertools
import os
import subprocess
import sys
from functools import cache
from pathlib import Path

import imageio_ffmpeg
import mujoco
import numpy as np
import pytest

from surgsim.cli import main
from surgsim.errors import SurgsimError
from surgsim.render import FrameRenderer, render_video
from surgsim.sim.hold import JointHold
from surgsim.sim.scene import Scene, SceneConfig, build_scene

W, H, FPS = 128, 96, 10


@cache
def _scene() -> Scene:
    return build_scene(SceneConfig())


def _decode(path: Path) -> np.ndarray:
    """All frames of an MP4 as (n, height, width, 3) uint8, decoded by imageio-ffmpeg."""
    frames = imageio_ffmpeg.read_frames(str(path))
    meta = next(frames)
    width, height = meta["size"]
    return np.stack([np.frombuffer(f, np.uint8).reshape(height, width, 3) for f in frames])


def _noise(model: mujoco.MjModel, data: mujoco.MjData, seed: int = 0):
    """Hold the start pose plus seeded noise of 30 % of each actuator's range, new every 50 ms:
    the arms move visibly and the endoscope keeps looking at the tissue."""
    rng = np.random.default_rng(seed)
    low, high = model.actuator_ctrlrange.T
    hold = JointHold.at(model, data.qpos)
    noise = np.zeros(model.nu)

    def control(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if round(data.time / model.opt.timestep) % 50 == 0:
            noise[:] = rng.uniform(-0.3, 0.3, model.nu) * (high - low)
        hold(model, data)
        data.ctrl[:] = np.clip(data.ctrl + noise, low, high)

    return control


@pytest.mark.slow
@pytest.mark.parametrize(("camera", "eyes"), [("overview", 1), ("stereo", 2)])
def test_one_second_clip_decodes_with_the_right_frames(
    tmp_path: Path, camera: str, eyes: int
) -> None:
    scene = _scene()
    data = scene.make_data()
    out = tmp_path / f"{camera}.mp4"
    info = render_video(
        scene.model,
        data,
        out,
        seconds=1.0,
        camera=camera,
        fps=FPS,
        width=W,
        height=H,
        controller=_noise(scene.model, data),
        shadows=camera == "overview",  # one clip with, one without (faster)
        progress=False,
    )
    assert (info.frames, info.width, info.height) == (FPS, W * eyes, H)
    assert data.time == pytest.approx(1.0 - 1.0 / FPS, abs=1e-9)  # last frame's time
    video = _decode(out)
    assert video.shape == (FPS, H, W * eyes, 3)
    # Not blank: every frame has contrast; not frozen: the arms move between frames.
    assert all(frame.std() > 10 for frame in video)
    diffs = [np.abs(a.astype(int) - b).mean() for a, b in itertools.pairwise(video)]
    assert min(diffs) > 0.05 and max(diffs) > 0.5
    if eyes == 2:  # the two eyes see the scene 5 mm apart: different images
        assert np.abs(video[0, :, :W].astype(int) - video[0, :, W:]).mean() > 1.0


def test_endoscope_mode_sees_the_tissue_and_the_thread() -> None:
    scene = _scene()
    data = scene.make_data()
    with FrameRenderer(scene.model, "endoscope", width=W, height=H, shadows=False) as renderer:
        frame = renderer.render(data)
    assert frame.shape == (H, W, 3)
    # The tissue pad (pink) and the heart (red) fill much of the view from 7 cm.
    red = (frame[..., 0] > 120) & (frame[..., 1] < 110)
    assert red.mean() > 0.1


def test_renderer_closes_explicitly_and_twice() -> None:
    renderer = FrameRenderer(_scene().model, "overview", width=W, height=H)
    renderer.close()
    renderer.close()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"camera": "top"}, "camera: expected one of"),
        ({"camera": "overview", "width": 127}, "width: expected an even integer"),
        ({"camera": "overview", "height": 5000}, "exceeds the model's offscreen buffer"),
    ],
)
def test_bad_renderer_arguments_are_refused(kwargs: dict, message: str) -> None:
    with pytest.raises(SurgsimError, match=message):
        FrameRenderer(_scene().model, **{"width": W, "height": H, **kwargs})


def test_endoscope_modes_need_an_endoscope() -> None:
    light = build_scene(SceneConfig(variant="light", arms=()))
    with pytest.raises(SurgsimError, match="needs exactly one endoscope"):
        FrameRenderer(light.model, "stereo", width=W, height=H)


def test_render_video_refuses_bad_output_and_duration(tmp_path: Path) -> None:
    scene = _scene()
    data = scene.make_data()
    with pytest.raises(SurgsimError, match=r"expected a \.mp4"):
        render_video(scene.model, data, tmp_path / "clip.avi", seconds=1.0)
    with pytest.raises(SurgsimError, match="seconds: expected a positive"):
        render_video(scene.model, data, tmp_path / "clip.mp4", seconds=0.0)
    with pytest.raises(SurgsimError, match="does not exist"):
        render_video(scene.model, data, tmp_path / "no" / "clip.mp4", seconds=1.0)


def test_cli_refuses_to_overwrite_without_force(tmp_path: Path, capsys) -> None:
    out = tmp_path / "clip.mp4"
    out.write_bytes(b"keep me")
    assert main(["render", "--seconds", "0.1", "--out", str(out)]) == 2
    assert "exists; pass --force" in capsys.readouterr().err
    assert out.read_bytes() == b"keep me"
    assert main(["render", "--scene", "kitchen", "--out", str(tmp_path / "x.mp4")]) == 2
    assert "--scene: expected one of" in capsys.readouterr().err


@pytest.mark.slow
def test_cli_renders_the_light_scene(tmp_path: Path) -> None:
    out = tmp_path / "light.mp4"
    args = ["render", "--scene", "light", "--seconds", "0.5", "--fps", "8"]
    size = ["--width", "64", "--height", "48", "--no-shadows"]
    assert main([*args, *size, "--out", str(out)]) == 0
    assert _decode(out).shape == (4, 48, 64, 3)


@pytest.mark.slow
@pytest.mark.skipif(
    ctypes.util.find_library("OSMesa") is not None, reason="OSMesa is installed here"
)
def test_missing_gl_backend_gives_a_clear_error(tmp_path: Path) -> None:
    env = {**os.environ, "MUJOCO_GL": "osmesa"}
    cmd = [sys.executable, "-m", "surgsim", "--gl", "osmesa", "render", "--seconds", "0.1"]
    result = subprocess.run(
        [*cmd, "--out", str(tmp_path / "x.mp4")],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 2, result.stderr
    assert "libosmesa6" in result.stderr and "Traceback" not in result.stderr


def test_stereo_overview_video_puts_the_eyes_above_the_overview(tmp_path: Path) -> None:
    from surgsim.render import StereoOverviewVideo
    from surgsim.sim.light import LightScene

    scene = LightScene()
    out = tmp_path / "pair.mp4"
    with StereoOverviewVideo(scene.model, out, fps=10, eye_size=(64, 48)) as video:
        for _ in range(3):
            scene.step(5)
            video.add(scene.data)
    frames = imageio_ffmpeg.read_frames(str(out))
    meta = next(frames)
    assert meta["size"] == (128, 144) and meta["fps"] == 10  # (2 w, 3 h)
    assert sum(1 for _ in frames) == 3
    with pytest.raises(SurgsimError, match="width"):
        StereoOverviewVideo(scene.model, tmp_path / "bad.mp4", fps=10, eye_size=(63, 48))
    assert not (tmp_path / "bad.mp4").exists()
