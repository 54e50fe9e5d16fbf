# structface behaviour tables: how an utterance and an emotion become facial actions, independently
# of the face (Platt et al. 1991, section 8; Pelachaud, Badler & Steedman 1996).
# Times in seconds, intensities 0-1. Sources: FACS_REFERENCE.md sections 4-8 (design values are
# marked there), Bentivoglio et al. 1997 (blink rates), Cave et al. (brows with F0 rises),
# Hadar et al. (head movement with stress and junctures), Kendon 1967 (gaze at turn start).
format: structface-behaviour/1

blink:                         # AU45: close fast, open slower (Sforza et al. 2008)
  close: 0.08
  hold: 0.04
  open: 0.15
  periodic_mean: 2.3           # seconds between blinks while speaking (26 per minute)
  periodic_sigma: 0.45         # log-normal spread of the intervals
  stressed_probability: 0.2    # a blink at the onset of a stressed syllable
  min_gap: 0.7                 # no two blinks closer than this
accent_brows:                  # conversational signal: a brow flash on each pitch accent
  lead: 0.15                   # starts before the accented vowel, apex on it
  release: 0.25
question_brows: {aus: {1: 0.35, 2: 0.35}}
head:
  nod: {au: 54, intensity: 0.18, lead: 0.08, length: 0.35}   # on accented syllables (loudness peaks)
  punctuator: {au: 54, intensity: 0.12, length: 0.45}        # at pauses and phrase ends
  onset: {au: 53, intensity: 0.1, length: 0.6}               # a postural shift at speech onset
  drift: {intensity: 0.08, period: 2.5}                      # slow turns with the flow of speech
gaze_away: {intensity: 0.25, length: 0.8}                    # regulator: look away at turn start

# Emotions (FACS_REFERENCE.md 4.1 prototypes at conversational intensity; 7.3 modulations):
#   aus       the affect display held under the speech
#   signals   how often conversational signals occur (1 = on every accent)
#   amplitude how large they are; speed: how long their onsets take (1.5 = slower)
#   blink     blink-rate factor; baton: the brow action on accents; accent: extra AUs on accents
#   voice     espeak pitch and range (0-100) and a rate factor
#   posed     the posed prototype at its apex (optional; without it, `aus`): what a still of the
#             emotion shows at intensity 1 (a batch's `emotion:` entries, the studio's emotion
#             buttons), scaled by a lower intensity. FACS_REFERENCE.md 4.1 (FIG 2002): happiness
#             6+12, sadness 1+4+15 (+17), fear 1+2+4+5+20+26, anger 4+5+7+23, surprise
#             1+2+5B+26, disgust 9+10+16 with 15 and 25; each AU at E (1.0), save surprise's 5
#             (B, as the source keeps it), anger's 7 (D) and sadness's 17 (C) [design], and 25
#             (lips apart) at its unscored 0.5
emotions:
  neutral:
    aus: {}
    signals: 1.0
    amplitude: 1.0
    speed: 1.0
    blink: 1.0
    baton: {1: 0.4, 2: 0.4}
    accent: {}
    voice: {pitch: 50, range: 50, rate: 1.0}
  happiness:
    aus: {6: 0.45, 12: 0.6}
    signals: 1.2
    amplitude: 1.2
    speed: 1.0
    blink: 1.0
    baton: {1: 0.4, 2: 0.4}
    accent: {12: 0.15, 6: 0.1}
    voice: {pitch: 60, range: 70, rate: 1.05}
    posed: {6: 1.0, 12: 1.0, 25: 0.5}
  sadness:
    aus: {1: 0.5, 4: 0.4, 15: 0.45, 54: 0.25, 64: 0.35}
    signals: 0.5
    amplitude: 0.6
    speed: 1.5
    blink: 0.9
    baton: {1: 0.4, 4: 0.2}
    accent: {}
    voice: {pitch: 38, range: 20, rate: 0.8}
    posed: {1: 1.0, 4: 1.0, 15: 1.0, 17: 0.5}
  fear:
    aus: {1: 0.55, 2: 0.5, 4: 0.35, 5: 0.55, 20: 0.45, 25: 0.25}
    signals: 1.2
    amplitude: 1.1
    speed: 0.6
    blink: 1.5
    baton: {1: 0.35, 2: 0.35, 4: 0.2}
    accent: {5: 0.2}
    voice: {pitch: 70, range: 35, rate: 1.15}
    posed: {1: 1.0, 2: 1.0, 4: 1.0, 5: 1.0, 20: 1.0, 26: 1.0}
  anger:
    aus: {4: 0.6, 5: 0.3, 7: 0.5, 23: 0.45}
    signals: 1.0
    amplitude: 1.2
    speed: 0.7
    blink: 1.0
    baton: {4: 0.35, 7: 0.2}
    accent: {}
    voice: {pitch: 45, range: 65, rate: 1.1}
    posed: {4: 1.0, 5: 1.0, 7: 0.75, 23: 1.0}
  surprise:
    aus: {1: 0.6, 2: 0.6, 5: 0.35, 26: 0.15}
    signals: 1.5
    amplitude: 1.3
    speed: 0.8
    blink: 0.8
    baton: {1: 0.5, 2: 0.5, 5: 0.2}
    accent: {}
    voice: {pitch: 64, range: 80, rate: 1.0}
    posed: {1: 1.0, 2: 1.0, 5: 0.25, 26: 1.0}
  disgust:
    aus: {9: 0.5, 10: 0.4, 17: 0.25}
    signals: 0.7
    amplitude: 0.8
    speed: 1.0
    blink: 1.0
    baton: {4: 0.25}
    accent: {9: 0.2, 10: 0.15}
    voice: {pitch: 42, range: 40, rate: 0.95}
    posed: {9: 1.0, 10: 1.0, 15: 1.0, 16: 1.0, 25: 0.5}
