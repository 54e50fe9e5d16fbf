"""Train the language-independent lip-sync classifier (`speech.acoustic`) and write
`src/structface/data/acoustic_mouth.npz` with its report.

    python tools/train_acoustic.py --recordings DIR [--out PATH] [--seed 0]

Training speech:
- espeak-ng's own, in 17 languages (the sentences below, ours), at three pitches and two rates,
  with noise at 15-40 dB SNR and a random spectral tilt: espeak-ng's phone events give each
  10-ms frame's mouth class exactly.
- real recordings with transcripts (DIR: the Montreal Forced Aligner's `tests/data/wav` and
  `tests/data/lab` files, MIT; MontrealCorpusTools/Montreal-Forced-Aligner at f01293108ac1),
  aligned to their transcripts by `speech.align` in their language's voice: approximate labels
  (tens of milliseconds), but real voices, rooms and microphones.

Held out and scored (Cohen's kappa of the mouth class over speech frames, beside PocketSphinx's
English phone decoder, `speech.recognise`):
- MFA's two recordings with MFA's own alignments (tests/fixtures/mfa): real English;
- real Spanish, Swedish and Japanese recordings (labels from `speech.align`);
- espeak-ng's German, French and Spanish on sentences not trained on.

A frame's class is the test's (tests/speech/test_recognise.py): rest, closed (p b m), rounded
(rounded vowels and consonants, postalveolars), open (the rest).
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from structface.model.load import load_model  # noqa: E402
from structface.speech import acoustic  # noqa: E402

SENTENCES = {
    "en-us": ["Julia prefers popcorn, but her brother would rather have soup.",
              "The weather was cold and wet all morning, so we stayed inside.",
              "Please move the blue boxes over to the window by noon.",
              "Who would have thought that a small boat could cross the ocean?",
              "My mother bought fresh bread and a bottle of milk at the market."],
    "en-gb": ["I should like a cup of tea with a biscuit, if you please.",
              "The number nine bus goes past the museum every twenty minutes.",
              "Would you open the window? It is rather warm in here.",
              "Our neighbours moved to Bristol in the spring."],
    "de": ["Ich möchte bitte ein Brot und zwei Brötchen kaufen.",
           "Am Montag fahren wir mit dem Zug nach München.",
           "Die Kinder spielen im Garten, obwohl es regnet.",
           "Mein Bruder wohnt in einem kleinen Dorf am Bodensee."],
    "fr-fr": ["Nous partons demain matin pour la montagne avec nos amis.",
              "Ma mère prépare une soupe aux poireaux pour le dîner.",
              "Le musée ouvre à neuf heures, mais il faut réserver.",
              "Pourquoi est-ce que tu ne viens pas avec nous au bord de la mer?"],
    "es": ["Mañana por la mañana vamos a la playa con mis primos.",
           "El perro de mi vecino duerme todo el día bajo el árbol.",
           "Quiero comprar un vestido azul para la boda de mi hermana.",
           "¿Puedes abrir la puerta? Hace mucho calor aquí dentro."],
    "it": ["Domani mattina andiamo al mercato a comprare la frutta.",
           "Mio padre lavora in una piccola bottega vicino al porto.",
           "Vorrei un bicchiere di vino rosso e un piatto di pasta."],
    "pt": ["Amanhã vamos visitar os meus avós no campo.",
           "O barco saiu do porto muito cedo por causa do vento.",
           "Você quer um café com leite ou um sumo de laranja?"],
    "nl": ["Morgen gaan we met de fiets naar het bos.",
           "Mijn moeder bakt elke zondag een appeltaart.",
           "Het museum is open van negen tot vijf uur."],
    "pl": ["Jutro rano pojedziemy pociągiem do Krakowa.",
           "Moja babcia mieszka w małym domu nad rzeką.",
           "Poproszę kawę z mlekiem i kawałek ciasta."],
    "sv": ["I morgon åker vi båt till en liten ö i skärgården.",
           "Min mormor bakar bullar varje lördag morgon.",
           "Vill du ha kaffe eller te till frukosten?"],
    "fi": ["Huomenna menemme mökille järven rannalle.",
           "Äiti osti torilta mansikoita ja uusia perunoita.",
           "Bussi lähtee asemalta puoli yhdeksältä."],
    "cs": ["Zítra ráno pojedeme vlakem do Brna.",
           "Můj bratr bydlí v malém domě u lesa.",
           "Dám si kávu s mlékem a kousek koláče."],
    "tr": ["Yarın sabah annemle birlikte pazara gideceğiz.",
           "Küçük kedi bütün gün pencerenin önünde uyudu.",
           "Bir bardak çay ve biraz peynir istiyorum."],
    "id": ["Besok pagi kami akan pergi ke pasar bersama ibu.",
           "Rumah nenek saya berada di dekat pantai.",
           "Saya mau minum kopi susu dan makan roti."],
    "hu": ["Holnap reggel vonattal megyünk Budapestre.",
           "A nagymamám minden vasárnap almás pitét süt.",
           "Kérek egy kávét tejjel és egy pogácsát."],
    "ro": ["Mâine dimineață mergem cu bunicii la munte.",
           "Mama a cumpărat pâine proaspătă și lapte de la piață.",
           "Vrei o cafea cu lapte sau un ceai de mentă?"],
    "sw": ["Kesho asubuhi tutakwenda sokoni pamoja na mama.",
           "Mbwa wa jirani yangu analala chini ya mti.",
           "Ningependa kikombe cha chai na mkate."],
}
# espeak-ng speech held out: sentences of three languages not trained on
HELD_OUT = {
    "de": ["Guten Morgen, wie geht es dir? Ich wohne seit zwei Jahren in Berlin.",
           "Wir treffen uns um acht Uhr vor dem Bahnhof."],
    "fr-fr": ["Bonjour, je voudrais un café au lait et deux croissants, s'il vous plaît.",
              "Mon oncle habite une maison bleue près du port."],
    "es": ["Buenos días, me llamo Pablo y vivo en una pequeña ciudad cerca del mar.",
           "Los domingos comemos paella en casa de mi abuela."],
}
PITCHES = (25, 50, 75)
# espeak-ng's voice variants drawn for the training speech (and the plain voice)
VARIANTS = ("", "+f1", "+f2", "+f3", "+f4", "+m1", "+m2", "+m3", "+m4", "+m6", "+klatt",
            "+klatt2", "+klatt3", "+klatt4", "+Andrea", "+linda", "+john", "+steph")
RATES = (150, 200)
# real recordings in DIR: (file stem, voice); the first group trains, the second is scored
REAL_TRAINING = [("cold_corpus", "en-us"), ("cold_corpus3", "en-us"), ("61-70968-0000", "en-us"),
                 *[(f"multilingual_ipa{s}", "en-us") for s in ("", "_2", "_3", "_4", "_5")],
                 *[(f"multilingual_ipa_us{s}", "en-us") for s in ("", "_2", "_3", "_4", "_5")],
                 ("se10x016-08071999-1334_u0016002", "sv"),
                 ("se10x016-08071999-1334_u0016003", "sv")]
REAL_SCORED = [("13697_11991_000000", "es"), ("se10x016-08071999-1334_u0016001", "sv"),
               ("se10x016-08071999-1334_u0016004", "sv"), ("common_voice_ja_24511055", "ja")]
FIXTURES = ROOT / "tests" / "fixtures" / "mfa"
MFA_SCORED = [("mfa_michael.flac", "mfa_michael.TextGrid"),
              ("acoustic_corpus.wav", "acoustic_corpus.TextGrid")]


def _degraded(signal: np.ndarray, rng) -> np.ndarray:
    """The signal with a random spectral tilt and noise at 15-40 dB SNR."""
    from scipy.signal import lfilter
    tilt = rng.uniform(-0.6, 0.6)
    out = lfilter([1.0, -tilt], [1.0], signal) if abs(tilt) > 0.05 else signal
    power = np.mean(out ** 2) + 1e-12
    snr = rng.uniform(15.0, 40.0)
    return out + rng.normal(0.0, np.sqrt(power / 10 ** (snr / 10)), len(out))


def synthetic(sentences: dict, tables, rng, degrade: bool = True):
    """(features, labels, language) per utterance of espeak-ng's speech."""
    from structface.speech import front
    out = []
    for voice, texts in sentences.items():
        for text in texts:
            for pitch in PITCHES:
                for rate in RATES:
                    variant = VARIANTS[rng.integers(len(VARIANTS))] if degrade else ""
                    u = front.from_text(text, voice=voice + variant, pitch=pitch, rate=rate,
                                        tables=tables)
                    signal = acoustic.resampled(u.audio, u.rate)
                    signal = np.concatenate([np.zeros(4000), signal, np.zeros(4000)])
                    warp = rng.uniform(0.88, 1.12) if degrade else 1.0
                    if degrade:
                        signal = _degraded(signal, rng)
                    features = acoustic.frame_features(signal, warp)
                    out.append((features, acoustic.frame_classes(_shifted(u.phones, 0.25),
                                                             len(features), tables), voice))
    return out


def _shifted(phones, seconds: float):
    import dataclasses
    return [dataclasses.replace(p, start=p.start + seconds, end=p.end + seconds) for p in phones]


class Recording:
    """A real recording, its frames' features and its mouth classes from an alignment."""

    def __init__(self, name, audio, rate, phones, tables):
        self.name, self.audio, self.rate = name, audio, rate
        self.features = acoustic.frame_features(acoustic.resampled(audio, rate))
        self.labels = acoustic.frame_classes(phones, len(self.features), tables)

    def item(self):
        return self.features, self.labels, self.name


def real(folder: Path, items, tables) -> list[Recording]:
    """Each recording with a transcript in ``folder``, aligned in its voice (``speech.align``)."""
    from structface.exchange.wav import read_wav
    from structface.speech.align import align
    from structface.speech.front import speakable
    out = []
    for stem, voice in items:
        audio_path = next((p for p in folder.glob(stem + ".*") if p.suffix != ".lab"), None)
        lab = folder / f"{stem}.lab"
        if audio_path is None or not lab.is_file():
            raise SystemExit(f"{folder}: no recording or transcript for {stem}")
        audio, rate = read_wav(audio_path)
        transcript = lab.read_text(encoding="utf-8").strip()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            phones, _ = align(speakable(transcript, voice), audio, rate, voice)
        out.append(Recording(f"{stem} ({voice})", audio, rate, phones, tables))
    return out


def mfa_scored(tables) -> list[Recording]:
    """MFA's two recordings with MFA's own alignments (tests/fixtures/mfa)."""
    from structface.exchange.wav import read_wav
    from structface.speech.front import from_recording
    out = []
    for audio_name, grid in MFA_SCORED:
        aligned = from_recording(FIXTURES / audio_name, FIXTURES / grid, tables=tables)
        audio, rate = read_wav(FIXTURES / audio_name)
        out.append(Recording(audio_name, audio, rate, aligned.phones, tables))
    return out


def held_out(tables) -> list[Recording]:
    """espeak-ng's speech of the held-out sentences, plain, at a low and a high pitch."""
    from structface.speech import front
    out = []
    for voice, texts in HELD_OUT.items():
        for i, text in enumerate(texts):
            for pitch in (25, 75):
                u = front.from_text(text, voice=voice, pitch=pitch, tables=tables)
                out.append(Recording(f"{voice} {i} pitch {pitch}", u.audio, u.rate, u.phones,
                                     tables))
    return out


def recognisers_scored(net: dict, recordings, tables) -> dict:
    """Per recording, kappa over its speech frames of each way of hearing it: PocketSphinx's
    phones alone, those phones checked by the classifier (``acoustic.refine``, `say
    --audio`'s default), and the classifier alone (``acoustic.listen``)."""
    from unittest import mock

    from structface.speech.recognise import recognise
    out = {}
    for r in recordings:
        phones, _ = recognise(r.audio, r.rate)
        with mock.patch.object(acoustic, "_load", lambda: net):
            ways = {"phones": phones, "phones+acoustic": acoustic.refine(phones, r.audio,
                                                                         r.rate, tables),
                    "acoustic": acoustic.listen(r.audio, r.rate)[0]}
        speech = r.labels != 0
        out[r.name] = {way: round(kappa(r.labels[speech], acoustic.frame_classes(
            heard, len(r.labels), tables)[speech]), 3) for way, heard in ways.items()}
    return out


def train(x, y, rng, hidden: int = 64, epochs: int = 40, batch: int = 512, rate: float = 2e-3,
          decay: float = 1e-4) -> dict:
    """A one-hidden-layer ReLU network by Adam on class-weighted cross-entropy."""
    mean, scale = x.mean(axis=0), x.std(axis=0) + 1e-6
    x = (x - mean) / scale
    k = len(acoustic.CLASSES)
    counts = np.bincount(y, minlength=k).astype(float)
    weight = (counts.sum() / np.maximum(counts, 1)) ** 0.5
    weight /= weight[y].mean()
    params = {"w1": rng.normal(0, np.sqrt(2 / x.shape[1]), (x.shape[1], hidden)),
              "b1": np.zeros(hidden), "w2": rng.normal(0, np.sqrt(1 / hidden), (hidden, k)),
              "b2": np.zeros(k)}
    m = {n: np.zeros_like(v) for n, v in params.items()}
    v = {n: np.zeros_like(a) for n, a in params.items()}
    step = 0
    for epoch in range(epochs):
        order = rng.permutation(len(x))
        for i in range(0, len(x), batch):
            idx = order[i:i + batch]
            xb, yb, wb = x[idx], y[idx], weight[y[idx]]
            h = np.maximum(xb @ params["w1"] + params["b1"], 0.0)
            logits = h @ params["w2"] + params["b2"]
            logits -= logits.max(axis=1, keepdims=True)
            p = np.exp(logits)
            p /= p.sum(axis=1, keepdims=True)
            g = p.copy()
            g[np.arange(len(yb)), yb] -= 1.0
            g *= (wb / len(yb))[:, None]
            grads = {"w2": h.T @ g + decay * params["w2"], "b2": g.sum(axis=0)}
            gh = (g @ params["w2"].T) * (h > 0)
            grads["w1"] = xb.T @ gh + decay * params["w1"]
            grads["b1"] = gh.sum(axis=0)
            step += 1
            lr = rate * min(1.0, 0.5 * (1 + np.cos(np.pi * epoch / epochs)) + 0.05)
            for n in params:
                m[n] = 0.9 * m[n] + 0.1 * grads[n]
                v[n] = 0.999 * v[n] + 0.001 * grads[n] ** 2
                mh, vh = m[n] / (1 - 0.9 ** step), v[n] / (1 - 0.999 ** step)
                params[n] -= lr * mh / (np.sqrt(vh) + 1e-8)
    return {"mean": mean, "scale": scale, **params}


def kappa(a, b) -> float:
    """Cohen's kappa: agreement beyond what the two labellings' shares give by chance."""
    classes = set(a.tolist()) | set(b.tolist())
    chance = sum(np.mean(a == c) * np.mean(b == c) for c in classes)
    return float((np.mean(a == b) - chance) / (1 - chance))


def ensemble(x, y, rng, members: int, **options) -> dict:
    """``members`` networks, each from its own start and order, sharing the inputs' scaling."""
    nets = [train(x, y, rng, **options) for _ in range(members)]
    return {"mean": nets[0]["mean"], "scale": nets[0]["scale"],
            **{k: np.stack([n[k] for n in nets]) for k in ("w1", "b1", "w2", "b2")}}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--recordings", type=Path, required=True,
                        help="MFA's tests/data/wav and tests/data/lab files in one folder")
    parser.add_argument("--out", type=Path, default=acoustic.MODEL)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--hidden", type=int, default=64)
    parser.add_argument("--epochs", type=int, default=40)
    parser.add_argument("--real-weight", type=int, default=4)
    parser.add_argument("--members", type=int, default=5, help="networks in the ensemble")
    parser.add_argument("--without", nargs="*", default=[],
                        help="languages left out of the synthetic training speech")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    tables = load_model().tables
    # the real recordings are few against espeak-ng's speech: each counts REAL_WEIGHT times
    train_sets = synthetic({k: v for k, v in SENTENCES.items() if k not in args.without},
                           tables, rng) + [r.item() for r in real(args.recordings, REAL_TRAINING,
                                                   tables)] * args.real_weight
    x = np.concatenate([acoustic.stacked(f) for f, _, _ in train_sets])
    y = np.concatenate([labels for _, labels, _ in train_sets]).astype(np.int64)
    net = ensemble(x, y, rng, args.members, hidden=args.hidden, epochs=args.epochs)
    scored_real = mfa_scored(tables) + real(args.recordings, REAL_SCORED, tables)
    report = {"frames": int(len(y)), "class_shares": np.bincount(y, minlength=4).tolist(),
              "members": args.members, "hidden": args.hidden, "seed": args.seed,
              "real": recognisers_scored(net, scored_real, tables),
              "espeak_held_out": recognisers_scored(net, held_out(tables), tables)}
    print(json.dumps(report, indent=1))
    np.savez_compressed(args.out, **{k: np.asarray(v, dtype=np.float32) for k, v in net.items()},
                        report=json.dumps(report))


if __name__ == "__main__":
    main()
