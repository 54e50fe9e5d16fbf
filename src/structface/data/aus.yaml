# structface AU catalogue: every FACS code the model performs, how it may be sided, how intensity
# letters map to numbers, and which codes cannot occur together.
#
# Intensity. FACS scores A (trace), B (slight), C (marked), D (severe), E (maximum). structface works
# with a continuous intensity in [0, 1]; a letter stands for the number below, and a number is written
# back as the letter whose band holds it (bands are split halfway between neighbouring letters:
# A < 0.175 <= B < 0.375 <= C < 0.625 <= D < 0.875 <= E). An AU written without a letter is "present,
# not scored" and takes `unscored` (or the AU's own `unscored`). Source: FACS_REFERENCE.md 1.2, after
# Ekman, Friesen & Hager 2002 (letters are ordinal; the numbers are a design choice).
#
# Sides: `unilateral: true` allows L/R (the subject's left/right); `bilateral: false` requires a side;
# `lips: true` allows T/B (top or bottom lip only).
# `curve` maps intensity to the fraction of the macro applied (piecewise linear, through 0 -> 0),
# so that head and eye positions land on the degrees of FACS_REFERENCE.md 8.1-8.2 at A-E.
format: structface-aus/1

intensity:
  letters: {A: 0.10, B: 0.25, C: 0.50, D: 0.75, E: 1.00}
  unscored: 0.50

curves:
  head-yaw:   [[0.10, 0.0833], [0.25, 0.2000], [0.50, 0.4167], [0.75, 0.6667], [1.00, 1.0]]  # 5 12 25 40 60 deg
  head-up:    [[0.10, 0.0889], [0.25, 0.2222], [0.50, 0.4444], [0.75, 0.6667], [1.00, 1.0]]  # 4 10 20 30 45 deg
  head-down:  [[0.10, 0.1000], [0.25, 0.2500], [0.50, 0.5000], [0.75, 0.7500], [1.00, 1.0]]  # 4 10 20 30 40 deg
  head-tilt:  [[0.10, 0.1000], [0.25, 0.2667], [0.50, 0.5000], [0.75, 0.7333], [1.00, 1.0]]  # 3 8 15 22 30 deg
  head-shift: [[0.10, 0.1250], [0.25, 0.2500], [0.50, 0.5000], [0.75, 0.7500], [1.00, 1.0]]  # 0.5 1 2 3 4 cm
  gaze:       [[0.10, 0.1250], [0.25, 0.2500], [0.50, 0.5000], [0.75, 0.7500], [1.00, 1.0]]  # 5 10 20 30 40 deg

aus:
  1:  {name: Inner brow raiser, muscles: "frontalis, pars medialis", kind: AU, unilateral: true}
  2:  {name: Outer brow raiser, muscles: "frontalis, pars lateralis", kind: AU, unilateral: true}
  4:  {name: Brow lowerer, muscles: "corrugator supercilii, depressor supercilii, procerus", kind: AU, unilateral: true}
  5:  {name: Upper lid raiser, muscles: levator palpebrae superioris, kind: AU, unilateral: true}
  6:  {name: Cheek raiser, muscles: "orbicularis oculi, pars orbitalis", kind: AU, unilateral: true}
  7:  {name: Lid tightener, muscles: "orbicularis oculi, pars palpebralis", kind: AU, unilateral: true}
  8:  {name: Lips toward each other, muscles: orbicularis oris, kind: AU, unilateral: true}
  9:  {name: Nose wrinkler, muscles: levator labii superioris alaeque nasi, kind: AU, unilateral: true}
  10: {name: Upper lip raiser, muscles: "levator labii superioris, caput infraorbitalis", kind: AU, unilateral: true}
  11: {name: Nasolabial furrow deepener, muscles: zygomaticus minor, kind: AU, unilateral: true}
  12: {name: Lip corner puller, muscles: zygomaticus major, kind: AU, unilateral: true}
  13: {name: Sharp lip puller, muscles: levator anguli oris (caninus), kind: AU, unilateral: true}
  14: {name: Dimpler, muscles: buccinator, kind: AU, unilateral: true}
  15: {name: Lip corner depressor, muscles: depressor anguli oris (triangularis), kind: AU, unilateral: true}
  16: {name: Lower lip depressor, muscles: depressor labii inferioris, kind: AU, unilateral: true}
  17: {name: Chin raiser, muscles: mentalis, kind: AU, unilateral: true}
  18: {name: Lip pucker, muscles: "incisivii labii superioris, incisivii labii inferioris", kind: AU, unilateral: true}
  19: {name: Tongue show, muscles: genioglossus, kind: AD}
  20: {name: Lip stretcher, muscles: "risorius, platysma", kind: AU, unilateral: true}
  21: {name: Neck tightener, muscles: platysma, kind: AU, unilateral: true}
  22: {name: Lip funneler, muscles: orbicularis oris, kind: AU, lips: true}
  23: {name: Lip tightener, muscles: orbicularis oris, kind: AU, unilateral: true}
  24: {name: Lip pressor, muscles: orbicularis oris, kind: AU, unilateral: true}
  25: {name: Lips part, muscles: "depressor labii inferioris, or relaxed mentalis or orbicularis oris", kind: AU}
  26: {name: Jaw drop, muscles: "masseter, temporalis and internal pterygoid relaxed", kind: AU}
  27: {name: Mouth stretch, muscles: "pterygoids, digastric", kind: AU}
  28: {name: Lip suck, muscles: orbicularis oris, kind: AU, lips: true}
  29: {name: Jaw thrust, muscles: "pterygoids, masseter", kind: AD}
  30: {name: Jaw sideways, muscles: "pterygoids, masseter, temporalis", kind: AD, unilateral: true, bilateral: false}
  31: {name: Jaw clencher, muscles: masseter, kind: AU, unilateral: true}
  32: {name: Lip bite, muscles: (teeth on the lower lip), kind: AD}
  33: {name: Cheek blow, muscles: "buccinator, orbicularis oris", kind: AD, unilateral: true}
  34: {name: Cheek puff, muscles: "buccinator, orbicularis oris", kind: AD, unilateral: true}
  35: {name: Cheek suck, muscles: buccinator, kind: AD, unilateral: true}
  36: {name: Tongue bulge, muscles: tongue, kind: AD, unilateral: true}
  37: {name: Lip wipe, muscles: tongue, kind: AD}
  38: {name: Nostril dilator, muscles: "nasalis, pars alaris", kind: AU, unilateral: true}
  39: {name: Nostril compressor, muscles: "nasalis, pars transversa; depressor septi", kind: AU, unilateral: true}
  40: {name: Sniff, muscles: "nasalis (with inhalation)", kind: GB}
  41: {name: Lid droop (FACS 1978), muscles: levator palpebrae relaxed, kind: AU, unilateral: true}
  42: {name: Slit (FACS 1978), muscles: orbicularis oculi, kind: AU, unilateral: true}
  43: {name: Eyes closed, muscles: "levator relaxed; orbicularis oculi, pars palpebralis", kind: AU, unilateral: true, unscored: 1.0}
  44: {name: Squint (FACS 1978), muscles: "orbicularis oculi, pars palpebralis", kind: AU, unilateral: true}
  45: {name: Blink, muscles: "levator relaxed, orbicularis oculi", kind: AU, unscored: 1.0}
  46: {name: Wink, muscles: orbicularis oculi, kind: AU, unilateral: true, bilateral: false, unscored: 1.0}
  51: {name: Head turn left, kind: position, curve: head-yaw}
  52: {name: Head turn right, kind: position, curve: head-yaw}
  53: {name: Head up, kind: position, curve: head-up}
  54: {name: Head down, kind: position, curve: head-down}
  55: {name: Head tilt left, kind: position, curve: head-tilt}
  56: {name: Head tilt right, kind: position, curve: head-tilt}
  57: {name: Head forward, kind: position, curve: head-shift}
  58: {name: Head back, kind: position, curve: head-shift}
  61: {name: Eyes turn left, kind: position, curve: gaze}
  62: {name: Eyes turn right, kind: position, curve: gaze}
  63: {name: Eyes up, kind: position, curve: gaze}
  64: {name: Eyes down, kind: position, curve: gaze}
  65: {name: Walleye, kind: position, curve: gaze}
  66: {name: Cross-eye, kind: position, curve: gaze}

# Pairs that FACS forbids in one event (FACS 2002 as encoded in protofacs; FACS_REFERENCE.md 1.4).
# A term is [side]AU[letter]: a side limits the pair to that side or lip (S = both sides), a letter
# to that intensity or above.
exclusive: [
  5 7E, 5 43, 5 45, 5 46, 8 24, 8 34, 16 B28, 18 28, 19 24, 19 31, 19 36, 19 37, S22 S28,
  T22 T28, B22 B28, 24 25, 24 33, 24 37, 25 34, 26 27, 26 31, 27 31, 27 32, 28 31, 28 32,
  31 36, 31 37, 32 37, 33 34, 33 35, 34 35, 36 37, 38 39, 43 45, 43 46, 45 46, 51 52, 53 54,
  55 56, 57 58, 61 62, 61 65, 61 66, 62 65, 62 66, 63 64, 65 66,
]
