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
        emotions = self.behaviour["emotions"]
        if name not in emotions:
            raise StructfaceError(f"unknown emotion; expected one of {', '.join(emotions)}",
                                  value=name)
        return emotions[name]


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
