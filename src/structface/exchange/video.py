"""MP4 (H.264) through the ffmpeg that imageio-ffmpeg ships, with an optional audio track."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from structface import ahead
from structface.errors import StructfaceError
from structface.exchange import Format
from structface.atomic import atomic_path

# x264's constant rate factor and speed preset. On a 9-s, 512x512 `say` sequence (2-core
# machine), against the frames, x264 on one thread, with our own 4:2:0 conversion below:
# preset veryfast at CRF 10 with the cheapest motion search (diamond, subpixel level 1,
# intra-only 8x8/4x4 partitions): 0.85 s of CPU, 1.11 MB, 43.50 dB PSNR (worst frame 43.10);
# ultrafast at CRF 14: 0.40 s of CPU, 2.34 MB, 43.78 dB (worst 43.31). Rendered faces are smooth
# and the encoder shares the cores with the renderer, so the encoder that spends half the CPU
# for the same quality wins; the price is a file twice the size (about 2 Mbit/s).
CRF = 14
PRESET = "ultrafast"
# ffmpeg's AAC "fast" coder: 9 s of speech in 0.07 s of CPU instead of the default two-loop
# search's 0.27 s, and no worse for speech (33.7 dB SNR against the WAV, against 25.2)
AAC_PARAMS = ["-aac_coder", "fast"]


def check_size(width: int, height: int) -> None:
    """H.264 in 4:2:0 (what players accept) has chroma at half resolution: even sizes only."""
    if width % 2 or height % 2:
        raise StructfaceError("an MP4 needs an even width and height", value=f"{width}x{height}")


def _encoder_threads() -> int:
    """x264's threads: a quarter of the cores, since the renderer keeps all of them busy. On 2
    cores one x264 thread encoded the `say` sequence (preset veryfast) in 0.74-0.90 s of CPU
    instead of 1.0-1.3 s with its automatic frame threads, the same stream, and still at
    300-380 frames/s, faster than the frames come."""

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, (cores or 1) // 4)


MIN_FPS, MAX_FPS = 1.0, 240.0


def check_fps(fps: float, option: str = "--fps") -> float:
    """A frame rate players and x264 accept: 1-240 frames a second."""
    import math

    if not isinstance(fps, (int, float)) or not math.isfinite(fps) or not MIN_FPS <= fps <= MAX_FPS:
        raise StructfaceError(f"{option} must be from {MIN_FPS:g} to {MAX_FPS:g} frames a second",
                              value=fps)
    return float(fps)


def _command(temp: Path, size: tuple[int, int], fps: float, audio: Path | None,
             frame_count: int | None, audio_offset: float) -> list[str]:
    from fractions import Fraction

    import imageio_ffmpeg

    width, height = size
    rate = str(Fraction(fps).limit_denominator(1001))
    command = [imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-hide_banner", "-nostats",
               "-loglevel", "error",      # not "Guessed Channel Layout" for every mono WAV
               "-f", "rawvideo", "-pix_fmt", "yuv420p", "-s", f"{width}x{height}", "-r", rate,
               "-i", "-"]
    if audio is not None:
        command += ["-i", str(audio), "-map", "0:v:0", "-map", "1:a:0", "-c:a", "aac",
                    *AAC_PARAMS]
        filters = [f"adelay=delays={audio_offset * 1000:.1f}:all=1"] if audio_offset > 0 else []
        if frame_count is not None:    # the sound padded or cut to the frames' length
            seconds = f"{frame_count / fps:.6f}"
            filters += [f"apad=whole_dur={seconds}", f"atrim=duration={seconds}"]
        if filters:
            command += ["-af", ",".join(filters)]
        if frame_count is None:
            command += ["-shortest"]
    command += ["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", str(CRF), "-preset", PRESET,
                "-x264-params", f"threads={_encoder_threads()}",
                "-colorspace", "smpte170m", "-color_range", "tv", "-movflags", "+faststart",
                "-f", "mp4", str(temp)]
    return command


def _last_error(log: bytes, fallback: str) -> str:
    lines = [line.strip() for line in log.decode("utf-8", "replace").splitlines() if line.strip()]
    return lines[-1] if lines else fallback


def write_mp4(path: Path, frames, size: tuple[int, int], fps: float, *,
              audio: Path | None = None, frame_count: int | None = None,
              audio_offset: float = 0.0) -> int:
    """Encode RGB frames (an iterable of (h, w, 3) uint8) to ``path`` as H.264; whole or not at
    all. With ``audio``, ``frame_count`` (the number of frames, where known) makes the sound
    exactly as long as the video, padded with silence or cut; without it the shorter of the two
    ends the file; ``audio_offset`` seconds of silence come before the sound. ffmpeg's exit
    status and the finished file (its streams and frame count) are checked before it replaces
    ``path``: a failed encode raises StructfaceError with ffmpeg's own last error line and
    leaves an older file untouched. Returns the number of frames written."""
    import subprocess
    import tempfile

    from structface.exchange._yuv import yuv420

    path = Path(path)
    width, height = size
    check_size(width, height)
    fps = check_fps(fps)
    if audio is not None and not Path(audio).is_file():
        raise StructfaceError("audio file not found", source=str(audio))
    planes = np.empty(width * height * 3 // 2, dtype=np.uint8)
    ahead.wait_for("video")           # a first run's helper compiling the encoder
    count = 0
    with atomic_path(path) as temp, tempfile.TemporaryFile() as log:
        process = subprocess.Popen(_command(temp, size, fps, audio, frame_count, audio_offset),
                                   stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=log,
                                   preexec_fn=ahead.dies_with_parent())
        broken = False
        try:
            for frame in frames:
                frame = np.ascontiguousarray(frame)
                if frame.shape != (height, width, 3) or frame.dtype != np.uint8:
                    raise ValueError(f"frame {count} is {frame.shape} {frame.dtype}, "
                                     f"not ({height}, {width}, 3) uint8")
                yuv420(frame, planes)
                try:
                    process.stdin.write(planes.data)
                except BrokenPipeError:     # ffmpeg stopped: its log says why
                    broken = True
                    break
                count += 1
        except BaseException:
            process.kill()
            process.wait()
            raise
        finally:
            try:
                process.stdin.close()
            except BrokenPipeError:
                broken = True
        status = process.wait()
        log.seek(0)
        message = log.read()
        if status != 0 or broken:
            raise StructfaceError(f"ffmpeg could not encode the video (exit status {status}): "
                                  f"{_last_error(message, 'no message')}", source=str(path))
        _verify(temp, count, audio is not None, audio is None or frame_count is not None, path)
    return count


def _verify(temp: Path, frames: int, audio: bool, exact: bool, path: Path) -> None:
    """The encoded file has a video stream of ``frames`` frames (at most that many, and some,
    where a shorter sound may end it: ``exact`` False) and an audio stream where one was asked
    for, as ffmpeg reads it back without decoding."""
    import re
    import subprocess

    import imageio_ffmpeg

    result = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(temp),
                             "-map", "0", "-c", "copy", "-f", "null", "-"],
                            capture_output=True, check=False)
    text = result.stderr.decode("utf-8", "replace")
    counted = re.findall(r"frame=\s*(\d+)", text)
    problems = []
    if result.returncode != 0:
        problems.append(_last_error(result.stderr, "unreadable"))
    if "Video: h264" not in text:
        problems.append("no H.264 video stream")
    if audio and "Audio:" not in text:
        problems.append("no audio stream")
    found = int(counted[-1]) if counted else 0
    if found != frames and (exact or not 0 < found < frames):
        problems.append(f"{found} frames of {frames}")
    if problems:
        raise StructfaceError("ffmpeg wrote an unusable video: " + "; ".join(problems),
                              source=str(path))


def probe(path: Path) -> dict:
    """Frame count, frame rate, size and whether there is audio, as ffmpeg reads them."""
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(path))
    try:
        meta = next(reader)
        frames = sum(1 for _ in reader)
    finally:
        reader.close()                  # ends ffmpeg and closes its pipes
    return {"frames": frames, "fps": meta.get("fps"), "size": meta.get("size"),
            "audio": bool(meta.get("audio_codec"))}


def _write_animation(path: Path, animation, *, settings=None, frames=None, audio=None,
                     audio_offset: float = 0.0, **_options) -> None:
    """An Animation rendered with ``settings`` (default: 512 x 512, front; or its ``frames``,
    already rendered, where the caller shows progress) at the animation's own rate, with
    ``audio`` if given: a WAV's path, or sound itself (an Utterance: ``audio`` samples at
    ``rate``)."""
    import tempfile

    from structface.render import RenderSettings

    settings = settings or RenderSettings()
    if frames is None:
        from structface.render.frames import rendered_frames
        frames = rendered_frames(animation, settings)
    with tempfile.TemporaryDirectory() as folder:
        if audio is not None and hasattr(audio, "rate"):
            from structface.exchange.wav import write_wav
            write_wav(Path(folder) / "sound.wav", audio)
            audio = Path(folder) / "sound.wav"
        write_mp4(path, frames, (settings.width, settings.height), animation.fps, audio=audio,
                  frame_count=animation.frames, audio_offset=audio_offset)


def _check(settings) -> None:
    check_size(settings.width, settings.height)


FORMATS = (Format("mp4", (".mp4",), "animation", "an H.264 video, with sound if there is any",
                  write=_write_animation, renders=True, check=_check,
                  sound=True),)
