# People drawn from the scan head's identity modes: `--face person:SEED?skin=S&eyes=E&hair=H`
# (geometry/person.py). The seed draws the face's shape (ICT-FaceKit's identity modes, each
# weight N(0, 1) redrawn until within `within_sd`, as ICT's own sampler draws them unbounded),
# and, where the spec does not set them, its skin tone (each tone alike) and then its eye and
# hair colours by the shares below for that tone. Colours are linear RGB albedo 0-1.
format: structface-people/1
modes: 40                 # identity modes drawn (data/ict/identity.npz holds this many)
within_sd: 2.0
skin:
  # The Monk Skin Tone Scale (Ellis Monk, 2019; Google, skintone.google, CC BY 4.0): the ten
  # tones' published sRGB swatches, light to dark. Each is reproduced where the face is lit:
  # the albedo is the swatch's linear colour over `lit_gain`, the ratio of rendered to albedo
  # colour on the lit cheeks and forehead of a front render of head-5000 under the default
  # light (the central face's 75th to 90th percentile: 1.22-1.30; its median 1.05, the chin's
  # 0.98) [measured]. Tones 1-8 are the scale's, as published (its 1 is lighter than skin is
  # measured). Its 9 and 10 (#3a312a, #292420: CIELAB 21/2.7/6.0 and 15/1.5/3.5) are near
  # neutral, darker and far greyer than facial skin is measured: rendered, the darkest people
  # were charcoal grey, their features lost. Here 9 is the darkest cluster of facial skin
  # measured by spectroradiometer in "Proposed shade guide for human facial skin" (IADR 2009,
  # 120 subjects, nose tip and upper lip: L*a*b* 26.7/14.6/14.7, #5a3629) [measured]; 10 is
  # the scale's own 9's lightness at that cluster's hue and chroma per lightness
  # (21.1/11.5/11.6, #482c22) [design].
  scale: Monk
  lit_gain: 1.25
  tones: ["#f6ede4", "#f3e7db", "#f7ead0", "#eadaba", "#d7bd96",
          "#a07e56", "#825c43", "#604134", "#5a3629", "#482c22"]
eyes:
  # the iris's colour and its darker rim [design, judged on renders]
  brown: {iris: [0.16, 0.085, 0.04], rim: [0.05, 0.03, 0.02]}
  dark-brown: {iris: [0.075, 0.038, 0.018], rim: [0.025, 0.015, 0.01]}
  amber: {iris: [0.30, 0.16, 0.04], rim: [0.08, 0.045, 0.015]}
  hazel: {iris: [0.20, 0.14, 0.05], rim: [0.06, 0.045, 0.02]}
  green: {iris: [0.11, 0.17, 0.07], rim: [0.035, 0.055, 0.025]}
  blue: {iris: [0.11, 0.19, 0.33], rim: [0.03, 0.05, 0.09]}
  grey: {iris: [0.22, 0.25, 0.27], rim: [0.07, 0.08, 0.09]}
hair:
  # the scalp's colour, and the brows' by the default head's ratio of brow to hair [design]
  black: [0.02, 0.018, 0.016]
  dark-brown: [0.045, 0.027, 0.018]
  brown: [0.10, 0.055, 0.03]
  auburn: [0.20, 0.07, 0.03]
  red: [0.35, 0.10, 0.04]
  blonde: [0.45, 0.32, 0.16]
  grey: [0.35, 0.34, 0.33]
  white: [0.70, 0.70, 0.68]
# What the seed draws where the spec leaves eyes or hair out: for the tones up to `tones`,
# each colour's share [design: rough world frequencies, lighter eyes and hair with lighter skin]
draws:
  - tones: 4
    eyes: {brown: 0.35, hazel: 0.15, green: 0.1, blue: 0.3, grey: 0.1}
    hair: {black: 0.1, dark-brown: 0.35, brown: 0.3, blonde: 0.2, auburn: 0.05}
  - tones: 6
    eyes: {brown: 0.6, dark-brown: 0.25, hazel: 0.1, amber: 0.05}
    hair: {black: 0.4, dark-brown: 0.5, brown: 0.1}
  - tones: 10
    eyes: {dark-brown: 0.7, brown: 0.3}
    hair: {black: 0.8, dark-brown: 0.2}
