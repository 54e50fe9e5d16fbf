"""Behaviour rules: an Utterance and an emotion become a timed AU script (paper 8.2).

Each rule is a small function of the utterance returning AU events tagged with its name:

* ``lips``       visemes per phone cluster, ranked by deformability; deformable consonants take
                 rounding and spreading from the next vowel (look-ahead) or, across a pause, the
                 previous one (carry-over); speech rate scales lips and jaw; bilabial closure
                 starts in the closure silence before the burst. Timing constraints (muscles do
                 not contract or relax instantly) are the animation layer's region dynamics.
* ``blinks``     at pauses and phrase ends (punctuators), on some stressed syllables, and
                 periodically (log-normal intervals), never two too close.
* ``brows``      a brow flash on each pitch accent (the emotion's baton), brows up on questions.
* ``head``       nods on accented syllables, a nod at pauses, a postural shift at onset, slow drift.
* ``gaze``       looking away at the start of the turn (regulator), back by its end.
* ``emotion``    the affect display held under the speech, and its extra actions on accents.
The emotion also scales how often signals occur, how large and how slow they are.
"""

from __future__ import annotations

import numpy as np

from structface.animate.script import AUEvent, AUScript
from structface.model.tables import Tables, key_term, tables as built_in_tables
from structface.speech.utterance import Utterance

MOUTH_SHAPE = {18, 20, 22}       # rounding and spreading: what a deformable consonant borrows
JAW = 26


def _cluster(t: Tables, phone):
    return t.cluster_of(phone.symbol, phone.phoneset)


def _is_vowel(t: Tables, phone) -> bool:
    return _cluster(t, phone).vowel


def _is_silence(t: Tables, phone) -> bool:
    return _cluster(t, phone).silence


def _closure_start(utterance: Utterance, burst: float, earliest: float, t: Tables) -> float:
    """Where the closure silence before a stop's burst begins (or 70 ms before it)."""
    audio = np.abs(utterance.audio.astype(float))
    rate = utterance.rate
    if not len(audio):
        return max(earliest, burst - 0.07)
    loud = np.percentile(audio, 95) or 1.0
    start = burst
    limit = max(earliest, burst - t.closure_search)
    while start - 0.005 > limit:
        a, b = int((start - 0.005) * rate), int(start * rate)
        if b <= a or audio[a:b].mean() > 0.08 * loud:
            break
        start -= 0.005
    return start if burst - start >= 0.02 else max(earliest, burst - 0.07)


REST_MARGIN_S = 0.08      # a pause's lips reach rest this long after it starts (and leave it)


def _rest_times(pause) -> tuple[float, ...]:
    if pause.end - pause.start > 2.5 * REST_MARGIN_S:
        return (pause.start + REST_MARGIN_S, pause.end - REST_MARGIN_S)
    return ((pause.start + pause.end) / 2,)


def lip_poses(utterance: Utterance, t: Tables) -> list[tuple[float, dict]]:
    """(time, {AU term: intensity}) lip poses, in time order, before the visual lead."""
    phones = utterance.phones
    scale = t.rate.get(utterance.speech_rate, t.rate["normal"])
    targets = []
    for p in phones:
        cluster = _cluster(t, p)
        aus = {}
        for term, value in cluster.aus.items():
            au, _ = key_term(term)
            aus[term] = value * (scale["jaw"] if au in (JAW, 25) else scale["lips"])
        if p.stress == 1 and cluster.vowel:                 # accented vowels open more
            aus = {k: v * 1.15 for k, v in aus.items()}
        targets.append(aus)
    for i, p in enumerate(phones):                           # look-ahead coarticulation
        if _cluster(t, p).rank != t.deformable_rank:
            continue
        source = None
        for j in range(i + 1, len(phones)):
            if _is_silence(t, phones[j]):
                break
            if _is_vowel(t, phones[j]):
                source = j
                break
        if source is None:
            source = next((j for j in range(i - 1, -1, -1) if _is_vowel(t, phones[j])),
                          None)
        if source is None:
            continue
        borrowed = {k: v for k, v in targets[source].items() if key_term(k)[0] in MOUTH_SHAPE}
        own = {k: v for k, v in targets[i].items() if key_term(k)[0] not in MOUTH_SHAPE}
        jaw = targets[source].get(str(JAW), 0.0) * 0.6
        own[str(JAW)] = max(own.get(str(JAW), 0.0), jaw)
        targets[i] = {**own, **borrowed}
    poses = [(0.0, {})]
    for i, p in enumerate(phones):
        cluster = _cluster(t, p)
        if cluster.closure:
            earliest = (phones[i - 1].start + phones[i - 1].end) / 2 if i else 0.0
            if p.symbol.lower().startswith("m"):
                closed_from, closed_to = p.start, p.end
            else:
                closed_from = _closure_start(utterance, p.start, earliest, t)
                closed_to = p.start + 0.015
            # the burst is the release: closure poses keep their acoustic times (no visual lead)
            poses.append((closed_from + t.visual_lead, targets[i]))
            poses.append((closed_to + t.visual_lead, targets[i]))
        elif cluster.silence:              # a pause: the lips rest through it
            for time in _rest_times(p):
                poses.append((time, {}))
        else:
            poses.append(((p.start + p.end) / 2, targets[i]))
    poses.append((utterance.duration, {}))
    # closure for p, b, m is never blended away: no other pose falls inside a closure
    closures = []
    for i, p in enumerate(phones):
        if _cluster(t, p).closure:
            closures.append([x for x in poses if x[1] is targets[i]])
    spans = [(min(x[0] for x in c), max(x[0] for x in c)) for c in closures if c]
    kept = [x for x in poses if any(x[1] is targets[i] for i, p in enumerate(phones)
                                    if _cluster(t, p).closure)
            or not any(a < x[0] < b for a, b in spans)]
    return sorted(kept, key=lambda x: x[0])


def lips(utterance: Utterance, t: Tables, emotion) -> list[AUEvent]:
    poses = lip_poses(utterance, t)
    lead = t.visual_lead
    terms = sorted({k for _, aus in poses for k in aus})
    events = []
    for term in terms:
        au, side = key_term(term)
        points = []
        for time, aus in poses:
            time = max(0.0, time - lead)
            value = float(min(1.0, aus.get(term, 0.0)))
            if points and time - points[-1][0] < 0.004:
                points[-1] = (points[-1][0], max(points[-1][1], value))
            else:
                points.append((time, value))
        if len(points) >= 2 and any(v > 0 for _, v in points):
            events.append(AUEvent(au, side, f"rule:lips:{term}", keyframes=tuple(points)))
    return events


def _envelope(au, intensity, start, apex, release, end, source, side=None) -> AUEvent:
    start = max(0.0, start)
    apex, release = max(apex, start), max(release, apex)
    return AUEvent(au, side, source, float(min(1.0, intensity)), start, apex, release,
                   max(end, release))


def _blink(start: float, t: Tables, source: str) -> AUEvent:
    b = t.behaviour["blink"]
    return _envelope(45, 1.0, start, start + b["close"], start + b["close"] + b["hold"],
                     start + b["close"] + b["hold"] + b["open"], source)


def blinks(utterance: Utterance, t: Tables, emotion, rng) -> list[AUEvent]:
    b = t.behaviour["blink"]
    wanted = []
    for start, _ in utterance.pauses:
        wanted.append((start + 0.02, "rule:blink:pause"))
    last = max((w.end for w in utterance.words), default=utterance.duration)
    wanted.append((min(last + 0.02, utterance.duration), "rule:blink:phrase-end"))
    for p in utterance.phones:
        if p.stress == 1 and _is_vowel(t, p) and \
                rng.random() < b["stressed_probability"] * emotion["blink"]:
            wanted.append((p.start, "rule:blink:stress"))
    mean = b["periodic_mean"] / emotion["blink"]
    time = rng.lognormal(np.log(mean), b["periodic_sigma"]) * 0.5
    while time < utterance.duration:
        wanted.append((time, "rule:blink:periodic"))
        time += rng.lognormal(np.log(mean), b["periodic_sigma"])
    priority = {"rule:blink:pause": 0, "rule:blink:phrase-end": 0, "rule:blink:stress": 1,
                "rule:blink:periodic": 2}
    chosen: list[tuple[float, str]] = []
    for time, source in sorted(wanted, key=lambda w: (priority[w[1]], w[0])):
        if all(abs(time - other) >= b["min_gap"] for other, _ in chosen):
            chosen.append((time, source))
    return [_blink(time, t, source) for time, source in sorted(chosen)]


def _accent_vowels(utterance: Utterance, t: Tables):
    for index, word in enumerate(utterance.words):
        if not word.accented:
            continue
        vowels = [p for p in utterance.phones if p.word == index and _is_vowel(t, p)]
        stressed = [p for p in vowels if p.stress == 1] or vowels
        if stressed:
            yield index, stressed[0]


def brows(utterance: Utterance, t: Tables, emotion, rng) -> list[AUEvent]:
    a = t.behaviour["accent_brows"]
    speed, events = emotion["speed"], []
    for index, vowel in _accent_vowels(utterance, t):
        if emotion["signals"] < 1.0 and rng.random() > emotion["signals"]:
            continue
        for au, value in emotion["baton"].items():
            if value <= 0:
                continue
            events.append(_envelope(int(au), value * emotion["amplitude"],
                                    vowel.start - a["lead"] * speed, vowel.start,
                                    vowel.end + 0.05, vowel.end + 0.05 + a["release"] * speed,
                                    "rule:brows:accent"))
    words = utterance.words
    if words and words[-1].punctuation == "?":
        w = words[-1]
        for au, value in t.behaviour["question_brows"]["aus"].items():
            events.append(_envelope(int(au), value, w.start - 0.1, w.start + 0.1, w.end,
                                    w.end + 0.3, "rule:brows:question"))
    return events


def head(utterance: Utterance, t: Tables, emotion, rng) -> list[AUEvent]:
    h, speed, events = t.behaviour["head"], emotion["speed"], []
    nod = h["nod"]
    for index, vowel in _accent_vowels(utterance, t):
        events.append(_envelope(nod["au"], nod["intensity"] * emotion["amplitude"],
                                vowel.start - nod["lead"], vowel.start + 0.1 * speed,
                                vowel.start + 0.12 * speed, vowel.start + nod["length"] * speed,
                                "rule:head:nod"))
    punct = h["punctuator"]
    for start, _ in utterance.pauses:
        events.append(_envelope(punct["au"], punct["intensity"], start, start + 0.15,
                                start + 0.2, start + punct["length"], "rule:head:punctuator"))
    onset = h["onset"]
    first = min((w.start for w in utterance.words), default=0.0)
    events.append(_envelope(onset["au"], onset["intensity"], max(0.0, first - 0.2), first + 0.2,
                            first + 0.3, first + onset["length"], "rule:head:onset"))
    drift = h["drift"]
    direction = 51 if rng.random() < 0.5 else 52
    period = drift["period"] * speed
    time = max(0.0, first - 0.2)                     # the head drifts while the speech flows
    last = max((w.end for w in utterance.words), default=utterance.duration)
    while last - time >= 0.5:
        span = min(period, last - time)           # the last turn ends with the speech
        events.append(_envelope(direction, drift["intensity"] * emotion["amplitude"], time,
                                time + span * 0.4, time + span * 0.6, time + span,
                                "rule:head:drift"))
        direction = 52 if direction == 51 else 51
        time += period
    return events


def gaze(utterance: Utterance, t: Tables, emotion, rng) -> list[AUEvent]:
    g = t.behaviour["gaze_away"]
    first = min((w.start for w in utterance.words), default=0.0)
    au = 61 if rng.random() < 0.5 else 62
    return [_envelope(au, g["intensity"], max(0.0, first - 0.1), first + 0.15, first + g["length"],
                      first + g["length"] + 0.3, "rule:gaze:turn-start")]


def affect(utterance: Utterance, t: Tables, emotion, name: str) -> list[AUEvent]:
    """The emotion's display, from the clip's start until the last word, released after it."""
    events, speed = [], emotion["speed"]
    end = utterance.duration
    spoken = max((w.end for w in utterance.words), default=end)
    release = min(max(spoken, 0.4), max(end - 0.25 * speed, 0.4))
    for au, value in emotion["aus"].items():
        if value > 0:
            events.append(_envelope(int(au), value, 0.0, min(0.35 * speed, end / 3), release,
                                    min(release + 0.25 * speed, end), f"rule:emotion:{name}"))
    for index, vowel in _accent_vowels(utterance, t):
        for au, value in emotion["accent"].items():
            events.append(_envelope(int(au), value, vowel.start - 0.1 * speed, vowel.start,
                                    vowel.end, vowel.end + 0.3 * speed, f"rule:emotion:{name}:accent"))
    return events


REST_HOLD_S = 0.1     # the last stretch of every utterance in which no action is under way
# the head (AU51-58) is the slowest tissue (the skull's relax_ms 250): it settles over longer
HEAD_HOLD_S = 0.45


def _settled(events: list[AUEvent], duration: float) -> list[AUEvent]:
    """Every envelope over by ``duration - REST_HOLD_S`` (``HEAD_HOLD_S`` for head positions;
    one that would run on is shortened, one that would begin then is dropped), so that an
    utterance ends at rest."""
    import dataclasses

    kept = []
    for event in events:
        hold = HEAD_HOLD_S if 51 <= event.au <= 58 else REST_HOLD_S
        limit = max(duration - hold, 0.0)
        if event.keyframes or event.end <= limit:
            kept.append(event)
        elif event.apex < limit:
            release = min(event.release, event.apex + 0.6 * (limit - event.apex))
            kept.append(dataclasses.replace(event, release=release, end=limit))
    return kept


def script_for(utterance: Utterance, *, emotion: str = "neutral", seed: int = 0,
               audio: str | None = None, tables: Tables | None = None) -> AUScript:
    """The AU script for an utterance spoken with an emotion, by the viseme and behaviour
    ``tables`` (a model's; the built-in ones by default); every event names its rule."""
    t = tables or built_in_tables()
    e = t.emotion(emotion)
    rng = np.random.default_rng(seed)
    events = (lips(utterance, t, e) + blinks(utterance, t, e, rng) + brows(utterance, t, e, rng)
              + head(utterance, t, e, rng) + gaze(utterance, t, e, rng)
              + affect(utterance, t, e, emotion))
    events = _settled(events, utterance.duration)
    meta = {"emotion": emotion, "speech_rate": utterance.speech_rate,
            "words": [{"text": w.text, "start": round(w.start, 4), "end": round(w.end, 4),
                       "accented": w.accented} for w in utterance.words],
            "phones": [{"symbol": p.symbol, "start": round(p.start, 4), "end": round(p.end, 4),
                        "stress": p.stress} for p in utterance.phones]}
    return AUScript(tuple(events), float(utterance.duration), seed, audio, meta)
