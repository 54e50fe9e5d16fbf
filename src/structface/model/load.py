"""One loaded model: region database, macros, AU descriptions, AU catalogue, landmarks, and the
viseme and behaviour tables of the speech and behaviour layers."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from typing import Mapping

import numpy as np

from structface.model.aus import AUCatalog, load_aus
from structface.model.descriptions import DescriptionSet, load_descriptions
from structface.model.landmarks import LandmarkSet, load_landmarks
from structface.model.macros import MacroSet, load_macros
from structface.model.regions import RegionDB, load_regions
from structface.model.tables import Tables, load_tables

DATA_FILES = ("regions.yaml", "actions.macros", "au_descriptions.txt", "aus.yaml",
              "landmarks.yaml", "visemes.yaml", "behaviour.yaml")


@dataclass(frozen=True)
class Model:
    regions: RegionDB
    macros: MacroSet
    descriptions: DescriptionSet
    aus: AUCatalog
    landmarks: LandmarkSet
    tables: Tables

    @cached_property
    def canonical_frame(self) -> tuple[Mapping, Mapping]:
        """The region homes and rigid pivots on the canonical head, worked out once."""
        positions = {n: np.array(lm.position) for n, lm in self.landmarks.landmarks.items()}
        return self.regions.homes(positions), self.regions.pivots(positions)

    def __repr__(self) -> str:
        return (f"<Model: {len(self.regions.regions)} regions, {len(self.aus.aus)} AUs, "
                f"{len(self.tables.clusters)} viseme clusters, "
                f"{len(self.tables.emotions)} emotions>")


def load_model(*, regions: Path | None = None, actions: Path | None = None,
               descriptions: Path | None = None, aus: Path | None = None,
               landmarks: Path | None = None, visemes: Path | None = None,
               behaviour: Path | None = None) -> Model:
    """Load every data file (the built-in one where a path is None), validated together.

    Nothing half-loaded is kept: any error raises StructfaceError and returns nothing.
    """
    key = tuple(None if p is None else str(Path(p).resolve())
                for p in (regions, actions, descriptions, aus, landmarks, visemes, behaviour))
    if all(k is None for k in key):
        return _default_model()
    return _load(*key)


@lru_cache(maxsize=1)
def _default_model() -> Model:
    return _load(None, None, None, None, None, None, None)


def _load(regions, actions, descriptions, aus, landmarks, visemes, behaviour) -> Model:
    landmark_set = load_landmarks(landmarks)
    region_db = load_regions(regions, landmarks=landmark_set)
    catalog = load_aus(aus)
    macros = load_macros(actions, regions=region_db)
    described = load_descriptions(descriptions, regions=region_db, catalog=catalog)
    tables = load_tables(visemes, behaviour, catalog=catalog)
    return Model(region_db, macros, described, catalog, landmark_set, tables)


def face_frame(model: Model, landmark_positions: Mapping | None = None):
    """Region homes and rigid pivots on a face (the canonical head by default)."""
    if landmark_positions is None:
        homes, pivots = model.canonical_frame
        return dict(homes), dict(pivots)
    return model.regions.homes(landmark_positions), model.regions.pivots(landmark_positions)
