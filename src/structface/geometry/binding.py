"""Binding any point set to the region database (paper section 5: physical information).

Region membership and centroids are computed from the mesh and its landmarks, never stored per
mesh, so one region file drives every resolution and a user's own scan:

1. Furrow strips: the vertices within ``width``/2 of a furrow's landmark path.
2. The other skin vertices grow outward from each region's home over the mesh's edges (a
   geodesic Voronoi partition), never through a furrow strip: a furrow parts its two sides.
3. Skin weights (paper 7.4): a vertex follows its region's centroid and the nearest centroid of a
   neighbouring region, by closeness. Optionally (the default) these weights are then smoothed over
   the surface, without crossing furrows, which removes the paper's seams at region borders.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from structface.geometry.mesh import Mesh
from structface.geometry.skin import skin_neighbours
from structface.model.regions import RegionDB

RIGID_PARTS = {"left-eyeball": "left-eyeball", "right-eyeball": "right-eyeball",
               "left-caruncle": "skull", "right-caruncle": "skull",
               "left-socket": "skull", "right-socket": "skull",
               "upper-teeth": "skull", "lower-teeth": "jaw", "tongue": "tongue",
               "upper-gums": "skull", "lower-gums": "jaw"}


@dataclass(frozen=True)
class MeshBinding:
    """How each vertex follows the regions: ``soft`` (n x R sparse) blends region displacements;
    ``rigid`` lists (region index, vertex indices, weights) that follow a rigid figure;
    ``crease`` (n x R sparse) blends the regions' wrinkles and lines: each region's show on its
    own vertices, fading over its smoothing distance into its neighbours' (not by the skin
    weights, which let a vertex follow the nearest neighbouring region's centroid wherever it
    lies: the scalp followed the forehead, and so wore its wrinkles, to the crown)."""

    labels: np.ndarray                 # (n,) region index of each vertex
    furrow_region: np.ndarray          # (n,) the furrow a vertex's groove follows, or -1
    furrow_profile: np.ndarray         # (n,) groove depth profile, 1 on the path, 0 at its edge
    soft: sp.csr_matrix                # (n, R)
    rigid: tuple                       # ((region index, vertices, weights), ...)
    centroids: np.ndarray              # (R, 3) centroid of each region's vertices (nan if none)
    crease: sp.csr_matrix              # (n, R)


def mesh_edges(triangles: np.ndarray) -> np.ndarray:
    """Each edge of the triangles once, (lower, higher vertex), sorted: by one integer key per
    edge, since ``np.unique(axis=0)`` sorts rows as structured records, about 10 times slower
    (45 ms of a 4,798-point head's loading)."""
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    low, high = edges.min(axis=1).astype(np.int64), edges.max(axis=1).astype(np.int64)
    span = int(high.max(initial=0)) + 1
    keys = np.unique(low * span + high)
    return np.column_stack([keys // span, keys % span]).astype(triangles.dtype, copy=False)


def _segment_distance(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    best = np.full(len(points), np.inf)
    for a, b in zip(path[:-1], path[1:]):
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(ab @ ab, 1e-12), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
    if len(path) == 1:
        best = np.linalg.norm(points - path[0], axis=1)
    return best


def _furrow_paths(regions: RegionDB, landmark_positions):
    """(name, furrow properties, path (k, 3)) of each furrow with a landmark path, in the
    database's order."""
    for name, region in regions.regions.items():
        if region.furrow is not None and region.path:
            yield name, region.furrow, np.array([landmark_positions[n] for n in region.path])


def furrow_crossings(vertices: np.ndarray, edges: np.ndarray, regions: RegionDB,
                     landmark_positions) -> np.ndarray:
    """(E,): the edges that cross a furrow's path, seen from the front (the furrows lie on
    the face). A furrow's strip alone is no barrier where the mesh's edges are longer than
    the strip is wide: on head-5000 (5-mm columns, a 3-mm nasolabial strip) the lip corner
    grew past the furrow onto the cheek, and the cheek blended with the lip there."""
    p, q = vertices[edges[:, 0]], vertices[edges[:, 1]]
    length = np.linalg.norm(p - q, axis=1)
    crossing = np.zeros(len(edges), dtype=bool)
    for _, furrow, path in _furrow_paths(regions, landmark_positions):
        near = _segment_distance((p + q) / 2, path) < length + furrow.width
        for a, b in zip(path[:-1], path[1:]):
            crossing[near] |= _cross_in_front(p[near, :2], q[near, :2], a[:2], b[:2])
    return crossing


def _cross_in_front(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether each segment p-q properly crosses the segment a-b, in the plane."""
    def side(o, d, x):
        return d[..., 0] * (x[..., 1] - o[..., 1]) - d[..., 1] * (x[..., 0] - o[..., 0])
    ab = b - a
    pq = q - p
    return (side(a, ab, p) * side(a, ab, q) < 0) & (side(p, pq, a) * side(p, pq, b) < 0)


def furrow_grooves(mesh: Mesh, regions: RegionDB, landmark_positions, labels):
    """Per vertex: the nearest furrow path within its width (skin only) and a smooth profile."""
    names = regions.names
    region = np.full(mesh.points, -1, dtype=np.int64)
    profile = np.zeros(mesh.points)
    skin = mesh.part_mask("skin") if "skin" in mesh.part_names else np.ones(mesh.points, bool)
    for name, spec, path in _furrow_paths(regions, landmark_positions):
        i = names.index(name)
        dist = _segment_distance(mesh.vertices, path)
        value = np.clip(1.0 - (dist / spec.width) ** 2, 0.0, 1.0) * skin
        better = value > profile
        region[better] = i
        profile[better] = value[better]
    return region, profile


def region_labels(mesh: Mesh, regions: RegionDB, landmark_positions, homes,
                  edges: np.ndarray, crossing: np.ndarray) -> np.ndarray:
    """Each vertex's region: rigid parts by mesh part, furrow strips along their paths, and
    the rest grown over ``edges`` (``mesh_edges``) but those ``crossing`` a furrow's path."""
    names = regions.names
    index = {n: i for i, n in enumerate(names)}
    labels = np.full(mesh.points, -1, dtype=np.int64)
    v = mesh.vertices
    for part, region in RIGID_PARTS.items():
        if region in index:
            labels[mesh.part_mask(part)] = index[region]
    mouth = mesh.part_mask("mouth")
    if mouth.any():
        upper = v[:, 1] > homes["jaw"][1] + 23.0
        labels[mouth & upper] = index["skull"]
        labels[mouth & ~upper] = index["jaw"]
    skin = labels < 0
    # furrow strips
    furrow_distance = np.full(mesh.points, np.inf)
    for name, furrow, path in _furrow_paths(regions, landmark_positions):
        dist = _segment_distance(v, path)
        strip = skin & (dist <= furrow.width / 2) & (dist < furrow_distance)
        labels[strip] = index[name]
        furrow_distance = np.where(strip, dist, furrow_distance)
    # grow the other regions over the skin, from their homes, around the furrows
    free = skin & (labels < 0)
    seeds, seed_regions = _seeds(mesh, regions, homes, free)
    keep = free[edges[:, 0]] & free[edges[:, 1]] & ~crossing
    e = edges[keep]
    length = np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1) + 1e-9
    from scipy.sparse.csgraph import dijkstra    # only when a face is bound, not when it loads

    graph = sp.coo_matrix((length, (e[:, 0], e[:, 1])), shape=(mesh.points, mesh.points)).tocsr()
    dist, _, sources = dijkstra(graph, directed=False, indices=np.array(seeds), min_only=True,
                                return_predecessors=True)
    seed_to_region = dict(zip(seeds, seed_regions))
    reached = free & np.isfinite(dist)
    labels[reached] = [seed_to_region[s] for s in sources[reached]]
    stray = free & ~np.isfinite(dist)
    if stray.any():                        # islands the graph cannot reach: nearest seed
        d = np.linalg.norm(v[stray][:, None, :] - v[np.array(seeds)][None], axis=2)
        labels[stray] = np.array(seed_regions)[d.argmin(axis=1)]
    return labels


def _grown_regions(regions: RegionDB) -> list[str]:
    """The regions that grow over the free skin (not furrows, bones but the jaw, rigid parts)."""
    return [name for name, region in regions.regions.items()
            if not (region.is_furrow or name in RIGID_PARTS.values() or name == "skull"
                    or (region.is_rigid and name != "jaw"))]


def _seeds(mesh: Mesh, regions: RegionDB, homes, free: np.ndarray) -> tuple[list, list]:
    """The vertices each growing region starts from: its site's landmark vertices. A vertex two
    regions' sites name goes to the one whose home is nearer (on a coarse head one vertex can
    be the nearest to the upper lip's peak and to the lower lip's inner edge); a region left
    without one starts from the free vertex nearest its home that no region has taken."""
    names = regions.names
    index = {n: i for i, n in enumerate(names)}
    v = mesh.vertices
    grown = _grown_regions(regions)
    owner: dict[int, str] = {}
    for name in grown:
        home = np.asarray(homes[name])
        for landmark in regions.regions[name].site:
            vertex = mesh.landmarks.get(landmark)
            if vertex is None or not free[vertex]:
                continue
            rival = owner.get(vertex)
            if rival is None or (np.linalg.norm(v[vertex] - home)
                                 < np.linalg.norm(v[vertex] - np.asarray(homes[rival]))):
                owner[vertex] = name
    seeds, seed_regions = [], []
    for vertex, name in owner.items():
        seeds.append(int(vertex))
        seed_regions.append(index[name])
    claimed, seeded = set(seeds), set(owner.values())
    free_ids = np.flatnonzero(free)
    for name in grown:
        if name in seeded:
            continue
        home = np.asarray(homes[name])
        order = free_ids[np.argsort(np.linalg.norm(v[free_ids] - home, axis=1))]
        vertex = next((int(c) for c in order[:64] if int(c) not in claimed), int(order[0]))
        seeds.append(vertex)
        seed_regions.append(index[name])
        claimed.add(vertex)
    return seeds, seed_regions


def bind_mesh(mesh: Mesh, regions: RegionDB, landmark_positions, homes, *,
              smooth: bool = True) -> MeshBinding:
    attached = np.isin(mesh.part, [i for i, p in enumerate(mesh.part_names)
                                   if p in ATTACHED_PARTS])
    if attached.any():
        return _attach(mesh, attached, regions, landmark_positions, homes, smooth)
    names = regions.names
    n_regions = len(names)
    edges = mesh_edges(mesh.triangles)
    crossing = furrow_crossings(mesh.vertices, edges, regions, landmark_positions)
    labels = region_labels(mesh, regions, landmark_positions, homes, edges, crossing)
    v = mesh.vertices
    centroids = np.full((n_regions, 3), np.nan)
    for r in range(n_regions):
        members = labels == r
        centroids[r] = v[members].mean(axis=0) if members.any() else np.asarray(homes[names[r]])
    neighbours = skin_neighbours(regions)
    index = {n: i for i, n in enumerate(names)}
    rows, cols, vals = [], [], []
    rigid_region = np.array([regions.regions[n].is_rigid for n in names])
    for r in range(n_regions):
        members = np.flatnonzero(labels == r)
        if not len(members):
            continue
        candidates = np.array(sorted(index[c] for c in neighbours[names[r]]), dtype=np.int64)
        if rigid_region[r] or not len(candidates):
            rows.append(members)
            cols.append(np.full(len(members), r))
            vals.append(np.ones(len(members)))
            continue
        d_other = np.linalg.norm(v[members][:, None, :] - centroids[candidates][None], axis=2)
        d_j = d_other.min(axis=1)
        d_k = np.linalg.norm(v[members] - centroids[r], axis=1)
        w = np.where(d_k + d_j > 0, d_j / np.maximum(d_k + d_j, 1e-12), 1.0)
        share = _partner_shares(d_other, d_j)
        rows += [members] * (1 + len(candidates))
        cols += [np.full(len(members), r)] + [np.full(len(members), c) for c in candidates]
        vals += [w] + [(1.0 - w) * share[:, k] for k in range(len(candidates))]
    weights = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                            shape=(mesh.points, n_regions))
    weights.eliminate_zeros()           # the neighbours too far to share a vertex's blend
    own = sp.csr_matrix((np.ones(mesh.points), (np.arange(mesh.points), labels)),
                        shape=(mesh.points, n_regions))
    crease = own
    if smooth:
        weights, crease = _smooth((weights, own), mesh, labels, regions, rigid_region,
                                  edges, crossing)
    rigid = []
    weights = weights.tocsc()
    for r in np.flatnonzero(rigid_region):
        column = weights[:, r].toarray().ravel()
        verts = np.flatnonzero(column > 0)
        if len(verts):
            rigid.append((int(r), verts, column[verts]))
    soft = weights.tolil()
    for r in np.flatnonzero(rigid_region):
        soft[:, r] = 0
    groove_region, groove_profile = furrow_grooves(mesh, regions, landmark_positions, labels)
    return MeshBinding(labels, groove_region, groove_profile, soft.tocsr(), tuple(rigid),
                       centroids, crease.tocsr())


# parts that grow from the skin (the brows' hairs, the lashes) or lie on it (a scan's lacrimal
# fluid, along the lids' margins): each of their points follows the skin under it or at its
# strand's root, the blend of the ATTACH_NEIGHBOURS skin points nearest by inverse distance,
# instead of being bound as an island of its own (whose blend differed from the skin's: hairs
# would sink into the brow or float off it as it moved; a lash's tip would follow the brow,
# not the lid)
ATTACHED_PARTS = ("brow-hairs", "lashes", "lacrimal-fluid")
HAIR_PARTS = ("brow-hairs", "lashes")
ATTACH_NEIGHBOURS = 4
# a hair's point this near the skin (mm) follows the skin under itself (a hair lying on the
# brow, so that it stretches and bunches with it); one farther out, the skin at its strand's
# root. A point of a part that is not hair follows the skin nearest it.
ATTACH_ON_SKIN = 1.0


def _attach(mesh: Mesh, attached: np.ndarray, regions, landmark_positions, homes,
            smooth: bool) -> MeshBinding:
    """The binding of ``mesh`` bound without its ``attached`` points, each of which then takes
    the blend of the skin under it."""
    from scipy.spatial import cKDTree

    kept = np.flatnonzero(~attached)
    renumber = np.full(mesh.points, -1, dtype=np.int64)
    renumber[kept] = np.arange(len(kept))
    inner = renumber[mesh.triangles]
    base = Mesh(mesh.name, mesh.vertices[kept], inner[(inner >= 0).all(axis=1)],
                mesh.colors[kept], mesh.material[kept], mesh.part[kept], mesh.part_names,
                {k: int(renumber[v]) for k, v in mesh.landmarks.items() if renumber[v] >= 0})
    bound = bind_mesh(base, regions, landmark_positions, homes, smooth=smooth)
    skin = np.flatnonzero(base.part_mask("skin"))
    on = np.flatnonzero(attached)
    tree = cKDTree(base.vertices[skin])
    gap, _ = tree.query(mesh.vertices[on])
    hair = np.isin(mesh.part[on], [i for i, p in enumerate(mesh.part_names) if p in HAIR_PARTS])
    anchor = np.where(((gap < ATTACH_ON_SKIN) | ~hair)[:, None], mesh.vertices[on],
                      mesh.vertices[_roots(mesh, on)])
    nearest, weight = skin_anchors(tree, anchor)
    blend = sp.csr_matrix((weight.ravel(), (np.repeat(np.arange(len(on)), ATTACH_NEIGHBOURS),
                                            skin[nearest].ravel())),
                          shape=(len(on), base.points))
    rows = sp.csr_matrix((np.ones(mesh.points), (np.r_[kept, on],
                                                 np.arange(mesh.points))),
                         shape=(mesh.points, mesh.points))
    widen = lambda m: (rows @ sp.vstack([m, blend @ m])).tocsr()
    labels = np.empty(mesh.points, dtype=bound.labels.dtype)
    labels[kept], labels[on] = bound.labels, bound.labels[skin[nearest[:, 0]]]
    furrow = np.full(mesh.points, -1, dtype=bound.furrow_region.dtype)
    furrow[kept] = bound.furrow_region
    profile = np.zeros(mesh.points)
    profile[kept] = bound.furrow_profile
    rigid = tuple((r, kept[verts], w) for r, verts, w in bound.rigid)
    return MeshBinding(labels, furrow, profile, widen(bound.soft), rigid, bound.centroids,
                       widen(bound.crease))


def skin_anchors(skin, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """How an attached point follows the skin: for each of ``points``, the ATTACH_NEIGHBOURS
    skin points nearest it (indices into the skin's points, which ``skin``, a cKDTree, holds)
    and their inverse-distance weights, each row summing to 1."""
    distance, nearest = skin.query(points, k=ATTACH_NEIGHBOURS)
    weight = 1.0 / np.maximum(distance, 1e-6)
    return nearest, weight / weight.sum(axis=1, keepdims=True)


def _roots(mesh: Mesh, points: np.ndarray) -> np.ndarray:
    """For each of ``points``, the first point of the strand (the connected triangles) it
    belongs to: a hair's root."""
    from scipy.sparse.csgraph import connected_components

    edges = mesh_edges(mesh.triangles)
    inside = np.isin(edges, points).all(axis=1)
    e = edges[inside]
    graph = sp.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(mesh.points, mesh.points))
    _, strand = connected_components(graph, directed=False)
    first = np.full(strand.max() + 1, mesh.points, dtype=np.int64)
    np.minimum.at(first, strand[points], points)
    return first[strand[points]]


# a vertex whose edges are within this many times its smoothing distance takes one blur step
# (``_smooth``), however many its distance allows
FIRST_STEP_REACH = 1.5
# a neighbouring region shares a vertex's blend while its centroid is nearer than this many
# times the nearest one's
PARTNER_REACH = 1.5


def _partner_shares(distances: np.ndarray, nearest: np.ndarray) -> np.ndarray:
    """(m, C): how a region's members split the blend they take from its neighbours, from
    their distances to the neighbours' centroids: the nearest neighbour's share is largest,
    and one a little farther has a share that fades to nothing at PARTNER_REACH times the
    nearest distance. Handing the whole blend to the nearest alone made a step where the
    nearest changed (the open lower lip dropped 2.6 mm within 1.8 mm where its partner turned
    from the medial lip, which the jaw drops 16 mm, to the corner, which it drops 7)."""
    ratio = distances / np.maximum(nearest, 1e-12)[:, None]
    fade = np.clip((PARTNER_REACH - ratio) / (PARTNER_REACH - 1.0), 0.0, 1.0) ** 2
    return fade / fade.sum(axis=1, keepdims=True)


def _smooth(matrices: tuple, mesh: Mesh, labels, regions: RegionDB, rigid_region,
            edges: np.ndarray, crossing: np.ndarray) -> tuple:
    """Each of ``matrices`` (n x R weights) with every vertex's row averaged with its
    neighbours' on the mesh, a few times, never across a furrow, and normalised per row.
    Any two regions that share a mesh edge are one continuous skin there, whether or not the
    region graph connects them (it says where motion goes): limited to skin neighbours, the
    blur left a cliff wherever regions that move apart touch (the medial brow and the nose
    root at 4E, the lip corner and the cheek at 13E, the chin and the jaw's skin at 27E); the
    default heads part the lips and lids with twin vertices, and the region file's `//`
    connections part them where a mesh joins them (``_parted``). An ordinary vertex never
    listens to a furrow's strip, nor along an edge that crosses a furrow's path (``crossing``,
    one flag per edge of ``edges``, the mesh's ``mesh_edges``)."""
    names = regions.names
    furrow = np.array([regions.regions[n].is_furrow for n in names])
    a, b = edges[:, 0], edges[:, 1]
    la, lb = labels[a], labels[b]
    ok = ~rigid_region[la] & ~rigid_region[lb] & (~crossing | furrow[la] | furrow[lb]) & \
        ~_parted(regions)[la, lb]
    a_listens = ok & (~furrow[lb] | furrow[la])
    b_listens = ok & (~furrow[la] | furrow[lb])
    src = np.concatenate([a[a_listens], b[b_listens]])
    dst = np.concatenate([b[a_listens], a[b_listens]])
    n = mesh.points
    adjacency = sp.coo_matrix((np.ones(len(src)), (src, dst)), shape=(n, n)).tocsr()
    adjacency = adjacency + sp.identity(n, format="csr")
    degree = np.asarray(adjacency.sum(axis=1)).ravel()
    averaging = sp.diags(1.0 / degree) @ adjacency
    spacing = _local_spacing(mesh.vertices, src, dst)
    reach = np.array([regions.regions[n].smoothing for n in names])[labels]
    # one averaging step is the least blur a mesh can show: a vertex takes it while its edges
    # are within FIRST_STEP_REACH times its smoothing distance, or regions meet in a cliff
    # one edge wide (head-5000's 5.3-mm edges across the brows, at 4E a 2.5-mm ledge)
    first = spacing <= FIRST_STEP_REACH * reach
    steps = int(np.clip(round(np.max(reach / spacing, initial=0.0) ** 2), int(first.any()), 60))
    identity = sp.identity(n, format="csr")
    widths = [m.shape[1] for m in matrices]
    weights = sp.hstack(matrices, format="csr")     # one pass of the same blur for them all
    for step in range(1, steps + 1):
        # a vertex keeps blending while the blur radius (~ its edges' length * sqrt(step)) is
        # within its region's smoothing distance
        listening = ((spacing * np.sqrt(step) <= reach) | (first & (step == 1))).astype(float)
        mix = sp.diags(listening) @ averaging + sp.diags(1.0 - listening) @ identity
        weights = (mix @ weights).tocsr()
        weights.data[weights.data < 1e-4] = 0.0
        weights.eliminate_zeros()
    ends = np.cumsum(widths)
    return tuple(_normalised(weights[:, end - width:end]) for width, end in zip(widths, ends))


def _parted(regions: RegionDB) -> np.ndarray:
    """(R, R): the pairs of regions whose skin parts (`//` connections, both ways)."""
    index = {n: i for i, n in enumerate(regions.names)}
    parted = np.zeros((len(index), len(index)), dtype=bool)
    for conn in regions.connections:
        if conn.kind == "part":
            parted[index[conn.source], index[conn.target]] = True
            parted[index[conn.target], index[conn.source]] = True
    return parted


def _local_spacing(vertices: np.ndarray, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Per vertex, the mean length of the edges it listens along (infinite where none): the
    step of its blur. One figure for the whole mesh (the median edge) said that head-5000,
    5.3 mm, was too coarse to blur at all within the 5-mm smoothing distance, though its face
    is finer around the mouth and eyes, where its region borders showed as cracks."""
    lengths = np.linalg.norm(vertices[src] - vertices[dst], axis=1)
    real = lengths > 1e-9          # a mesh's twin vertices (a slit, a seam) join by no length
    count = np.bincount(src[real], minlength=len(vertices))
    total = np.bincount(src[real], weights=lengths[real], minlength=len(vertices))
    return np.where(count > 0, total / np.maximum(count, 1), np.inf)


def _normalised(weights) -> sp.csr_matrix:
    totals = np.asarray(weights.sum(axis=1)).ravel()
    return (sp.diags(1.0 / np.where(totals > 0, totals, 1.0)) @ weights).tocsr()
