"""Audio: read from WAV (8 to 32-bit integer or float PCM, WAVE_FORMAT_EXTENSIBLE too), FLAC,
OGG/Vorbis, MP3 and AIFF through libsndfile (the soundfile package ships it in its wheel),
mixed to mono and kept at its own sample rate; written as 16-bit mono WAV."""

from __future__ import annotations

import wave
from pathlib import Path

import numpy as np

from structface.errors import StructfaceError
from structface.exchange import Format
from structface.atomic import atomic_output


# Telephone speech is 8 kHz; below it the pitch and alignment analyses have nothing to read
# (at 100 Hz Praat's window was too short, at 1 Hz the aligner divided by zero)
MIN_RATE, MAX_RATE = 8_000, 384_000
READABLE = "WAV (8-32 bit integer or float), FLAC, OGG/Vorbis, MP3 or AIFF"


def read_wav(path: Path) -> tuple[np.ndarray, int]:
    """The audio of ``path`` (any format of READABLE) as int16 mono samples (the mean of its
    channels) and its sample rate."""
    import soundfile

    path = Path(path)
    if not path.is_file():
        raise StructfaceError("audio file not found", source=str(path))
    try:
        samples, rate = soundfile.read(str(path), dtype="float64", always_2d=True)
    except (soundfile.LibsndfileError, RuntimeError, ValueError, TypeError) as exc:
        raise StructfaceError(f"unreadable audio ({exc}); structface reads {READABLE}",
                              source=str(path)) from None
    if samples.shape[1] < 1 or rate < 1:
        raise StructfaceError("the audio header is broken (no channels or no sample rate)",
                              source=str(path), value=(samples.shape[1], rate))
    if not MIN_RATE <= rate <= MAX_RATE:
        raise StructfaceError(f"a sample rate of {rate} Hz: speech needs {MIN_RATE:,} to "
                              f"{MAX_RATE:,} Hz", source=str(path), value=rate)
    mono = samples.mean(axis=1)
    if not np.isfinite(mono).all():
        raise StructfaceError("the audio has samples that are not numbers (NaN or infinite)",
                              source=str(path))
    if len(mono) < rate * 0.1:
        raise StructfaceError("the audio is shorter than 0.1 s", source=str(path))
    # float samples run -1..1; 16-bit ones come back exactly as they were
    return np.clip(np.round(mono * 32768.0), -32768, 32767).astype(np.int16), int(rate)


def resampled(samples: np.ndarray, rate: int, target: int) -> np.ndarray:
    """Samples at ``rate`` Hz as float samples at ``target`` Hz, on the same scale (polyphase,
    by the rates' exact ratio)."""
    samples = np.asarray(samples, dtype=float)
    if rate == target:
        return samples
    from math import gcd

    from scipy.signal import resample_poly
    k = gcd(int(target), int(rate))
    return resample_poly(samples, int(target) // k, int(rate) // k)


def resampled_int16(samples: np.ndarray, rate: int, target: int) -> np.ndarray:
    """``resampled``, rounded to int16."""
    if rate == target:
        return np.asarray(samples, dtype=np.int16)
    return np.clip(np.round(resampled(samples, rate, target)), -32768, 32767).astype(np.int16)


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


FORMATS = (Format("wav", (".wav",), "audio", "WAV audio (read: 8-32 bit integer or float; "
                  "written: 16-bit mono)", read=read_wav, write=_write),
           Format("flac", (".flac",), "audio", "FLAC audio", read=read_wav),
           Format("ogg", (".ogg", ".oga"), "audio", "OGG/Vorbis audio", read=read_wav),
           Format("mp3", (".mp3",), "audio", "MP3 audio", read=read_wav),
           Format("aiff", (".aiff", ".aif"), "audio", "AIFF audio", read=read_wav))
