"""MP4 (H.264) through the ffmpeg that imageio-ffmpeg ships, with an optional audio track."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.exchange.atomic import atomic_path


# x264's constant rate factor and speed preset: CRF 10 is near-transparent for rendered faces
# (43.2 dB PSNR against the frames, the yuv420p ceiling being 43.9 dB); "veryfast" encodes a
# 512x512 sequence in half the CPU time of the default "medium" at the same size, 0.2 dB lower.
CRF = 10
PRESET = "veryfast"


def write_mp4(path: Path, frames, size: tuple[int, int], fps: float, *,
              audio: Path | None = None) -> int:
    """Encode RGB frames (an iterable of (h, w, 3) uint8) to ``path`` as H.264; whole or not at
    all. Returns the number of frames written."""
    import imageio_ffmpeg

    path = Path(path)
    if audio is not None and not Path(audio).is_file():
        raise StructfaceError("audio file not found", source=str(audio))
    count = 0
    with atomic_path(path) as temp:
        writer = imageio_ffmpeg.write_frames(
            str(temp), size, fps=fps, quality=None, macro_block_size=1, codec="libx264",
            ffmpeg_log_level="error",     # not "Guessed Channel Layout" for every mono WAV
            pix_fmt_out="yuv420p", audio_path=str(audio) if audio else None,
            audio_codec="aac" if audio else None,
            output_params=["-crf", str(CRF), "-preset", PRESET, "-movflags", "+faststart"]
            + (["-shortest"] if audio else []))
        writer.send(None)
        try:
            for frame in frames:
                writer.send(np.ascontiguousarray(frame, dtype=np.uint8))
                count += 1
        finally:
            writer.close()
    return count


def probe(path: Path) -> dict:
    """Frame count, frame rate, size and whether there is audio, as ffmpeg reads them."""
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = sum(1 for _ in reader)
    return {"frames": frames, "fps": meta.get("fps"), "size": meta.get("size"),
            "audio": bool(meta.get("audio_codec"))}
