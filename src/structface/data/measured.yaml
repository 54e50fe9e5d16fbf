# What each AU does on the built-in heads, against movements measured on adults' faces.
#
# Each target poses an expression on a head and measures the mesh vertex at a landmark (the
# subject's left side where it has one) against the neutral face:
#   move      the landmark's travel along one direction (up, down, lat, med, fwd, back), mm
#   distance  its whole travel, mm
#   apart     the change in distance between `landmark` and `to`, mm (negative: closer)
#   angle     the direction of its travel in the front view, degrees above the horizontal
# A measured target has `mm` (or `deg`) and `within` (the study's standard deviation, or the
# spread it reports); `tests/model/test_measured.py` holds every head to it. A design target has
# only `at_least` (or `at_most`): the appearance FACS describes with no published size, here a
# size large enough to score at E on a 512-pixel image. `tools/check_magnitudes.py` prints the
# table for a head.
#
# Sources:
#   [J12]  Jorge Jr JJ, Pialarissi PR, Borges GC et al. Objective computorized evaluation of
#          normal patterns of facial muscles contraction. Braz J Otorhinolaryngol 2012;78(2),
#          SciELO S1808-86942012000200008 (12 adults, Vicon markers, rest to maximal contraction). Its Portuguese abstract names
#          the movements: "enrugar a testa" (raising the brows, wrinkling the forehead)
#          10.57 +- 2.51 mm, "franzir a testa" (the frown) 7.56 +- 3.29 mm, smiling at the
#          commissure 9.28 +- 2.83 mm; the English abstract swaps the two brow labels.
#   [F15]  Feng G, Zhuang Y, Gao Z. Measurement and analysis of associated mimic muscle
#          movements. J Otol 2015, doi:10.1016/j.joto.2015.06.001 (22 adults, 3-D motion
#          capture): in grinning the lower-lid marker moved 3.93 (left) and 4.15 (right) mm.
#   [O05]  Spontaneous smiles, Am J Orthod Dentofacial Orthop 2005;128:8-15: the mouth 27% wider,
#          the corners moving laterally and up at about 47 degrees.
#   [FACS] Ekman, Friesen & Hager 2002, appearance changes as summarised in FACS_REFERENCE.md.
format: structface-measured/1

targets:
  - {pose: 1E+2E, landmark: brow-peak, measure: move, direction: up, mm: 10.6, within: 2.5,
     source: "[J12] raising the brows, 10.57 +- 2.51 mm"}
  - {pose: 4E, landmark: brow-head, measure: distance, mm: 7.6, within: 3.3,
     source: "[J12] the frown, 7.56 +- 3.29 mm"}
  - {pose: 4E, landmark: brow-head, measure: apart, to: right-brow-head, at_most: -4.0,
     source: "[FACS] AU4 draws the brows' heads together"}
  - {pose: 12E, landmark: mouth-corner, measure: distance, mm: 9.3, within: 2.8,
     source: "[J12] smiling, the commissure 9.28 +- 2.83 mm"}
  - {pose: 12E, landmark: mouth-corner, measure: angle, deg: 47, within: 8,
     source: "[O05] the corners move up and out at about 47 degrees"}
  - {pose: 12E, landmark: mouth-corner, measure: apart, to: right-mouth-corner, mm: 13.5,
     within: 3.0, source: "[O05] the mouth 27% wider (of its 50 mm)"}
  - {pose: 6E+12E, landmark: lower-lid-mid, measure: move, direction: up, mm: 4.0, within: 1.0,
     source: "[F15] grinning, the lower lid 3.93-4.15 mm"}
  - {pose: 6E, landmark: cheekbone, measure: move, direction: up, at_least: 4.0,
     source: "[FACS] AU6 lifts the cheeks"}
  - {pose: 9E, landmark: alare, measure: move, direction: up, at_least: 4.0,
     source: "[FACS] AU9 pulls the nose's wings up"}
  - {pose: 9E, landmark: upper-lip-peak, measure: move, direction: up, at_least: 2.5,
     source: "[FACS] AU9 raises the upper lip's centre"}
  - {pose: 10E, landmark: upper-lip-peak, measure: move, direction: up, at_least: 5.0,
     source: "[FACS] AU10 raises the upper lip"}
  - {pose: 14E, landmark: mouth-corner, measure: move, direction: back, at_least: 3.5,
     source: "[FACS] AU14 tightens the corners into the cheeks"}
  - {pose: 15E, landmark: mouth-corner, measure: move, direction: down, at_least: 5.0,
     source: "[FACS] AU15 pulls the corners down"}
  - {pose: 16E, landmark: lower-lip-medial, measure: move, direction: down, at_least: 6.0,
     source: "[FACS] AU16 pulls the lower lip down"}
  - {pose: 17E, landmark: pogonion, measure: move, direction: up, at_least: 3.5,
     source: "[FACS] AU17 pushes the chin boss up"}
  - {pose: 18E, landmark: mouth-corner, measure: apart, to: right-mouth-corner, at_most: -14.0,
     source: "[FACS] AU18 pulls the corners toward the midline, the mouth small"}
  - {pose: 18E, landmark: upper-lip-peak, measure: move, direction: fwd, at_least: 5.0,
     source: "[FACS] AU18 pushes the lips forward"}
  - {pose: 20E, landmark: mouth-corner, measure: move, direction: lat, at_least: 6.0,
     source: "[FACS] AU20 stretches the lips sideways"}
  - {pose: 22E, landmark: upper-lip-peak, measure: move, direction: fwd, at_least: 6.0,
     source: "[FACS] AU22 funnels the lips forward"}
  - {pose: 22E, landmark: inner-upper-lip-mid, measure: apart, to: inner-lower-lip-mid,
     at_least: 5.0, source: "[FACS] AU22 everts the lips, so that they part"}
  - {pose: 22E, landmark: upper-lip-top, measure: apart, to: lower-lip-bottom, at_least: 6.0,
     source: "[FACS] AU22 turns the lips out: more of their red shows"}
  - {pose: 22E, landmark: mouth-corner, measure: apart, to: right-mouth-corner, at_most: -10.0,
     source: "[FACS] AU22 draws the corners in: the opening is small and round"}
  - {pose: 23E, landmark: upper-lip-top, measure: move, direction: back, at_least: 2.0,
     source: "[FACS] AU23 tightens the lips: their red narrows, rolling in"}
  - {pose: 28E, landmark: upper-lip-top, measure: move, direction: back, at_least: 2.0,
     source: "[FACS] AU28 sucks the lips in over the teeth"}
  - {pose: 28E, landmark: upper-lip-top, measure: apart, to: lower-lip-bottom, at_most: -7.0,
     source: "[FACS] AU28: the red disappears from the front (the red's borders close)"}
  - {pose: 38E, landmark: alare, measure: move, direction: lat, at_least: 2.0,
     source: "[FACS] AU38 widens the nostrils"}
  - {pose: 39E, landmark: alare, measure: move, direction: med, at_least: 1.5,
     source: "[FACS] AU39 narrows the nostrils"}
