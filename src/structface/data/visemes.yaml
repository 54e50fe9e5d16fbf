# structface visemes: lip shapes per phoneme cluster, as AU targets, for the speech layer.
#
# Clusters follow the speechreading groups of Jeffers & Barley (1971) as ranked by how much context
# deforms them (FACS_REFERENCE.md 6.2; Pelachaud 1991): rank 1 (f v) is the least deformable,
# rank 6 (tongue and throat sounds) takes its lips from the neighbouring vowel. AU recipes are
# FACS_REFERENCE.md 6.3 (design values), intensities 0-1 at normal speech rate.
# Each phone set has its own lists, looked up apart (a symbol means different things in different
# sets: ARPAbet S is s, X-SAMPA and espeak S is sh): `espeak` lists espeak-ng mnemonics (stress
# marks removed); `arpabet` the CMU/MFA english_us_arpa symbols (stress digits removed); `ipa` MFA's
# english_mfa phones and plain IPA (length marks and diacritics such as aspiration and
# palatalisation removed: tʰ and tʲ are t); `xsampa` X-SAMPA (length, "_" diacritics and "="
# removed). `silences` below holds what means silence in every set. A cluster says what it is:
# `vowel: true` (the accent rules and the look-ahead of deformable consonants find vowels by it),
# `silence: true` (the lips rest), `closure: true` (the lips close, never blended away).
format: structface-visemes/1

rate:                  # how speech rate scales the lip and jaw AUs (FACS_REFERENCE.md 6.3)
  slow:   {lips: 1.0, jaw: 1.0}
  normal: {lips: 0.9, jaw: 0.85}
  fast:   {lips: 0.7, jaw: 0.6}

visual_lead_s: 0.04    # the mouth moves a little ahead of the sound (ITU-R BT.1359 window)
closure_search_s: 0.16 # how far before a stop's burst to look for its closure silence
deformable_rank: 6     # clusters at this rank take rounding and spreading from the next vowel
unknown: velar         # the cluster of a phone no table knows (warned about): a neutral, slightly
                       # open consonant

# labels that mean silence in any phone set (aligners' pauses, spoken noise, empty intervals):
# the lips rest there; compared without regard to case
silences: ["", "sil", "sp", "spn", "<eps>", "<sil>", "<sp>", "\"\"", "#", "_", "pau", "h#"]

clusters:
  silence:
    rank: 0
    silence: true
    aus: {}
    espeak: ["_", "_:", "_!", "||", "|", "_^_"]
  labiodental:
    rank: 1
    aus: {B28: 0.45, 10: 0.15, 26: 0.1}
    espeak: [f, v]
    arpabet: [F, V]
    ipa: ["f", "v", "ɱ"]
    xsampa: ["f", "v", "F"]
  bilabial:
    rank: 2
    closure: true
    aus: {24: 0.45}
    espeak: [p, b, m]
    arpabet: [P, B, M, EM]
    ipa: ["p", "b", "m", "ɸ", "β"]
    xsampa: ["p", "b", "m"]
  dental:
    rank: 3
    aus: {25: 0.6, 26: 0.2, 19: 0.15}
    espeak: [T, D]
    arpabet: [TH, DH]
    ipa: ["θ", "ð"]
    xsampa: ["T", "D"]
  rounded-consonant:
    rank: 4
    aus: {18: 0.45, 22: 0.3, 25: 0.4, 26: 0.08}
    espeak: [w, r, "r-", "w#"]
    arpabet: [W, R]
    ipa: ["w", "ɹ", "r", "ʋ", "ɻ", "ʍ"]
    xsampa: ["w", "r\\", "r", "P", "v\\", "W"]
  postalveolar:
    rank: 5
    aus: {22: 0.45, 25: 0.5, 26: 0.1, 18: 0.1}
    espeak: [S, Z, tS, dZ]
    arpabet: [SH, ZH, CH, JH]
    ipa: ["ʃ", "ʒ", "tʃ", "dʒ", "ʧ", "ʤ", "ɕ", "ʑ", "ʂ", "ʐ", "tɕ", "dʑ", "tʂ", "dʐ"]
    xsampa: ["S", "Z", "tS", "dZ"]
  sibilant:
    rank: 6
    aus: {25: 0.5, 26: 0.08, 20: 0.15}
    espeak: [s, z]
    arpabet: [S, Z]
    ipa: ["s", "z", "ts", "dz", "ʦ", "ʣ"]
    xsampa: ["s", "z"]
  alveolar:
    rank: 6
    aus: {25: 0.5, 26: 0.25}
    espeak: [t, d, n, l, "t#", "d#", "t[", "l/", "n-"]
    arpabet: [T, D, N, L, EL, EN, DX, NX]
    ipa: ["t", "d", "n", "l", "ɫ", "ɾ", "ɲ", "ʎ", "ɭ", "ɳ", "ʈ", "ɖ", "ɽ", "ɬ", "ɮ"]
    xsampa: ["t", "d", "n", "l", "5", "4", "J", "L"]
  velar:
    rank: 6
    aus: {25: 0.5, 26: 0.3}
    espeak: [k, g, N, h, j, "x", "?", ";"]     # ";": espeak's palatal glide (Julia), as j
    arpabet: [K, G, NG, HH, Y]
    ipa: ["k", "g", "ɡ", "ŋ", "h", "j", "ç", "c", "ɟ", "ʔ", "x", "ɣ", "ʁ", "χ", "ʀ", "q", "ɢ",
          "ɴ", "ɦ", "ħ", "ʕ", "ʝ"]
    xsampa: ["k", "g", "N", "h", "j", "C", "c", "J\\", "?", "x", "G"]
  open-vowel:
    rank: 7
    vowel: true
    aus: {25: 0.8, 26: 0.7}
    espeak: [a, "a#", "A:", "A@", aa, aI, aU, "aI@", "aU@", "V"]
    arpabet: [AA, AY, AW, AH]
    ipa: ["a", "ɑ", "ʌ", "ɐ", "aj", "aw", "aɪ", "aʊ"]
    xsampa: ["a", "A", "V", "6", "aI", "aU"]
  front-vowel:
    rank: 7
    vowel: true
    aus: {25: 0.7, 26: 0.45, 20: 0.15}
    espeak: [e, "e@", eI, E, "E2", "a2"]
    arpabet: [AE, EH, EY]
    ipa: ["æ", "e", "ɛ", "ej", "eɪ"]
    xsampa: ["{", "e", "E", "eI"]
  close-front-vowel:
    rank: 7
    vowel: true
    aus: {25: 0.6, 26: 0.15, 20: 0.35}
    espeak: [i, "i:", I, "I#", "I2", "i@", "i@3"]
    arpabet: [IY, IH]
    ipa: ["i", "ɪ", "ɨ", "ɯ"]
    xsampa: ["i", "I", "1"]
  back-rounded-vowel:
    rank: 7
    vowel: true
    aus: {25: 0.7, 26: 0.5, 22: 0.4}
    espeak: ["0", O, "O:", "O@", OI, "o@"]
    arpabet: [AO, OY]
    ipa: ["ɔ", "ɒ", "ɔj", "ɔɪ", "œ", "ɶ"]
    xsampa: ["O", "Q", "OI"]
  rounded-vowel:
    rank: 7
    vowel: true
    aus: {18: 0.6, 22: 0.45, 25: 0.5, 26: 0.12}
    espeak: ["u:", U, "U@", "@U", "oU", "u@"]
    arpabet: [UW, UH, OW]
    ipa: ["u", "ʊ", "ʉ", "o", "ow", "oʊ", "əw", "əʊ", "y", "ʏ", "ø", "ɵ", "ɥ"]
    xsampa: ["u", "U", "}", "o", "oU", "@U"]
  central-vowel:
    rank: 7
    vowel: true
    aus: {22: 0.15, 25: 0.55, 26: 0.25}
    espeak: ["@", "3", "3:", "@L", "@2", "@5", "a#", IR]
    arpabet: [AX, ER, AXR, IX, UX]
    ipa: ["ə", "ɚ", "ɝ", "ɜ", "ɘ", "ɤ", "ɞ"]
    xsampa: ["@", "@`", "3", "3`"]
