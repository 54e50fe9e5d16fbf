# structface region database: the face as a hierarchy of regions (Platt et al. 1991, sections 4-5).
#
# Three parts:
#   types        region *types*, each described once, inheriting every property it does not set
#                from its `parent` (the paper's "created hierarchy", its Figure 6a).
#   hierarchy    the *instanced* hierarchy (Figure 6b): nodes with `children` are groups, the rest are
#                minimal regions. A node marked `bilateral: true` is instanced twice, as `left-NAME` and
#                `right-NAME` (with all its children); the side fixes which way is "out" (lat) and "in"
#                (med). A minimal region's type is its node name unless `type:` says otherwise.
#                `site` places the region's home on the face: the mean of the named landmarks
#                (landmarks.yaml) plus `offset` (mm, written for the left side).
#   connections  which regions propagate motion to which (the connective information), one per line.
#
# Units are millimetres and degrees. Directions: up, down, med (toward the midline), lat (away from
# it), fwd (out of the face), back (into it); `left`/`right` are the subject's, for midline regions.
#
# Region properties (all inherited):
#   max_motion        the farthest the tissue can be pushed in each direction (mm); concurrent moves
#                     are summed and clipped to this box (paper 7.3).
#   flexibility       fraction of motion propagated from a neighbour that this region takes (1 supple,
#                     0 unmoved by neighbours); lower it to "tighten" flesh (paper section 5).
#   movement_class    high | regular | low: the smoothing class of the animation layer (paper 7.5).
#   dynamics          contract_ms / relax_ms: first-order time constants of the tissue's muscles,
#                     used by the animation and speech layers (paper 8.2.2).
#   smoothing         how far (mm) skin stretching blends a vertex with its neighbours on a mesh
#                     (small for the lids and lips, whose edges must follow them closely).
#   wrinkle_capacity, line_capacity
#                     how deep surface wrinkles / lines can become (0 = the region cannot wrinkle).
#   primitives        what each of the paper's shape primitives means here as a move direction
#                     (BULGE, BAG, POUCH, ELONGATE, DE-ELONGATE, PROTRUDE, FLATTEN, TIGHTEN, STRETCH,
#                     NARROW, WIDEN, PUFF, FURROW). A primitive missing here is not accessible to the
#                     region and is rejected at initialisation (paper 7.1). `none` removes one.
#   furrow            makes the region a furrow: a barrier pseudo-region that never passes motion on;
#                     motion arriving at it deepens it (max_depth) or flattens it (max_flatten), mm.
#                     On a mesh it is the strip of skin within width/2 mm of its `path` (landmark
#                     names joined by +, in order), which skin stretching never blends across.
#   crease            how its wrinkles and lines lie (the renderer's creases): `spacing` mm apart,
#                     parallel to a landmark polyline (`along: a+b+c`), fanning out from a landmark
#                     (`around: name`; `radius` mm out, they are `spacing` apart), down the head
#                     from a landmark's vertical (`meridians: name`), in rings about landmarks'
#                     mean (`rings: a+b`, `aspect` times taller than wide), or straight at `angle`
#                     degrees from horizontal (mirrored
#                     on the right); the first `offset` spacings from the polyline, at most
#                     `count` of them; `plane: side` lays them out on the head's side (an ear's);
#                     `texture` is a strength they always have (`hair: true`: only where the
#                     colour is hair's). The spacings are [design] values,
#                     judged on renders:
#                     forehead lines about 9 mm apart, one glabellar line each side, crow's feet
#                     3.5 mm apart fanning from the outer corner.
#   pores             how deep the renderer draws the skin's pores, 0-1 (default 0.5): deepest on
#                     the nose and cheeks, shallow on the lids and lips, none under the hair
#                     [design, judged on renders]
#   rigid             a rigid figure (skull, jaw, eyeballs): it rotates about `pivot` (a landmark
#                     site) within max_rotation (degrees per direction), translates within
#                     max_motion, and carries the regions connected to it with `carry`.
format: structface-regions/1
units: mm

propagation:
  max_hops: 3          # how far (in connections) a primary motion can spread

presence:              # when a change counts as present (AU description predicates)
  move_fraction: 0.05  # a move of at least 5% of the region's maximal motion in that direction
  scalar: 0.05         # a wrinkle, line or furrow of at least 5% of its capacity

types:
  region:
    description: any patch of facial tissue; the root of the created hierarchy
    max_motion: {up: 2, down: 2, med: 2, lat: 2, fwd: 2, back: 2}
    flexibility: 1.0
    movement_class: regular
    dynamics: {contract_ms: 80, relax_ms: 150}
    smoothing: 5.0
    wrinkle_capacity: 0.0
    line_capacity: 0.0
    primitives:
      bulge: fwd
      bag: down+fwd
      pouch: fwd
      elongate: down
      de-elongate: up
      protrude: fwd
      flatten: back
      tighten: med
      stretch: lat
      narrow: med
      widen: lat
      puff: fwd+lat

  # --- upper face -------------------------------------------------------------------------------
  forehead:
    parent: region
    pores: 0.6
    max_motion: {up: 5, down: 3, med: 2, lat: 2, fwd: 2, back: 1}
    wrinkle_capacity: 1.0
    line_capacity: 1.0
    crease: {spacing: 9, offset: 1.4, count: 5, along: right-brow-tail+right-brow-peak+right-brow-head+left-brow-head+left-brow-peak+left-brow-tail}
    dynamics: {contract_ms: 90, relax_ms: 170}
  forehead-central: {parent: forehead, max_motion: {lat: 1}}
  forehead-medial: {parent: forehead}
  forehead-lateral: {parent: forehead, max_motion: {up: 4}}
  scalp:
    parent: region
    pores: 0.0
    movement_class: low
    max_motion: {up: 2, down: 1, lat: 1, fwd: 0.5, back: 0.5}
    # the hair's strands, falling from the crown [design]
    crease: {spacing: 1.8, meridians: vertex, radius: 75, texture: 0.45, hair: true}
  temple: {parent: region, movement_class: low, max_motion: {up: 2, down: 2, med: 2, lat: 1, fwd: 1, back: 1}, line_capacity: 0.5}
  ear:
    parent: region
    pores: 0.3
    movement_class: low
    flexibility: 0.3
    max_motion: {up: 1, down: 1, med: 1, lat: 1, fwd: 1, back: 1}
    # its helix, antihelix and concha are the head's shape (headshape.EAR_FOLDS)

  brow:
    parent: region
    pores: 0.3
    description: the eyebrow and the tissue under it
    movement_class: high
    max_motion: {up: 12, down: 6, med: 3, lat: 2, fwd: 2, back: 2}
    dynamics: {contract_ms: 80, relax_ms: 150}
  brow-medial: {parent: brow, max_motion: {up: 11, down: 9, med: 5}}
  brow-central: {parent: brow}
  brow-lateral: {parent: brow, max_motion: {up: 10, down: 5, fwd: 1.5, back: 1.5}}
  above-brow:
    parent: region
    description: skin between the brow and the forehead
    max_motion: {up: 8.5, down: 4, med: 3, lat: 2, fwd: 2.5, back: 1}
    wrinkle_capacity: 0.6
  above-brow-medial: {parent: above-brow}
  above-brow-central: {parent: above-brow}
  above-brow-lateral: {parent: above-brow}
  between-brow:
    parent: region
    description: the glabella
    max_motion: {up: 5, down: 5, lat: 1.5, fwd: 2, back: 2}
    wrinkle_capacity: 1.0
    crease: {spacing: 7, count: 1, along: forehead-mid+glabella+nasion+nose-bridge-upper}
    primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}
  nose-root:
    parent: region
    max_motion: {up: 2, down: 3, lat: 1, fwd: 1, back: 1}
    wrinkle_capacity: 1.0
    crease: {spacing: 3.5, angle: 0}
    primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}

  eye-part:
    parent: region
    pores: 0.15
    movement_class: high
    max_motion: {up: 3, down: 3, med: 2, lat: 2, fwd: 1.5, back: 1}
  eye-cover-fold:
    parent: eye-part
    description: skin between the brow and the upper-lid crease
    movement_class: regular
    max_motion: {up: 5, down: 5, fwd: 2, back: 2}
  eye-cover-fold-medial: {parent: eye-cover-fold}
  eye-cover-fold-lateral: {parent: eye-cover-fold}
  lid:
    parent: eye-part
    dynamics: {contract_ms: 30, relax_ms: 55}
    smoothing: 2.0
  upper-lid:
    parent: lid
    max_motion: {up: 3, down: 13, med: 1, lat: 1, fwd: 1, back: 1}
    primitives: {narrow: down, widen: up, tighten: down}
  lower-lid:
    parent: lid
    max_motion: {up: 4.5, down: 2, med: 2, lat: 1, fwd: 1.5, back: 1}
    wrinkle_capacity: 0.6
    crease: {spacing: 2.6, offset: 1.5, count: 1, along: lower-lid-inner+lower-lid-mid+lower-lid-outer}
    primitives: {narrow: up, widen: down, tighten: up, bulge: fwd+up}
  eye-inner-canthus: {parent: eye-part, max_motion: {up: 1.5, down: 1.5, med: 1.5, lat: 1.5}}
  eye-outer-canthus:
    parent: eye-part
    description: the outer eye corner, where crow's-feet form
    max_motion: {up: 2, down: 2, med: 2.5, lat: 1.5}
    crease: {spacing: 3.5, around: eye-outer-corner}
    line_capacity: 1.0
    wrinkle_capacity: 1.0

  # --- mid face ---------------------------------------------------------------------------------
  cheek:
    parent: region
    pores: 0.8
    max_motion: {up: 5, down: 2, med: 2, lat: 3, fwd: 4, back: 3}
    dynamics: {contract_ms: 80, relax_ms: 140}
  infraorbital:
    parent: cheek
    description: the infraorbital triangle, below the lower lid and above the nasolabial furrow
    max_motion: {up: 5, fwd: 3, back: 1}
    wrinkle_capacity: 0.5
  malar: {parent: cheek, max_motion: {up: 6, lat: 3}}
  lateral-cheek:
    parent: cheek
    movement_class: low
    max_motion: {up: 4, med: 2, lat: 6, fwd: 6, back: 5}
  nose:
    parent: region
    pores: 1.0
    max_motion: {up: 2, down: 2, med: 1, lat: 1, fwd: 1, back: 1}
    wrinkle_capacity: 1.0
  nose-bridge: {parent: nose, crease: {spacing: 3.5, angle: 0}, primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}}
  nose-bridge-side: {parent: nose, max_motion: {up: 3}, crease: {spacing: 3, angle: 20}}
  nose-tip: {parent: nose, wrinkle_capacity: 0.0, primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}}
  nose-wing:
    parent: nose
    description: the nostril wing (ala)
    max_motion: {up: 6, down: 1, med: 3, lat: 4}
    wrinkle_capacity: 0.3
    primitives: {narrow: med, widen: lat}

  furrow:
    parent: region
    description: a furrow, modelled as a barrier pseudo-region (paper 7.4)
    max_motion: {up: 0, down: 0, med: 0, lat: 0, fwd: 0, back: 0}
    furrow: {max_depth: 3.0, max_flatten: 1.0, width: 3.0}
  nasolabial-furrow:
    parent: furrow
    description: the nasolabial furrow; its furrowing properties are inherited by its parts
    furrow: {max_depth: 4.0, max_flatten: 1.5}
  nasolabial-furrow-upper: {parent: nasolabial-furrow}
  nasolabial-furrow-middle: {parent: nasolabial-furrow}
  nasolabial-furrow-lower: {parent: nasolabial-furrow}
  glabellar-furrow: {parent: furrow, furrow: {max_depth: 2.5, max_flatten: 0.5}}
  upper-lid-crease: {parent: furrow, furrow: {max_depth: 3.0, max_flatten: 1.0}}
  lower-lid-furrow: {parent: furrow, furrow: {max_depth: 2.0, max_flatten: 0.5}}
  mentolabial-furrow: {parent: furrow, furrow: {max_depth: 3.0, max_flatten: 2.0}}

  # --- lower face -------------------------------------------------------------------------------
  lip:
    parent: region
    movement_class: high
    max_motion: {up: 7, down: 4, med: 4, lat: 5, fwd: 6, back: 5}
    dynamics: {contract_ms: 30, relax_ms: 60}
    wrinkle_capacity: 0.8
  lip-skin: {parent: lip, max_motion: {fwd: 4, back: 3}, crease: {spacing: 2.8, around: stomion}}
  upper-lip-central: {parent: lip-skin, max_motion: {up: 6, down: 3, lat: 1}, primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}}
  upper-lip-medial: {parent: lip-skin, max_motion: {up: 7, med: 3, lat: 3}}
  upper-lip-lateral: {parent: lip-skin, max_motion: {up: 7, med: 4, lat: 5}}
  lip-red:
    parent: lip
    pores: 0.1
    description: the red part of a lip
    max_motion: {up: 8, down: 6, med: 5, lat: 6, fwd: 8, back: 6}
    smoothing: 3.0
    primitives: {narrow: back, tighten: back+med, flatten: back}
  upper-lip-red-central: {parent: lip-red, max_motion: {lat: 1}, primitives: {narrow: back, widen: fwd, tighten: back, stretch: none, puff: none}}
  upper-lip-red-medial: {parent: lip-red}
  upper-lip-red-lateral: {parent: lip-red}
  lower-lip-red-central: {parent: lip-red, max_motion: {down: 12, lat: 1}, primitives: {narrow: back, widen: fwd, tighten: back, stretch: none, puff: none}}
  lower-lip-red-medial: {parent: lip-red, max_motion: {down: 12}}
  lower-lip-red-lateral: {parent: lip-red, max_motion: {down: 10}}
  lower-lip-skin-central: {parent: lip-skin, max_motion: {up: 5, down: 10, lat: 1}, primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}}
  lower-lip-skin-lateral: {parent: lip-skin, max_motion: {up: 5, down: 9}}
  lip-corner:
    parent: lip
    description: "the lip corner (cheilion), a junction of lips and cheek"
    max_motion: {up: 10, down: 9, med: 11, lat: 12, fwd: 5, back: 6}
    dynamics: {contract_ms: 60, relax_ms: 100}
    wrinkle_capacity: 0.5
  perioral:
    parent: region
    max_motion: {up: 6, down: 5, med: 4, lat: 5, fwd: 5, back: 4}
    dynamics: {contract_ms: 60, relax_ms: 100}
    wrinkle_capacity: 0.7
  buccal: {parent: perioral, description: skin lateral to the lip corner (the dimple zone),
           crease: {spacing: 6, count: 1, offset: 0.6, along: mouth-corner+buccal}}
  below-corner: {parent: perioral, max_motion: {up: 4, down: 8, med: 3, lat: 3, fwd: 2, back: 2},
                 crease: {spacing: 4, angle: 60}}
  chin-boss:
    parent: region
    pores: 0.8
    max_motion: {up: 6, down: 3, lat: 2, fwd: 3, back: 2}
    wrinkle_capacity: 1.0
    crease: {spacing: 3.5, angle: 0}
    primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}
  masseter: {parent: region, movement_class: low, max_motion: {up: 2, down: 2, med: 1, lat: 3, fwd: 1, back: 1}}
  tongue:
    parent: region
    description: the tongue (AU19, 36, 37)
    max_motion: {up: 8, down: 8, lat: 15, fwd: 30, back: 5}
    dynamics: {contract_ms: 60, relax_ms: 90}
    primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}
  neck:
    parent: region
    pores: 0.3
    movement_class: low
    smoothing: 15.0      # the jaw pulls the neck's front (26, 27): a 5 mm blend creased its borders
    max_motion: {up: 3, down: 3, med: 2, lat: 2, fwd: 2, back: 2}
    line_capacity: 1.0
    wrinkle_capacity: 0.5
  neck-side: {parent: neck, crease: {spacing: 6, angle: 90}}
  neck-front: {parent: neck, primitives: {narrow: none, widen: none, tighten: none, stretch: none, puff: none}}

  # --- rigid figures ----------------------------------------------------------------------------
  bone:
    parent: region
    description: a rigid figure; it rotates and translates as a whole
    movement_class: low
    flexibility: 0.0
    primitives: {bulge: none, bag: none, pouch: none, elongate: none, de-elongate: none,
                 protrude: none, flatten: none, tighten: none, stretch: none, narrow: none,
                 widen: none, puff: none}
  skull:
    parent: bone
    description: the head as a whole (AU51-58)
    max_motion: {up: 10, down: 10, lat: 20, fwd: 40, back: 40}
    dynamics: {contract_ms: 150, relax_ms: 250}
    rigid:
      pivot: head-pivot
      max_rotation: {up: 45, down: 40, left: 60, right: 60, tilt-left: 30, tilt-right: 30}
  jaw:
    parent: bone
    description: the mandible; rotates about the temporomandibular joint (paper 7.3)
    max_motion: {up: 0, down: 3, lat: 10, fwd: 8, back: 2}
    dynamics: {contract_ms: 40, relax_ms: 60}
    rigid:
      pivot: jaw-joint
      max_rotation: {down: 27, up: 0, left: 0, right: 0, tilt-left: 0, tilt-right: 0}
      glide_per_degree: {down: [0.0, 0.0, 0.6]}   # the condyle glides forward (about 16 mm at full opening)
  eyeball:
    parent: bone
    description: the eyeball, a separate figure that rotates (AU61-66)
    movement_class: high
    max_motion: {up: 0, down: 0, med: 0, lat: 0, fwd: 0, back: 0}
    dynamics: {contract_ms: 20, relax_ms: 30}
    rigid:
      pivot: eyeball-centre
      max_rotation: {up: 28, down: 28, med: 40, lat: 40, tilt-left: 0, tilt-right: 0}

hierarchy:
  head:
    children:
      skull: {site: head-pivot}
      scalp: {site: vertex + opisthocranion + scalp-front + left-scalp-front-side
                      + right-scalp-front-side}
      ear: {bilateral: true, site: tragion + ear-top + ear-lobe}
      face:
        children:
          upper-face:
            children:
              forehead:
                children:
                  forehead-central: {site: forehead-mid}
                  forehead-medial: {bilateral: true, site: forehead-inner}
                  forehead-lateral: {bilateral: true, site: forehead-outer}
              temple: {bilateral: true, site: temple}
              above-brow:
                bilateral: true
                children:
                  above-brow-medial: {site: above-brow-inner}
                  above-brow-central: {site: above-brow-mid}
                  above-brow-lateral: {site: above-brow-outer}
              brow:
                bilateral: true
                children:
                  brow-medial: {site: brow-head + brow-inner-mid}
                  brow-central: {site: brow-peak}
                  brow-lateral: {site: brow-outer-mid + brow-tail}
              glabella:
                children:
                  between-brow: {site: glabella}
                  nose-root: {site: nasion}
                  glabellar-furrow: {bilateral: true, site: glabella-line-top + glabella-line-bottom,
                                     path: glabella-line-top + glabella-line-bottom}
              eye:
                bilateral: true
                children:
                  eye-cover-fold:
                    children:
                      eye-cover-fold-medial: {site: eye-cover-fold-inner}
                      eye-cover-fold-lateral: {site: eye-cover-fold-outer}
                  upper-lid-crease: {site: upper-lid-crease-mid,
                                     path: upper-lid-crease-inner + upper-lid-crease-mid + upper-lid-crease-outer}
                  upper-lid: {site: upper-lid-inner + upper-lid-mid + upper-lid-outer}
                  lower-lid: {site: lower-lid-inner + lower-lid-mid + lower-lid-outer}
                  lower-lid-furrow: {site: lower-lid-furrow-mid,
                                     path: lower-lid-furrow-inner + lower-lid-furrow-mid + lower-lid-furrow-outer}
                  eye-inner-canthus: {site: eye-inner-corner}
                  eye-outer-canthus: {site: eye-outer-corner, offset: [3, 0, -2]}
                  eyeball: {site: eyeball-centre}
          mid-face:
            children:
              cheek:
                bilateral: true
                children:
                  infraorbital: {site: infraorbital}
                  malar: {site: cheekbone}
                  lateral-cheek: {site: zygion + buccal, offset: [8, -12, 0]}
              nose:
                children:
                  nose-bridge: {site: nose-bridge-upper + nose-bridge-lower}
                  nose-bridge-side: {bilateral: true, site: nose-side}
                  nose-tip: {site: nose-tip + subnasale}
                  nose-wing: {bilateral: true, site: alare + nostril-outer}
              nasolabial-furrow:
                bilateral: true
                children:
                  nasolabial-furrow-upper: {site: nasolabial-top, path: alare + nasolabial-top}
                  nasolabial-furrow-middle: {site: nasolabial-mid, path: nasolabial-top + nasolabial-mid}
                  nasolabial-furrow-lower: {site: nasolabial-end, path: nasolabial-mid + nasolabial-end}
          lower-face:
            children:
              upper-lip:
                children:
                  upper-lip-central: {site: philtrum}
                  upper-lip-medial: {bilateral: true, site: philtrum-side}
                  upper-lip-lateral: {bilateral: true, site: upper-lip-skin-outer}
                  # each lip's red is two bands: the outer, from the vermilion border over the
                  # lip's front (grown from the border and the front's middle), and the inner,
                  # the meeting line and the lining behind it: they part when a lip rolls in (28)
                  upper-lip-red:
                    children:
                      upper-lip-red-central:
                        children:
                          upper-lip-red-central-outer: {type: upper-lip-red-central, site: upper-lip-top + upper-lip-front-mid}
                          upper-lip-red-central-inner: {type: upper-lip-red-central, site: inner-upper-lip-mid}
                      upper-lip-red-medial:
                        bilateral: true
                        children:
                          upper-lip-red-medial-outer: {type: upper-lip-red-medial, site: upper-lip-peak + upper-lip-front}
                          upper-lip-red-medial-inner: {type: upper-lip-red-medial, site: inner-upper-lip}
                      upper-lip-red-lateral:
                        bilateral: true
                        children:
                          upper-lip-red-lateral-outer: {type: upper-lip-red-lateral, site: upper-lip-lateral + upper-lip-front-lateral}
                          upper-lip-red-lateral-inner: {type: upper-lip-red-lateral, site: inner-upper-lip-lateral}
              lip-corner: {bilateral: true, site: mouth-corner + inner-mouth-corner}
              lower-lip:
                children:
                  lower-lip-red:
                    children:
                      lower-lip-red-central:
                        children:
                          lower-lip-red-central-outer: {type: lower-lip-red-central, site: lower-lip-bottom + lower-lip-front-mid}
                          lower-lip-red-central-inner: {type: lower-lip-red-central, site: inner-lower-lip-mid}
                      lower-lip-red-medial:
                        bilateral: true
                        children:
                          lower-lip-red-medial-outer: {type: lower-lip-red-medial, site: lower-lip-medial + lower-lip-front}
                          lower-lip-red-medial-inner: {type: lower-lip-red-medial, site: inner-lower-lip}
                      lower-lip-red-lateral:
                        bilateral: true
                        children:
                          lower-lip-red-lateral-outer: {type: lower-lip-red-lateral, site: lower-lip-lateral + lower-lip-front-lateral}
                          lower-lip-red-lateral-inner: {type: lower-lip-red-lateral, site: inner-lower-lip-lateral}
                  lower-lip-skin-central: {site: lower-lip-skin}
                  lower-lip-skin-lateral: {bilateral: true, site: lower-lip-skin-outer}
              perioral:
                bilateral: true
                children:
                  buccal: {site: buccal}
                  below-corner: {site: below-corner}
              chin:
                children:
                  mentolabial-furrow: {site: sublabiale,
                                       path: right-mentolabial-side + sublabiale + left-mentolabial-side}
                  chin-boss: {site: pogonion + menton}
              jaw: {site: left-gonion + right-gonion + menton}
              masseter: {bilateral: true, site: masseter}
              tongue: {site: tongue-tip, offset: [0, 0, -20]}
      neck:
        children:
          neck-front: {site: neck-front}
          neck-side: {bilateral: true, site: neck-side}

# One connection per line:   A -- B  FACTOR  [options]   (both ways)   or   A -> B  FACTOR  (one way).
# Names without a side (brow-central) mean the same side on both ends, instanced for left and right;
# a midline name (between-brow) connects to both sides; a group's name (lower-lip-red-central, both
# of its bands) connects each of its regions. FACTOR is the fraction of the actual (clipped)
# motion passed on: one number, or per direction (up:0.4,down:0.3). med/lat are the side's.
# A connection into a furrow passes nothing on: `deepen=up:0.6,lat:-0.3` says how many mm of depth each
# mm of motion toward each direction adds (negative flattens). From a rigid figure, `carry` connections
# make the region ride along with the bone (FACTOR of the bone's motion at the region's home).
# `A ~~ B` passes no motion: it only lets the skin of A stretch across to B on a mesh (the lids
# slide over the eyeball under the fold above them). `A // B` passes no motion either, and the
# skin parts there: it never blends across, even where a mesh joins A and B (skin stretching
# otherwise blends across every border where two regions' skin meets, connected or not; the
# default heads part the lips and lids themselves, but a scan with closed eyes or mouth does not).
connections: |
  # forehead and scalp
  forehead-central   -- forehead-medial       0.4
  forehead-medial    -- forehead-lateral      0.4
  forehead-central   -- between-brow          0.3
  forehead-central   -- scalp                 0.2
  forehead-lateral   -- scalp                 0.1
  forehead-lateral   -- temple                0.3
  temple             -- ear                   0.1
  # above the brows
  forehead-medial    -- above-brow-medial     0.4
  forehead-medial    -- above-brow-central    0.3
  forehead-lateral   -- above-brow-lateral    0.4
  above-brow-medial  -- above-brow-central    0.4
  above-brow-central -- above-brow-lateral    0.4
  # the brows: "moving the Brow UP 0.1 inches will also move the Above-Brow UP 0.04 inches" (paper 5)
  above-brow-medial  -- brow-medial           0.4
  above-brow-central -- brow-central          0.4
  above-brow-lateral -- brow-lateral          0.4
  brow-medial        -- brow-central          0.5
  brow-central       -- brow-lateral          0.5
  brow-lateral       -- temple                0.3
  # between the brows: the glabellar furrows part the medial brows from the glabella
  brow-medial        -- glabellar-furrow      deepen=med:0.6,down:0.2
  between-brow       -- glabellar-furrow      deepen=lat:0.5,down:0.3
  between-brow       -- nose-root             0.4
  nose-root          -- nose-bridge           0.3
  # eyes
  brow-medial        -- eye-cover-fold-medial  0.4
  brow-central       -- eye-cover-fold-medial  0.3
  brow-central       -- eye-cover-fold-lateral 0.3
  brow-lateral       -- eye-cover-fold-lateral 0.4
  brow-lateral       -- eye-outer-canthus      0.2
  eye-cover-fold-medial -- eye-cover-fold-lateral 0.4
  eye-cover-fold-medial  -- upper-lid-crease   deepen=down:0.5,up:-0.2
  eye-cover-fold-lateral -- upper-lid-crease   deepen=down:0.5,up:-0.2
  upper-lid          -- upper-lid-crease       deepen=up:0.6,down:-0.3
  upper-lid          -- eye-inner-canthus      0.3
  upper-lid          -- eye-outer-canthus      0.3
  lower-lid          -- eye-inner-canthus      0.3
  lower-lid          -- eye-outer-canthus      0.3
  lower-lid          -- lower-lid-furrow       deepen=down:0.3
  infraorbital       -- lower-lid-furrow       deepen=up:0.6
  eye-outer-canthus  -- malar                  0.3
  eye-outer-canthus  -- temple                 0.3
  nose-bridge-side   -- eye-inner-canthus      0.2
  upper-lid          ~~ eye-cover-fold-medial
  upper-lid          ~~ eye-cover-fold-lateral
  lower-lid          ~~ infraorbital
  upper-lid          // lower-lid
  eyeball            -> upper-lid              carry up:0.7,down:1.0,med:0.2,lat:0.2,fwd:0.3,back:0.3
  eyeball            -> lower-lid              carry up:0.2,down:0.3,med:0.2,lat:0.2,fwd:0.1,back:0.1
  # cheeks
  infraorbital       -- malar                  0.4
  malar              -- lateral-cheek          0.4
  infraorbital       -- nose-bridge-side       0.2
  infraorbital       -- nose-wing              0.3
  malar              -- buccal                 0.3
  lateral-cheek      -- buccal                 0.4
  lateral-cheek      -- masseter               0.3
  lateral-cheek      -- temple                 0.2
  # nose
  nose-bridge        -- nose-bridge-side       0.4
  nose-bridge        -- nose-tip               0.3
  nose-bridge-side   -- nose-wing              0.4
  nose-tip           -- nose-wing              0.3
  nose-tip           -- upper-lip-central      0.2
  nose-wing          -- upper-lip-lateral      0.3
  # the nasolabial furrow parts the cheek from the upper lip
  infraorbital       -- nasolabial-furrow-upper  deepen=up:0.5,med:0.3,down:-0.2
  infraorbital       -- nasolabial-furrow-middle deepen=up:0.5,med:0.3
  malar              -- nasolabial-furrow-middle deepen=up:0.4,med:0.3
  malar              -- nasolabial-furrow-lower  deepen=up:0.4,med:0.2
  buccal             -- nasolabial-furrow-lower  deepen=up:0.3,med:0.3
  nose-wing          -- nasolabial-furrow-upper  deepen=up:0.5
  upper-lip-lateral  -- nasolabial-furrow-upper  deepen=up:0.6,lat:-0.4
  upper-lip-lateral  -- nasolabial-furrow-middle deepen=up:0.5,lat:-0.4
  lip-corner         -- nasolabial-furrow-lower  deepen=up:0.7,lat:-0.15
  # upper lip
  upper-lip-central  -- upper-lip-medial       0.5
  upper-lip-medial   -- upper-lip-lateral      0.5
  upper-lip-central  -- upper-lip-red-central  0.5
  upper-lip-medial   -- upper-lip-red-medial   0.5
  upper-lip-lateral  -- upper-lip-red-lateral  0.5
  upper-lip-red-central -- upper-lip-red-medial 0.5
  upper-lip-red-medial  -- upper-lip-red-lateral 0.5
  upper-lip-red-lateral -- lip-corner          0.5
  upper-lip-lateral  -- lip-corner             0.4
  # lower lip
  lip-corner         -- lower-lip-red-lateral  0.5
  lower-lip-red-lateral -- lower-lip-red-medial 0.5
  lower-lip-red-medial  -- lower-lip-red-central 0.5
  lower-lip-red-central -- lower-lip-skin-central 0.5
  # the lips part where they meet
  upper-lip-red-central // lower-lip-red-central
  upper-lip-red-central // lower-lip-red-medial
  upper-lip-red-medial  // lower-lip-red-central
  upper-lip-red-medial  // lower-lip-red-medial
  upper-lip-red-medial  // lower-lip-red-lateral
  upper-lip-red-lateral // lower-lip-red-medial
  upper-lip-red-lateral // lower-lip-red-lateral
  # a lip's two bands (a group's name above stands for both of its bands)
  upper-lip-red-central-outer -- upper-lip-red-central-inner 0.5
  upper-lip-red-medial-outer  -- upper-lip-red-medial-inner  0.5
  upper-lip-red-lateral-outer -- upper-lip-red-lateral-inner 0.5
  lower-lip-red-central-outer -- lower-lip-red-central-inner 0.5
  lower-lip-red-medial-outer  -- lower-lip-red-medial-inner  0.5
  lower-lip-red-lateral-outer -- lower-lip-red-lateral-inner 0.5
  lower-lip-red-lateral -- lower-lip-skin-lateral 0.5
  lower-lip-red-medial  -- lower-lip-skin-lateral 0.4
  lower-lip-skin-central -- lower-lip-skin-lateral 0.5
  # the mentolabial furrow parts the lower lip from the chin
  lower-lip-skin-central -- mentolabial-furrow deepen=fwd:0.3,down:-0.3
  lower-lip-skin-lateral -- mentolabial-furrow deepen=fwd:0.2,down:-0.2
  chin-boss          -- mentolabial-furrow     deepen=up:0.6,down:-0.2
  # around the mouth
  lip-corner         -- buccal                 0.4
  lip-corner         -- below-corner           0.4
  buccal             -- below-corner           0.3
  below-corner       -- chin-boss              0.3
  below-corner       -- lower-lip-skin-lateral 0.4
  below-corner       -- masseter               0.2
  chin-boss          -- neck-front             0.2
  below-corner       -- neck-side              0.2
  masseter           -- neck-side              0.2
  neck-front         -- neck-side              0.4
  # the jaw carries the lower face (paper 7.3: the lips, chin and cheeks follow)
  jaw -> chin-boss              carry 1.0
  jaw -> lower-lip-skin-central carry 1.0
  jaw -> lower-lip-skin-lateral carry 0.95
  jaw -> lower-lip-red-central  carry 0.95
  jaw -> lower-lip-red-medial   carry 0.9
  jaw -> lower-lip-red-lateral-outer carry 0.8
  jaw -> lower-lip-red-lateral-inner carry 0.75   # its edge tapers to the corner's 0.45
  jaw -> below-corner           carry 0.85
  jaw -> lip-corner             carry 0.45
  jaw -> buccal                 carry 0.3
  jaw -> masseter               carry 0.4
  jaw -> lateral-cheek          carry 0.1
  jaw -> tongue                 carry 1.0
  jaw -> neck-front             carry 0.3
