"""The behaviour and viseme tables (data/behaviour.yaml, data/visemes.yaml), loaded once."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import Mapping

from structface.errors import StructfaceError
from structface.model.landmarks import default_path
from structface.yamlio import load_data_file


@dataclass(frozen=True)
class Cluster:
    name: str
    rank: int
    aus: Mapping[str, float]        # FACS terms ("28B", "24") -> intensity
    closure: bool


@dataclass(frozen=True)
class Tables:
    clusters: Mapping[str, Cluster]
    by_symbol: Mapping[str, str]    # espeak or ARPAbet symbol -> cluster name
    rate: Mapping[str, Mapping[str, float]]
    visual_lead: float
    closure_search: float
    deformable_rank: int
    behaviour: Mapping

    def cluster_of(self, symbol: str) -> Cluster:
        name = self.by_symbol.get(symbol) or self.by_symbol.get(symbol.upper()) or \
            self.by_symbol.get(symbol.rstrip(":#2-/").strip())
        return self.clusters[name or "velar"]

    def emotion(self, name: str) -> Mapping:
        """An emotion's table, or a blend such as ``happiness:0.5+surprise:0.5`` (weights 0-1;
        ``sadness:0.4`` is a weak sadness): displays and actions scale by weight, rates and
        factors mix by weight with neutral filling the rest."""
        emotions = self.behaviour["emotions"]
        parts = []
        for piece in str(name).split("+"):
            label, _, weight = piece.strip().partition(":")
            if label not in emotions:
                raise StructfaceError(f"unknown emotion; expected one of {', '.join(emotions)}, "
                                      f"or a blend such as happiness:0.5+surprise:0.5",
                                      value=label)
            try:
                w = float(weight) if weight else 1.0
            except ValueError:
                w = float("nan")
            if not 0.0 <= w <= 1.0:
                raise StructfaceError("an emotion's weight is a number from 0 to 1", value=piece)
            parts.append((emotions[label], w))
        if len(parts) == 1 and parts[0][1] == 1.0:
            return parts[0][0]
        total = sum(w for _, w in parts)
        if total > 1.0 + 1e-9:
            raise StructfaceError("the weights of a blend add up to at most 1", value=name)
        parts.append((emotions["neutral"], 1.0 - total))
        blend = {}
        for key in ("aus", "baton", "accent"):
            mixed: dict = {}
            for table, w in parts:
                for au, value in table[key].items():
                    mixed[au] = mixed.get(au, 0.0) + w * value
            blend[key] = mixed
        for key in ("signals", "amplitude", "speed", "blink"):
            blend[key] = sum(w * table[key] for table, w in parts)
        blend["voice"] = {k: sum(w * table["voice"][k] for table, w in parts)
                          for k in ("pitch", "range", "rate")}
        return blend


@lru_cache(maxsize=1)
def tables() -> Tables:
    _, visemes = load_data_file(None, default_path("visemes.yaml"),
                                format_tag="structface-visemes/1",
                                keys={"rate", "visual_lead_s", "closure_search_s",
                                      "deformable_rank", "clusters"}, what="the viseme table")
    _, behaviour = load_data_file(None, default_path("behaviour.yaml"),
                                  format_tag="structface-behaviour/1",
                                  keys={"blink", "accent_brows", "question_brows", "head",
                                        "gaze_away", "emotions"}, what="the behaviour table")
    clusters, by_symbol = {}, {}
    for name, body in visemes["clusters"].items():
        clusters[name] = Cluster(name, int(body["rank"]),
                                 MappingProxyType({str(k): float(v) for k, v in body["aus"].items()}),
                                 bool(body.get("closure", False)))
        for symbol in list(body.get("espeak", [])) + list(body.get("arpabet", [])):
            by_symbol.setdefault(str(symbol), name)
    return Tables(MappingProxyType(clusters), MappingProxyType(by_symbol),
                  MappingProxyType(dict(visemes["rate"])), float(visemes["visual_lead_s"]),
                  float(visemes["closure_search_s"]), int(visemes["deformable_rank"]), behaviour)
