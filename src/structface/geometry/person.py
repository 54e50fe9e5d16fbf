"""People: identities drawn from the scan head's identity modes, as ``--face person:SEED``.

``person`` is ICT-FaceKit's generic neutral head as it comes (geometry/scanhead.py);
``person:SEED`` adds its first identity modes with weights the seed draws (each N(0, 1),
redrawn until within two standard deviations), and colours the skin by a tone of the Monk
scale (or a measured colour, six hex digits) and the eyes and hair by name, each drawn from the seed where the spec leaves it out:
``person:7?skin=3&eyes=blue&hair=blonde``. A range, ``person:1-40``, names forty people (batch
specs). The tables are data/people.yaml. The same spec is the same face, byte for byte.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

import numpy as np

from structface.colour import linear
from structface.errors import StructfaceError

PREFIX = "person"
MAX_SEED = 2 ** 31 - 1
MAX_RANGE = 10_000
OPTIONS = ("skin", "eyes", "hair")
_SPEC = re.compile(r"person(?::(?P<seeds>[^?]*))?(?:\?(?P<options>.*))?", re.DOTALL)
# each seed's own streams: the shape's weights and the colours apart, so that setting a
# colour never changes the face's shape
_SHAPE, _LOOKS = 0, 1


@dataclass(frozen=True)
class Person:
    """One identity: a seed (None: the scan's own neutral head) and the colours the spec sets
    (None: the seed's draw; for the unseeded head, its own colours)."""

    seed: int | None = None
    skin: int | str | None = None       # a Monk tone 1-10, or a lit skin colour's hex digits
    eyes: str | None = None
    hair: str | None = None
    weights: tuple[float, ...] | None = None    # the identity modes' weights, not the seed's
    fitted: str | None = None           # a fitted face's folder (geometry/photofit.py)

    @property
    def name(self) -> str:
        """The spec in its canonical form (seed, then skin, eyes and hair as given)."""
        if self.fitted is not None:
            return self.fitted
        options = "&".join(f"{key}={getattr(self, key)}" for key in OPTIONS
                           if getattr(self, key) is not None)
        return PREFIX + ("" if self.seed is None else f":{self.seed}") + \
            (f"?{options}" if options else "")


@dataclass(frozen=True)
class Looks:
    """A person's colours (linear RGB albedo): None keeps the scan head's own."""

    skin: np.ndarray | None = None
    iris: np.ndarray | None = None
    rim: np.ndarray | None = None
    hair: np.ndarray | None = None
    photo: np.ndarray | None = None     # a fitted face's colours per vertex


def is_person(spec: str) -> bool:
    """Whether ``spec`` names a person (well formed or not: ``parse`` says what is wrong)."""
    return spec == PREFIX or spec.startswith((PREFIX + ":", PREFIX + "?"))


def parse(spec: str) -> Person:
    """The person ``spec`` names; a range or a malformed spec is refused, naming the part."""
    people = _parse(spec)
    if len(people) != 1:
        raise StructfaceError("a range of people names several faces: give one seed here (a "
                              "range is for batch specs)", value=spec)
    return people[0]


def expand(spec: str) -> list[str]:
    """The canonical names of the people ``spec`` names (``person:1-3`` is three); any other
    face name is itself."""
    if not is_person(spec):
        return [spec]
    return [person.name for person in _parse(spec)]


def _parse(spec: str) -> list[Person]:
    match = _SPEC.fullmatch(spec)
    if match is None:
        raise StructfaceError("a person is person, person:SEED or person:SEED?skin=1-10&eyes="
                              "NAME&hair=NAME", value=spec)
    options = _options(match["options"], spec)
    seeds = match["seeds"]
    if seeds is None:
        return [Person(None, **options)]
    return [Person(seed, **options) for seed in _seeds(seeds, spec)]


def _seeds(text: str, spec: str) -> range:
    bounds = text.split("-")
    if len(bounds) > 2 or not all(re.fullmatch(r"[0-9]{1,10}", b) for b in bounds):
        raise StructfaceError(f"a person's seed is a whole number 0-{MAX_SEED} (or a range "
                              f"FIRST-LAST for a batch)", value=text)
    first, last = int(bounds[0]), int(bounds[-1])
    if last > MAX_SEED:
        raise StructfaceError(f"a person's seed is at most {MAX_SEED}", value=text)
    if last < first:
        raise StructfaceError("a range of people runs from the lower seed to the higher",
                              value=text)
    if last - first + 1 > MAX_RANGE:
        raise StructfaceError(f"a range of people names at most {MAX_RANGE}", value=text)
    return range(first, last + 1)


def _options(text: str | None, spec: str) -> dict:
    if not text:
        return {}
    tables = _tables()
    out: dict = {}
    for pair in text.split("&"):
        key, _, value = pair.partition("=")
        if key not in OPTIONS:
            raise StructfaceError(f"a person's options are {', '.join(OPTIONS)} "
                                  f"(person:SEED?skin=4&eyes=blue&hair=black)", value=key)
        if key in out:
            raise StructfaceError(f"a person's {key} is given twice", value=spec)
        if key == "skin":
            out[key] = _skin(value, len(tables["skin"]["tones"]))
        elif key == "hair" and re.fullmatch(r"[0-9a-fA-F]{6}", value):
            out[key] = value.lower()
        else:
            if value not in tables[key]:
                raise StructfaceError(f"{key} colours are {', '.join(tables[key])}",
                                      value=value)
            out[key] = value
    return out


def _skin(value: str, tones: int) -> int | str:
    if re.fullmatch(r"[0-9a-fA-F]{6}", value):
        return value.lower()
    if not re.fullmatch(r"[0-9]{1,2}", value) or not 1 <= int(value) <= tones:
        raise StructfaceError(f"skin is a tone of the Monk scale, 1 (lightest) to {tones} "
                              f"(darkest), or a lit skin colour as six hex digits (c68642)",
                              value=value)
    return int(value)


def weights_of(person: Person) -> np.ndarray | None:
    """The identity modes' weights of ``person`` (None: the scan's own neutral head)."""
    if person.weights is not None:
        return np.asarray(person.weights, dtype=float)
    return None if person.seed is None else coefficients(person.seed)


def fitted(folder: str) -> Person:
    """The person a fitted face's folder describes (``structface fit``)."""
    from structface.geometry.fitted import read_face
    data, _ = read_face(folder)
    return Person(skin=data.get("skin"), eyes=data.get("eyes"), hair=data.get("hair"),
                  weights=tuple(float(w) for w in data["identity"]), fitted=str(folder))


def coefficients(seed: int) -> np.ndarray:
    """The identity modes' weights of ``seed``: each N(0, 1), redrawn until within the
    table's ``within_sd``."""
    tables = _tables()
    count, bound = int(tables["modes"]), float(tables["within_sd"])
    rng = np.random.default_rng([seed, _SHAPE])
    weights = rng.standard_normal(count)
    outside = np.abs(weights) > bound
    while outside.any():
        weights[outside] = rng.standard_normal(int(outside.sum()))
        outside = np.abs(weights) > bound
    return weights


def looks(person: Person) -> Looks:
    """The person's colours: those the spec sets, the seed's draw for the rest; the
    unseeded head keeps its own where the spec sets none."""
    tables = _tables()
    tone, eyes, hair = person.skin, person.eyes, person.hair
    if person.seed is not None and person.weights is None:
        rng = np.random.default_rng([person.seed, _LOOKS])
        drawn_tone = int(rng.integers(1, len(tables["skin"]["tones"]) + 1))
        tone = tone or drawn_tone
        shares = next(d for d in tables["draws"] if _nearest_tone(tone) <= int(d["tones"]))
        drawn_eyes, drawn_hair = (_draw(rng, shares[key]) for key in ("eyes", "hair"))
        eyes, hair = eyes or drawn_eyes, hair or drawn_hair
    eye = tables["eyes"][eyes] if eyes else None
    photo = None
    if person.fitted is not None:
        from structface.geometry.fitted import read_face
        photo = read_face(person.fitted)[1]
    return Looks(skin=None if tone is None else skin_albedo(tone),
                 iris=None if eye is None else np.array(eye["iris"], dtype=float),
                 rim=None if eye is None else np.array(eye["rim"], dtype=float),
                 hair=None if hair is None else _hair_albedo(hair),
                 photo=photo)


def skin_albedo(tone: int | str) -> np.ndarray:
    """The albedo whose lit face shows Monk tone ``tone``'s swatch (people.yaml), or the
    colour ``tone`` spells in hex digits."""
    skin = _tables()["skin"]
    digits = skin["tones"][tone - 1].lstrip("#") if isinstance(tone, int) else tone
    swatch = np.array([int(digits[i:i + 2], 16) for i in (0, 2, 4)]) / 255.0
    return linear(swatch) / lit_gain()


def lit_gain() -> float:
    """The ratio of the rendered to the albedo colour on a front render's lit face
    (people.yaml): a colour seen lit, over it, is the albedo that shows it."""
    return float(_tables()["skin"]["lit_gain"])


def mode_count() -> int:
    """How many of the scan head's identity modes a person is drawn from (people.yaml)."""
    return int(_tables()["modes"])


def _hair_albedo(hair: str) -> np.ndarray:
    """A named hair colour's albedo, or the one whose lit colour six hex digits give."""
    tables = _tables()
    if hair in tables["hair"]:
        return np.array(tables["hair"][hair], dtype=float)
    return skin_albedo(hair)


def _nearest_tone(skin: int | str) -> int:
    """The Monk tone nearest ``skin`` in lightness (a tone is itself)."""
    if isinstance(skin, int):
        return skin
    tones = range(1, len(_tables()["skin"]["tones"]) + 1)
    luminance = np.array([0.2126, 0.7152, 0.0722])
    target = skin_albedo(skin) @ luminance
    return min(tones, key=lambda tone: abs(skin_albedo(tone) @ luminance - target))


def _draw(rng: np.random.Generator, shares: dict) -> str:
    names = list(shares)
    weights = np.array([float(shares[n]) for n in names])
    return names[int(rng.choice(len(names), p=weights / weights.sum()))]


def how_to() -> str:
    """How to make a person, for ``structface faces`` (several lines)."""
    tables = _tables()
    return (f"person:SEED (0-{MAX_SEED}): a person drawn from the scan head's identity modes;\n"
            f"  options: ?skin=1-{len(tables['skin']['tones'])} (the Monk scale, light to dark) "
            f"or skin=HEX (a lit skin colour, c68642)\n"
            f"  &eyes={'|'.join(tables['eyes'])}\n"
            f"  &hair={'|'.join(tables['hair'])} or hair=HEX\n"
            f"  e.g. person:7?skin=4&eyes=blue; batch specs take ranges, person:1-40")


@functools.lru_cache(maxsize=1)
def _tables() -> dict:
    from structface.model.landmarks import default_path
    from structface.yamlio import load_data_file

    _, data = load_data_file(None, default_path("people.yaml"), format_tag="structface-people/1",
                             keys={"modes", "within_sd", "skin", "eyes", "hair", "draws"},
                             what="the people tables")
    return data
