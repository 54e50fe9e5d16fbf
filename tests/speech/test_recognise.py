"""Lip sync from a recording alone (speech.recognise, speech.acoustic), measured against the
aligned transcript on MFA's real recordings (tests/fixtures/SOURCES.md)."""

import json

import numpy as np
import pytest

from structface.cli import EXIT_INPUT, main
from structface.errors import StructfaceError
from structface.exchange.wav import read_wav, write_wav
from structface.speech import acoustic
from structface.speech.front import from_audio, from_recording, from_text
from structface.speech.recognise import recognise

from conftest import MFA

CLASSES = np.array(acoustic.CLASSES)


def _mouth(phones, times, tables):
    """Each 10-ms frame's mouth: rest, closed (p b m), rounded, or open."""
    return CLASSES[acoustic.frame_classes(phones, len(times), tables)]


def _kappa(a, b):
    """Cohen's kappa: agreement beyond what the two labellings' shares give by chance."""
    chance = sum(np.mean(a == c) * np.mean(b == c) for c in set(a) | set(b))
    return (np.mean(a == b) - chance) / (1 - chance)


RECORDINGS = [("mfa_michael.flac", "mfa_michael.TextGrid"),
              ("acoustic_corpus.wav", "acoustic_corpus.TextGrid")]


def _scored(heard_phones, aligned, tables):
    times = np.arange(0.0, aligned.duration, 0.01) + 0.005
    a = _mouth(aligned.phones, times, tables)
    b = _mouth(heard_phones, times, tables)
    speech = a != "rest"
    return a, b, speech


@pytest.mark.parametrize("audio,grid,floor", [
    (*RECORDINGS[0], 0.60),      # measured kappa 0.68; PocketSphinx's phones alone 0.42
    (*RECORDINGS[1], 0.38),      # measured 0.44; alone 0.43
])
def test_the_heard_phones_give_the_aligned_transcript_s_mouth(audio, grid, floor, model):
    """The mouth shape (rest, closed, rounded, open) of each speech frame from the recognised
    phones, checked by the acoustic classifier (`say --audio`'s default), against the aligned
    transcript's, by Cohen's kappa (0 is chance; the share of agreeing frames is near what
    always answering "open" gets). When the speaker speaks and rests it hears well."""
    aligned = from_recording(MFA / audio, MFA / grid, tables=model.tables)
    heard = from_audio(MFA / audio, tables=model.tables)
    a, b, speech = _scored(heard.phones, aligned, model.tables)
    assert _kappa(a[speech], b[speech]) >= floor
    assert np.mean((a != "rest") == (b != "rest")) >= 0.9
    assert heard.words and all(w.end > w.start for w in heard.words)


@pytest.mark.parametrize("audio,grid", RECORDINGS)
def test_the_classifier_s_check_never_loses_to_the_phones_alone(audio, grid, model):
    """PocketSphinx's phones, and the same phones checked by the classifier: on each real
    recording the check agrees with the alignment at least as well (michael: 0.42 -> 0.68)."""
    aligned = from_recording(MFA / audio, MFA / grid, tables=model.tables)
    samples, rate = read_wav(MFA / audio)
    alone, _ = recognise(samples, rate)
    checked = acoustic.refine(alone, samples, rate, model.tables)
    kappas = []
    for phones in (alone, checked):
        a, b, speech = _scored(phones, aligned, model.tables)
        kappas.append(_kappa(a[speech], b[speech]))
    assert kappas[1] >= kappas[0] - 0.01
    # the check never turns speech into rest, and turns rest into speech only where the
    # classifier hears loud speech: against the alignment, speech and rest agree within
    # 0.015 of the phones alone (0.978 and 0.938 both ways)
    a, before, _ = _scored(alone, aligned, model.tables)
    _, after, _ = _scored(checked, aligned, model.tables)
    assert not np.any((before != "rest") & (after == "rest"))
    agree = lambda b: np.mean((a != "rest") == (b != "rest"))
    assert agree(after) >= agree(before) - 0.015


@pytest.mark.parametrize("voice", ["en-us", "en-us+m3"])
def test_speech_the_phone_decoder_hears_as_silence_still_moves_the_lips(voice, tmp_path,
                                                                       model):
    """PocketSphinx heard silence over much of espeak-ng's US English speech ("Hello, I am
    glad to see you." with half a second of silence each side: 64% of its speech frames, 55%
    in the +m3 variant; a synthesiser's recording is what an agent feeds `say --audio`): the
    mouth stayed shut while it spoke. Where the classifier hears loud speech in a heard
    silence, it shapes the mouth there: 13% and 10% missed, the silence around it kept (87%
    of its frames), kappa 0.22 -> 0.66 and 0.24 -> 0.62."""
    from structface.speech.utterance import padded
    spoken = padded(from_text("Hello, I am glad to see you.", voice=voice, tables=model.tables),
                    0.5, 0.5)
    wav = tmp_path / "x.wav"
    write_wav(wav, spoken)
    times = np.arange(0.0, spoken.duration, 0.01) + 0.005
    truth = _mouth(spoken.phones, times, model.tables)
    utterance = from_audio(wav, tables=model.tables)
    heard = _mouth(utterance.phones, times, model.tables)
    speech = truth != "rest"
    assert np.mean(heard[speech] == "rest") < 0.2
    assert np.mean(heard[~speech] == "rest") > 0.8
    assert _kappa(truth[speech], heard[speech]) > 0.5
    # and it is speech to the behaviour rules: in words (87% and 90% of its frames), not in
    # pauses, which cue blinks and nods (left as the silence's, it was one)
    within = lambda spans: np.array([any(a <= t < b for a, b in spans) for t in times])
    assert within([(w.start, w.end) for w in utterance.words])[speech].mean() > 0.8
    assert within(utterance.pauses)[speech].mean() < 0.2


@pytest.mark.parametrize("audio,grid,floor", [
    (*RECORDINGS[0], 0.5),       # measured 0.63
    (*RECORDINGS[1], 0.3),       # measured 0.39
])
def test_the_acoustic_classifier_alone_hears_the_mouth(audio, grid, floor, model):
    """`--recogniser acoustic`: no phone decoder, no language; the mouth's classes from the
    spectral envelope and loudness alone."""
    aligned = from_recording(MFA / audio, MFA / grid, tables=model.tables)
    heard = from_audio(MFA / audio, recogniser="acoustic", tables=model.tables)
    a, b, speech = _scored(heard.phones, aligned, model.tables)
    assert _kappa(a[speech], b[speech]) >= floor
    assert {p.phoneset for p in heard.phones} == {"ipa"}


@pytest.mark.parametrize("voice,text", [
    # the classifier alone 0.76; the English decoder's phones 0.34 unchecked, 0.59 checked
    ("de", "Wir treffen uns um acht Uhr vor dem Bahnhof."),
    # 0.47; 0.07 unchecked, 0.59 checked
    ("fr-fr", "Mon oncle habite une maison bleue près du port."),
])
def test_the_classifier_hears_speech_the_english_decoder_does_not(voice, text, tmp_path,
                                                                  model):
    """espeak-ng's German and French, sentences the classifier was not trained on, with
    espeak-ng's phone timings as the truth: the classifier alone hears their mouths well, and
    the English decoder's phones, which miss much of their speech, do once it fills in what
    they heard as silence."""
    spoken = from_text(text, voice=voice, tables=model.tables)
    wav = tmp_path / "x.wav"
    write_wav(wav, spoken)
    times = np.arange(0.0, spoken.duration, 0.01) + 0.005
    truth = _mouth(spoken.phones, times, model.tables)
    speech = truth != "rest"
    kappas = [_kappa(truth[speech], _mouth(from_audio(wav, recogniser=r, tables=model.tables)
                                           .phones, times, model.tables)[speech])
              for r in ("acoustic", "phones")]
    assert kappas[0] >= 0.4 and kappas[1] >= 0.5


def test_say_with_the_acoustic_recogniser_animates_the_lips(tmp_path, capsys):
    out = tmp_path / "o.json"
    assert main(["say", "--audio", str(MFA / "acoustic_corpus.wav"), "--recogniser",
                 "acoustic", "-o", str(out), "-q"]) == 0, capsys.readouterr().err
    said = json.loads(out.read_text())
    assert len(said["words"]) >= 3
    assert {"m", "u"} <= {p["symbol"] for p in said["phones"]}
    assert any(e["source"].startswith("rule:lips") for e in said["events"])


@pytest.mark.parametrize("args,fragment", [
    (["--recogniser", "nope"], "the recogniser is phones or acoustic"),
    (["--recogniser", "acoustic", "--transcript", "montreal"], "goes with a recording alone"),
])
def test_a_bad_recogniser_is_refused(args, fragment, tmp_path, capsys):
    out = tmp_path / "o.json"
    code = main(["say", "--audio", str(MFA / "mfa_michael.flac"), *args, "-o", str(out)])
    assert code == EXIT_INPUT and fragment in capsys.readouterr().err and not out.exists()


def test_a_damaged_classifier_is_named(tmp_path, monkeypatch):
    junk = tmp_path / "acoustic_mouth.npz"
    junk.write_bytes(b"not a model")
    monkeypatch.setattr(acoustic, "MODEL", junk)
    with pytest.raises(StructfaceError, match="acoustic lip-sync model"):
        acoustic.probabilities(np.zeros(16000))


def test_a_hiss_under_the_speech_does_not_move_the_lips_in_its_pauses(tmp_path, model):
    """The classifier hears a steady hiss 15 dB under the speech as speech everywhere; filling
    the decoder's silences from it moved the mouth through every pause (1% of the silence
    kept). Only stretches well above the recording's own floor count: 99% kept, and the
    speech still heard (8% of it at rest)."""
    import dataclasses

    from structface.speech.utterance import padded
    spoken = padded(from_text("Could you tell me the way to the station, please?",
                              voice="en-us", tables=model.tables), 1.0, 1.0)
    audio = spoken.audio.astype(float)
    loud = np.percentile(np.abs(audio[audio != 0]), 95)
    hiss = np.random.default_rng(0).normal(0.0, loud / 10 ** (15 / 20), size=audio.shape)
    noisy = np.clip(audio + hiss, -32768, 32767).astype(np.int16)
    wav = tmp_path / "hiss.wav"
    write_wav(wav, dataclasses.replace(spoken, audio=noisy))
    times = np.arange(0.0, spoken.duration, 0.01) + 0.005
    truth = _mouth(spoken.phones, times, model.tables)
    heard = _mouth(from_audio(wav, tables=model.tables).phones, times, model.tables)
    assert np.mean(heard[truth == "rest"] == "rest") > 0.9
    assert np.mean(heard[truth != "rest"] == "rest") < 0.2
