"""The AU script: timed AU events, each with where it came from.

JSON (``format: structface-script/1``)::

    {
      "format": "structface-script/1",
      "duration": 3.0,                 # seconds (default: the last event's end)
      "seed": 0,                       # recorded for rules that draw random numbers
      "audio": "speech.wav",           # optional, muxed into videos (relative to the script)
      "audio_offset": 0.6,             # optional: seconds into the script where the audio begins
      "events": [
        {"au": 12, "side": "L", "intensity": 0.7,
         "start": 0.2, "apex": 0.6, "release": 2.0, "end": 2.6, "source": "user"},
        {"au": 1, "keyframes": [[0.0, 0.0], [0.5, 0.8], [1.2, 0.0]], "source": "rule:accent"}
      ]
    }

An envelope event rises from 0 at ``start`` to ``intensity`` at ``apex`` (ease in and out), holds
until ``release`` and falls back to 0 at ``end``. A keyframed event passes through its
(time, intensity) points, easing between them. Events on the same AU and side add up, clipped to 1.
``side`` is null (both), L, R, T or B as in FACS notation.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from structface.errors import StructfaceError
from structface.model.aus import AUCatalog
from structface.model.facs import AUTerm, _parse_term
from structface.yamlio import load_json

FORMAT = "structface-script/1"
EVENT_KEYS = {"au", "side", "intensity", "start", "apex", "release", "end", "keyframes", "source"}


@dataclass(frozen=True)
class AUEvent:
    au: int
    side: str | None
    source: str = "user"
    intensity: float = 0.0
    start: float = 0.0
    apex: float = 0.0
    release: float = 0.0
    end: float = 0.0
    keyframes: tuple[tuple[float, float], ...] = ()

    @property
    def channel(self) -> tuple[int, str | None]:
        return (self.au, self.side)

    @property
    def first(self) -> float:
        return self.keyframes[0][0] if self.keyframes else self.start

    @property
    def last(self) -> float:
        return self.keyframes[-1][0] if self.keyframes else self.end

    def times(self) -> tuple[float, ...]:
        if self.keyframes:
            return tuple(t for t, _ in self.keyframes)
        return (self.start, self.apex, self.release, self.end)

    def value(self, t: np.ndarray) -> np.ndarray:
        """Intensity at times t (seconds)."""
        t = np.asarray(t, dtype=float)
        if self.keyframes:
            times = np.array([k[0] for k in self.keyframes])
            values = np.array([k[1] for k in self.keyframes])
            out = np.zeros_like(t)
            inside = (t >= times[0]) & (t <= times[-1])
            i = np.clip(np.searchsorted(times, t[inside], side="right") - 1, 0, len(times) - 2)
            span = times[i + 1] - times[i]
            s = np.where(span > 0, (t[inside] - times[i]) / np.where(span > 0, span, 1), 1.0)
            out[inside] = values[i] + (values[i + 1] - values[i]) * ease(s)
            return out
        rise = np.where(t < self.start, 0.0, np.where(
            t >= self.apex, 1.0, ease((t - self.start) / max(self.apex - self.start, 1e-9))))
        fall = np.where(t <= self.release, 1.0, np.where(
            t >= self.end, 0.0, 1.0 - ease((t - self.release) / max(self.end - self.release, 1e-9))))
        return self.intensity * np.minimum(rise, fall)

    def to_json(self) -> dict:
        out = {"au": self.au, "side": self.side}
        if self.keyframes:
            out["keyframes"] = [[t, v] for t, v in self.keyframes]
        else:
            out.update(intensity=self.intensity, start=self.start, apex=self.apex,
                       release=self.release, end=self.end)
        out["source"] = self.source
        return out


def ease(s):
    """Smooth ease in and out (smoothstep) on [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


@dataclass(frozen=True)
class AUScript:
    events: tuple[AUEvent, ...]
    duration: float
    seed: int = 0
    audio: str | None = None
    meta: dict = field(default_factory=dict)
    audio_offset: float = 0.0          # seconds into the script where ``audio`` begins

    def __repr__(self) -> str:
        aus = sorted({e.au for e in self.events})
        return (f"<AUScript {self.duration:.2f} s: {len(self.events)} events on AU"
                f"{'s ' if len(aus) != 1 else ' '}{', '.join(map(str, aus[:12]))}"
                f"{', ...' if len(aus) > 12 else ''}>")

    def channels(self) -> list[tuple[int, str | None]]:
        return sorted({e.channel for e in self.events}, key=lambda c: (c[0], c[1] or ""))

    def values(self, times) -> dict[tuple[int, str | None], np.ndarray]:
        """Each channel's intensity at ``times``: its events summed, clipped to 1."""
        times = np.asarray(times, dtype=float)
        out = {c: np.zeros(len(times)) for c in self.channels()}
        for event in self.events:
            out[event.channel] += event.value(times)
        return {c: np.clip(v, 0.0, 1.0) for c, v in out.items()}

    def terms_at(self, time: float) -> list[AUTerm]:
        values = self.values(np.array([time]))
        return [AUTerm(au, side, None, float(v[0])) for (au, side), v in values.items() if v[0] > 0]

    def breakpoints(self) -> list[float]:
        return sorted({t for e in self.events for t in e.times()} | {0.0, self.duration})

    def to_json(self) -> dict:
        out = {"format": FORMAT, "duration": self.duration, "seed": self.seed}
        if self.audio:
            out["audio"] = self.audio
            if self.audio_offset:
                out["audio_offset"] = self.audio_offset
        out.update(self.meta)
        out["events"] = [e.to_json() for e in self.events]
        return out


def _item_lines(text: str, key: str) -> list[int]:
    """Lines where the items of the top-level array ``key`` start (json keeps no positions)."""
    decoder = json.JSONDecoder()
    anchor = text.find(f'"{key}"')
    if anchor < 0:
        return []
    pos = text.find("[", anchor) + 1
    lines, line, counted = [], 1, 0
    while True:
        while pos < len(text) and text[pos] in " \t\r\n,":
            pos += 1
        if pos >= len(text) or text[pos] == "]":
            return lines
        line += text.count("\n", counted, pos)        # counted on from the last item: 250,000
        counted = pos                                  # events took 20 s counted from the top
        lines.append(line)
        try:
            _, pos = decoder.raw_decode(text, pos)
        except json.JSONDecodeError:
            return lines


MAX_SECONDS = 3600.0                 # a script is at most an hour long
MAX_EVENTS = 200_000                 # an hour of speech makes about 40,000


def _time(value, what, source, line) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value < 0 or value > MAX_SECONDS:
        raise StructfaceError(f"{what} must be a time in seconds from 0 to {MAX_SECONDS:g}",
                              source=source, line=line, value=value)
    return float(value)


def _level(value, what, source, line) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not 0.0 <= value <= 1.0:
        raise StructfaceError(f"{what} must be an intensity from 0 to 1", source=source,
                              line=line, value=value)
    return float(value)


def parse_event(raw, catalog: AUCatalog, source: str, line: int | None, index: int) -> AUEvent:
    where = f"event {index}"
    if not isinstance(raw, dict):
        raise StructfaceError(f"{where} must be an object", source=source, line=line, value=raw)
    unknown = set(raw) - EVENT_KEYS
    if unknown:
        raise StructfaceError(f"{where}: unknown key", source=source, line=line,
                              value=sorted(unknown)[0])
    au, side = raw.get("au"), raw.get("side")
    if isinstance(au, bool) or not isinstance(au, int):
        raise StructfaceError(f"{where}: `au` must be an AU number", source=source, line=line,
                              value=au)
    if side is not None and side not in ("L", "R", "T", "B"):
        raise StructfaceError(f"{where}: `side` is null, L, R, T or B", source=source, line=line,
                              value=side)
    try:
        term = _parse_term(f"{side or ''}{au}", index, f"{side or ''}{au}", catalog)
    except StructfaceError as exc:
        raise StructfaceError(f"{where}: {exc.reason}", source=source, line=line,
                              value=exc.value) from None
    src = raw.get("source", "user")
    if not isinstance(src, str):
        raise StructfaceError(f"{where}: `source` must be text", source=source, line=line,
                              value=src)
    if "keyframes" in raw:
        frames = raw["keyframes"]
        if not isinstance(frames, list) or len(frames) < 2:
            raise StructfaceError(f"{where}: `keyframes` needs at least two [time, intensity]",
                                  source=source, line=line, value=frames)
        parsed = []
        for k in frames:
            if not isinstance(k, list) or len(k) != 2:
                raise StructfaceError(f"{where}: a keyframe is [time, intensity]", source=source,
                                      line=line, value=k)
            parsed.append((_time(k[0], f"{where} keyframe time", source, line),
                           _level(k[1], f"{where} keyframe intensity", source, line)))
        times = [t for t, _ in parsed]
        if any(b <= a for a, b in zip(times, times[1:])):
            raise StructfaceError(f"{where}: keyframe times must increase", source=source,
                                  line=line, value=times)
        return AUEvent(term.au, term.side, src, keyframes=tuple(parsed))
    missing = [k for k in ("intensity", "start", "apex", "release", "end") if k not in raw]
    if missing:
        raise StructfaceError(f"{where}: needs {', '.join(missing)} (or `keyframes`)",
                              source=source, line=line)
    times = [_time(raw[k], f"{where} {k}", source, line)
             for k in ("start", "apex", "release", "end")]
    if any(b < a for a, b in zip(times, times[1:])):
        raise StructfaceError(f"{where}: times must run start <= apex <= release <= end",
                              source=source, line=line, value=times)
    return AUEvent(term.au, term.side, src, _level(raw["intensity"], f"{where} intensity",
                                                   source, line), *times)


def parse_script(text: str, catalog: AUCatalog, *, source: str) -> AUScript:
    data = load_json(text, source=source)
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise StructfaceError(f"an AU script is a JSON object with \"format\": \"{FORMAT}\"",
                              source=source, line=1)
    events_raw = data.get("events")
    if not isinstance(events_raw, list):
        raise StructfaceError("`events` must be a list", source=source, value=events_raw)
    if len(events_raw) > MAX_EVENTS:
        raise StructfaceError(f"{len(events_raw):,} events; a script has at most {MAX_EVENTS:,}",
                              source=source)
    lines = _item_lines(text, "events")
    events = tuple(parse_event(e, catalog, source, lines[i] if i < len(lines) else None, i)
                   for i, e in enumerate(events_raw))
    last = max((e.last for e in events), default=0.0)
    duration = data.get("duration", last)
    duration = _time(duration, "duration", source, None)
    if duration <= 0:
        raise StructfaceError("duration must be above 0", source=source, value=duration)
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise StructfaceError("seed must be a whole number", source=source, value=seed)
    audio = data.get("audio")
    if audio is not None and not isinstance(audio, str):
        raise StructfaceError("audio must be a file path", source=source, value=audio)
    offset = _time(data.get("audio_offset", 0.0), "audio_offset", source, None)
    meta = {k: v for k, v in data.items()
            if k not in ("format", "duration", "seed", "audio", "audio_offset", "events")}
    return AUScript(events, duration, seed, audio, meta, offset)
