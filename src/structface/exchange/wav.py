"""WAV audio: 16-bit PCM, read (mono, or the mean of its channels) and written (mono)."""

from __future__ import annotations

import struct
import wave
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.exchange import Format
from structface.atomic import atomic_output


# Telephone speech is 8 kHz; below it the pitch and alignment analyses have nothing to read
# (at 100 Hz Praat's window was too short, at 1 Hz the aligner divided by zero)
MIN_RATE, MAX_RATE = 8_000, 384_000


def read_wav(path: Path) -> tuple[np.ndarray, int]:
    """16-bit PCM WAV (mono, or the mean of its channels)."""
    path = Path(path)
    if not path.is_file():
        raise StructfaceError("audio file not found", source=str(path))
    try:
        with wave.open(str(path), "rb") as handle:
            channels, width, rate = handle.getnchannels(), handle.getsampwidth(), handle.getframerate()
            frames = handle.readframes(handle.getnframes())
    except (wave.Error, EOFError, RuntimeError, ValueError, struct.error) as exc:
        # the wave module raises RuntimeError and struct.error on broken chunk headers
        raise StructfaceError(f"unsupported audio (a PCM WAV is needed, or the file is broken): "
                              f"{exc or type(exc).__name__}", source=str(path)) from None
    if width != 2:
        raise StructfaceError(f"unsupported audio: {8 * width}-bit samples (16-bit PCM needed)",
                              source=str(path))
    if channels < 1 or rate < 1:
        raise StructfaceError("the WAV header is broken (no channels or no sample rate)",
                              source=str(path), value=(channels, rate))
    if not MIN_RATE <= rate <= MAX_RATE:
        raise StructfaceError(f"a sample rate of {rate} Hz: speech needs {MIN_RATE:,} to "
                              f"{MAX_RATE:,} Hz", source=str(path), value=rate)
    whole = len(frames) // (2 * channels) * 2 * channels          # a cut-off last frame is dropped
    audio = np.frombuffer(frames[:whole], dtype="<i2").reshape(-1, channels).mean(axis=1)
    if len(audio) < rate * 0.1:
        raise StructfaceError("the audio is shorter than 0.1 s", source=str(path))
    return audio.astype(np.int16), rate


def write_wav(path: Path, sound) -> None:
    """16-bit mono PCM from ``sound.audio`` (int16 samples) at ``sound.rate`` Hz."""
    with atomic_output(Path(path)) as handle:
        with wave.open(handle, "wb") as out:
            out.setnchannels(1)
            out.setsampwidth(2)
            out.setframerate(sound.rate)
            out.writeframes(np.asarray(sound.audio, dtype="<i2").tobytes())


def _write(path: Path, sound, **_options) -> None:
    write_wav(path, sound)


FORMATS = (Format("wav", (".wav",), "audio", "16-bit PCM audio", read=read_wav,
                  write=_write),)
