"""Speech and emotion: front ends, behaviour rules, the talking head (paper section 8)."""

import json
import wave

import numpy as np
import pytest

from structface.behaviour.rules import script_for
from structface.cli import EXIT_INPUT, main
from structface.errors import StructfaceError
from structface.exchange.wav import write_wav
from structface.speech.front import from_recording, from_text
from structface.api import say
from structface.model.tables import tables

JULIA = "Julia prefers popcorn."


@pytest.fixture(scope="module", params=["normal", "slow"])
def julia(request):
    utterance, script = say(text=JULIA, rate=request.param, seed=3)
    return utterance, script


def _values(script, times):
    values = script.values(times)
    return lambda au: values.get((au, None), np.zeros(len(times)))


def test_espeak_gives_phonemes_words_stress_and_audio(julia):
    utterance, _ = julia
    assert [w.text for w in utterance.words] == ["Julia", "prefers", "popcorn"]
    assert utterance.words[-1].punctuation == "."
    symbols = [p.symbol for p in utterance.phones]
    assert symbols.count("p") == 3
    assert any(p.stress == 1 for p in utterance.phones)
    assert len(utterance.audio) / utterance.rate == pytest.approx(utterance.duration)
    assert np.isfinite(utterance.f0).sum() > 20
    starts = [p.start for p in utterance.phones]
    assert starts == sorted(starts)


def test_slow_speech_takes_longer():
    normal, _ = say(text=JULIA, rate="normal")
    slow, _ = say(text=JULIA, rate="slow")
    assert slow.duration > normal.duration * 1.15


def test_lips_close_for_each_p_from_the_closure_silence(julia):
    utterance, script = julia
    times = np.arange(0.0, utterance.duration, 0.002)
    value = _values(script, times)
    press, part = value(24), value(25)
    for p in [p for p in utterance.phones if p.symbol == "p"]:
        before = (times > p.start - 0.03) & (times < p.start - 0.005)
        assert press[before].min() > 0.3, p          # closed in the closure before the burst
        assert part[before].max() < 0.1, p           # and not parted
        # the closure begins before the burst, not at it
        rising = times[(press > 0.2) & (times <= p.start) & (times > p.start - 0.3)]
        assert rising.min() < p.start - 0.03


def test_brows_rise_on_the_accented_words(julia):
    utterance, script = julia
    accented = [w for w in utterance.words if w.accented]
    assert accented
    flashes = [e for e in script.events if e.source == "rule:brows:accent" and e.au in (1, 2)]
    for word in accented:
        assert any(word.start - 0.05 <= e.apex <= word.end for e in flashes), word


def test_blinks_occur_at_the_pause():
    utterance, script = say(text="Well, Julia prefers popcorn.", seed=1)
    assert utterance.pauses
    blinks = [e for e in script.events if e.au == 45]
    for start, end in utterance.pauses:
        assert any(start - 0.05 <= b.start <= end + 0.1 for b in blinks)
    assert any(b.source == "rule:blink:phrase-end" for b in blinks)
    starts = sorted(b.start for b in blinks)
    assert all(b - a >= 0.69 for a, b in zip(starts, starts[1:]))


def test_every_event_names_its_rule_and_the_seed_is_kept(julia):
    _, script = julia
    assert all(e.source.startswith("rule:") for e in script.events)
    again = say(text=JULIA, rate=script.meta["speech_rate"], seed=3)[1]
    assert again.to_json() == script.to_json()
    other = say(text=JULIA, rate=script.meta["speech_rate"], seed=4)[1]
    assert other.to_json() != script.to_json()


def test_the_six_emotions_each_give_a_different_face(model):
    from structface import api
    from structface.solve.ual import initialise, resolve
    homes, pivots = api.face_frame(model)
    states = {}
    for emotion in tables().emotions[1:]:
        utterance, script = say(text=JULIA, emotion=emotion)
        mid = utterance.duration / 2
        actions, _ = initialise(script.terms_at(mid), regions=model.regions,
                                macros=model.macros, catalog=model.aus)
        states[emotion] = resolve(actions, regions=model.regions, homes=homes,
                                  pivots=pivots).displacement
    names = list(states)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert np.abs(states[a] - states[b]).max() > 1.5, (a, b)


def test_sad_faces_move_less_and_slower_frightened_ones_faster():
    sad = say(text=JULIA, emotion="sadness")[1]
    fear = say(text=JULIA, emotion="fear")[1]
    onset = lambda s: np.mean([e.apex - e.start for e in s.events
                               if e.source.startswith("rule:emotion") and not e.keyframes])
    assert onset(sad) > onset(fear)
    sizes = lambda s: max((e.intensity for e in s.events if e.source == "rule:brows:accent"),
                          default=0.0)
    assert sizes(sad) < sizes(fear)


def _textgrid(tmp_path, utterance, end=None):
    from praatio import textgrid
    grid = textgrid.Textgrid()
    duration = end or utterance.duration
    words = [(w.start, w.end, w.text) for w in utterance.words]
    arpabet = {"dZ": "JH", "u:": "UW1", "l": "L", "i": "IY0", "@": "AH0", "p": "P", "r": "R",
               "I": "IH0", "f": "F", "3:": "ER1", "z": "Z", "0": "AA1", "k": "K", "O@": "AO0",
               "n": "N"}
    phones = [(p.start, p.end, arpabet.get(p.symbol, "AH0")) for p in utterance.phones
              if p.word >= 0]
    grid.addTier(textgrid.IntervalTier("words", words, 0, duration))
    grid.addTier(textgrid.IntervalTier("phones", phones, 0, duration))
    path = tmp_path / "x.TextGrid"
    grid.save(str(path), format="long_textgrid", includeBlankSpaces=True)
    return path


def test_a_recording_with_its_textgrid(tmp_path):
    spoken = from_text(JULIA)
    write_wav(tmp_path / "x.wav", spoken)
    grid = _textgrid(tmp_path, spoken)
    utterance = from_recording(tmp_path / "x.wav", grid)
    assert [w.text for w in utterance.words] == ["Julia", "prefers", "popcorn"]
    assert [p.symbol for p in utterance.phones].count("P") == 3
    script = script_for(utterance)
    times = np.arange(0, utterance.duration, 0.002)
    press = _values(script, times)(24)
    for p in [p for p in utterance.phones if p.symbol == "P"]:
        assert press[(times > p.start - 0.03) & (times < p.start - 0.005)].min() > 0.3


def test_say_makes_an_mp4_with_the_speech_in_sync(tmp_path, capsys):
    from structface.exchange.video import probe
    out = tmp_path / "julia.mp4"
    code = main(["say", JULIA, "--emotion", "happiness", "--rate", "slow", "-o", str(out),
                 "--script-out", str(tmp_path / "s.json"), "--face", "head-400",
                 "--size", "96x96", "--fps", "20", "-q"])
    _, err = capsys.readouterr()
    assert code == 0, err
    info = probe(out)
    script = json.loads((tmp_path / "s.json").read_text())
    assert info["audio"]
    assert info["frames"] == int(round(script["duration"] * 20))
    import subprocess, imageio_ffmpeg
    done = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-i", str(out), "-map", "0:a",
                           "-f", "null", "-"], capture_output=True, text=True)
    stamp = [l for l in done.stderr.splitlines() if "time=" in l][-1]
    clock = stamp.split("time=")[1].split()[0]
    h, m, s = clock.split(":")
    audio_seconds = int(h) * 3600 + int(m) * 60 + float(s)
    assert abs(audio_seconds - script["duration"]) < 0.1


def test_say_from_a_recording(tmp_path, capsys):
    spoken = from_text(JULIA)
    write_wav(tmp_path / "x.wav", spoken)
    grid = _textgrid(tmp_path, spoken)
    out = tmp_path / "x.mp4"
    code = main(["say", "--audio", str(tmp_path / "x.wav"), "--textgrid", str(grid), "-o",
                 str(out), "--face", "head-400", "--size", "64x64", "--fps", "10", "-q"])
    _, err = capsys.readouterr()
    assert code == 0, err
    from structface.exchange.video import probe
    assert probe(out)["audio"]


def _eight_bit(path):
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(1)
        out.setframerate(8000)
        out.writeframes(bytes(8000))


@pytest.mark.parametrize("case,fragment", [
    ("empty", "no text"),
    ("emotion", "unknown emotion"),
    ("rate", "the rate is slow"),
    ("long-grid", "the audio lasts"),
    ("eight-bit", "16-bit"),
    ("garbage", "unsupported audio"),
    ("no-grid", "needs its textgrid"),
])
def test_say_refuses_bad_input(tmp_path, capsys, case, fragment):
    out = tmp_path / "o.mp4"
    args = {"empty": ["say", "  ", "-o", str(out)],
            "emotion": ["say", JULIA, "--emotion", "boredom", "-o", str(out)],
            "rate": ["say", JULIA, "--rate", "ludicrous", "-o", str(out)]}.get(case)
    if args is None:
        spoken = from_text(JULIA)
        wav = tmp_path / "x.wav"
        write_wav(wav, spoken)
        grid = _textgrid(tmp_path, spoken)
        if case == "long-grid":
            grid = _textgrid(tmp_path, spoken, end=spoken.duration + 3.0)
        if case == "eight-bit":
            _eight_bit(wav)
        if case == "garbage":
            wav.write_bytes(b"RIFF nonsense")
        args = ["say", "--audio", str(wav), "-o", str(out)]
        if case != "no-grid":
            args += ["--textgrid", str(grid)]
    code = main(args + ["--face", "head-400", "-q"])
    _, err = capsys.readouterr()
    assert code == EXIT_INPUT and fragment in err and "Traceback" not in err
    assert not out.exists()


def test_a_recording_aligned_to_its_transcript():
    from structface.speech.align import align
    text = "Julia prefers popcorn, but her brother likes peanuts."
    recorded = from_text(text, rate=120, pitch=35, pitch_range=70)   # another voice, slower
    phones, words = align(text, recorded.audio, recorded.rate)
    assert [w.text for w in words] == [w.text for w in recorded.words]
    for true, found in zip(recorded.words, words):
        assert abs(true.start - found.start) < 0.06
    errors = [abs(a.start - b.start) for a, b in zip(recorded.phones, phones)]
    assert np.median(errors) < 0.03


def test_say_with_a_transcript(tmp_path, capsys):
    write_wav(tmp_path / "x.wav", from_text(JULIA, rate=130))
    code = main(["say", "--audio", str(tmp_path / "x.wav"), "--transcript", JULIA, "-o",
                 str(tmp_path / "x.json"), "-q"])
    _, err = capsys.readouterr()
    assert code == 0, err
    script = json.loads((tmp_path / "x.json").read_text())
    assert [w["text"] for w in script["words"]] == ["Julia", "prefers", "popcorn"]


def test_emotion_blends_mix_the_tables():
    from structface.model.tables import tables
    blend = tables().emotion("happiness:0.5+surprise:0.5")
    happy, surprised = tables().emotion("happiness"), tables().emotion("surprise")
    assert blend["aus"][12] == pytest.approx(0.5 * happy["aus"][12])
    assert blend["aus"][1] == pytest.approx(0.5 * surprised["aus"][1])
    assert blend["speed"] == pytest.approx(0.5 * (happy["speed"] + surprised["speed"]))
    weak = tables().emotion("sadness:0.4")
    assert weak["aus"][15] == pytest.approx(0.4 * tables().emotion("sadness")["aus"][15])
    with pytest.raises(StructfaceError, match="unknown emotion"):
        tables().emotion("happiness:0.5+boredom:0.5")
    with pytest.raises(StructfaceError, match="weight"):
        tables().emotion("happiness:2")


MFA = __import__("pathlib").Path(__file__).parent / "fixtures" / "mfa"


def _wav_for(path, seconds, rate=16000):
    """A quiet 16-bit recording of the TextGrid's length (the speech's sound does not shape
    the lips; its phones do)."""
    rng = np.random.default_rng(0)
    samples = (rng.normal(scale=300, size=int(seconds * rate))).astype("<i2")
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(samples.tobytes())
    return path


def _said(tmp_path, capsys, grid, seconds, *extra):
    wav = _wav_for(tmp_path / f"{grid.stem}.wav", seconds)
    out = tmp_path / f"{grid.stem}.json"
    code = main(["say", "--audio", str(wav), "--textgrid", str(grid), "-o", str(out), *extra])
    err = capsys.readouterr().err
    assert code == 0, err
    from structface import exchange
    from structface.model.load import load_model
    return exchange.read(out, "script", catalog=load_model().aus), err


def _phones_of(grid):
    from praatio import textgrid
    tier = textgrid.openTextgrid(str(grid), includeEmptyIntervals=True).getTier("phones")
    return [(float(a), float(b), label) for a, b, label in tier.entries]


def test_an_mfa_ipa_and_arpabet_textgrid_of_one_sentence_move_the_mouth_alike(tmp_path, capsys):
    """MFA's english_mfa alignment of "montreal forced aligner" (IPA) and the same intervals in
    english_us_arpa's ARPAbet: the jaw and lips follow the same curves (IPA vowels once fell
    back to a consonant and hardly opened the jaw)."""
    ipa, _ = _said(tmp_path, capsys, MFA / "mfa_michael.TextGrid", 1.4)
    arpa, _ = _said(tmp_path, capsys, MFA / "mfa_michael_arpabet.TextGrid", 1.4)
    times = np.arange(0.0, min(ipa.duration, arpa.duration), 0.01)
    a, b = _values(ipa, times), _values(arpa, times)
    # within the 15% that ARPAbet's stress digits add to its stressed vowels (IPA has none)
    for au in (25, 26, 18, 22, 20, 24):
        assert np.abs(a(au) - b(au)).max() < 0.12, au
    assert a(26).max() > 0.4                      # the vowels open the jaw


def test_arpabet_s_and_z_do_not_pout_and_silences_rest(tmp_path, capsys):
    """A real MFA english_us_arpa alignment: S and Z are the sibilant, not espeak's S (sh);
    sil, sp and empty intervals close the lips (upper-casing once moved them out of the
    silence table, so the mouth hung open in pauses)."""
    grid = MFA / "acoustic_corpus.TextGrid"
    script, err = _said(tmp_path, capsys, grid, 26.8)
    assert "warning" not in err
    phones = _phones_of(grid)
    # the script begins with the lead-in: the recording's times are audio_offset later there
    values = _values(script, np.array([(a + b) / 2 for a, b, _ in phones]) + script.audio_offset)
    pout = np.maximum(values(22), values(18))
    vowels = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH",
              "UW"}
    rounded = {"UW", "UH", "OW", "AO", "OY", "W", "R", "ER", "SH", "ZH", "CH", "JH"}
    bare = [label.rstrip("012") for _, _, label in phones]

    def next_vowel(i):
        for label in bare[i + 1:]:
            if label.lower() in ("", "sil", "sp", "spn"):
                return None
            if label in vowels:
                return label
        return None

    checked = 0
    for i, label in enumerate(bare):
        # an s or z between unrounded neighbours, before an unrounded vowel (s takes the
        # rounding of the vowel it leads into: "so" pouts, "see" must not)
        if label in ("S", "Z") and not rounded & {bare[i - 1], bare[min(i + 1, len(bare) - 1)],
                                                  next_vowel(i)}:
            assert pout[i] < 0.2, (label, phones[i], pout[i])     # sh pouts 0.4
            checked += 1
    assert checked >= 8
    open_mouth = np.maximum(values(25), values(26))
    pauses = [i for i, (a, b, label) in enumerate(phones)
              if label.lower() in ("", "sil", "sp", "spn") and b - a > 0.3]
    assert len(pauses) >= 3
    for i in pauses:
        assert open_mouth[i] < 0.05, phones[i]


@pytest.mark.parametrize("labels,expected", [
    (["HH", "AH0", "L", "OW1", "sil"], "arpabet"),
    (["HH", "AH", "L", "OW"], "arpabet"),
    (["h", "ə", "l", "oʊ", ""], "ipa"),
    (["h", "@", "l", "oU", "{", "r\\"], "xsampa"),
    (["h", "@", "l", "oU", "a#", "aI@"], "espeak"),
])
def test_the_phone_set_of_a_textgrid_is_detected(labels, expected):
    from structface.model.tables import tables
    assert tables().detect_phoneset(labels) == expected


def test_each_phone_set_has_its_own_table():
    from structface.model.tables import normalise, tables
    t = tables()
    assert t.cluster_of(normalise("S", "arpabet"), "arpabet").name == "sibilant"
    assert t.cluster_of("S", "espeak").name == "postalveolar"
    assert t.cluster_of("S", "xsampa").name == "postalveolar"
    assert t.cluster_of(normalise("T", "arpabet"), "arpabet").name == "alveolar"
    assert t.cluster_of("T", "espeak").name == "dental"
    assert t.cluster_of(normalise("tʰ", "ipa"), "ipa").name == "alveolar"
    assert t.cluster_of(normalise("ɑː", "ipa"), "ipa").name == "open-vowel"
    for label in ("", "sil", "SIL", "sp", "spn", "<eps>", '""'):
        assert t.is_silence(label), label


def test_an_unknown_phone_is_warned_about_once_naming_it_and_the_file(tmp_path, capsys):
    text = (MFA / "mfa_michael_arpabet.TextGrid").read_text(encoding="utf-8")
    grid = tmp_path / "odd.TextGrid"
    grid.write_text(text.replace('"AA2"', '"QQ1"').replace('"AO1"', '"QQ1"'), encoding="utf-8")
    _, err = _said(tmp_path, capsys, grid, 1.4)
    warnings = [line for line in err.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1
    assert "'QQ1'" in warnings[0] and "odd.TextGrid" in warnings[0]


def test_the_phone_set_can_be_named_and_a_wrong_name_is_refused(tmp_path, capsys):
    ipa, _ = _said(tmp_path, capsys, MFA / "mfa_michael.TextGrid", 1.4, "--phones", "ipa")
    assert ipa.events
    wav = _wav_for(tmp_path / "x.wav", 1.4)
    code = main(["say", "--audio", str(wav), "--textgrid", str(MFA / "mfa_michael.TextGrid"),
                 "--phones", "klingon", "-o", str(tmp_path / "x.json")])
    err = capsys.readouterr().err
    assert code == EXIT_INPUT and "the phone set is arpabet, ipa, xsampa, espeak" in err
    assert not (tmp_path / "x.json").exists()


@pytest.mark.parametrize("emotion", ["neutral", "happiness", "sadness"])
def test_a_say_video_starts_and_ends_at_rest(tmp_path, capsys, model, emotion):
    """The first frame once had the lips apart (AU25 at 0.4) and the phrase-end blink fell
    after the clip's end; now a lead-in and a tail (--pad, 0.8 s) frame the utterance."""
    from structface.animate.animation import animate
    from structface import exchange
    from structface.exchange.video import probe
    from structface.geometry.builtin import get_face
    out = tmp_path / "j.mp4"
    code = main(["say", JULIA, "--emotion", emotion, "-o", str(out), "--script-out",
                 str(tmp_path / "j.json"), "--face", "head-1200", "--size", "64x64", "-q"])
    assert code == 0, capsys.readouterr().err
    script = exchange.read(tmp_path / "j.json", "script", catalog=model.aus)
    frames = probe(out)["frames"]
    ends = np.array([0.0, (frames - 1) / 30.0])
    for channel, curve in script.values(ends).items():
        assert curve.max() <= 0.05, (channel, curve)
    words = script.meta["words"]
    assert words[0]["start"] >= 0.75 and script.duration - words[-1]["end"] >= 0.75
    blink = [e for e in script.events if e.source == "rule:blink:phrase-end"]
    assert blink and blink[0].end < script.duration
    face = get_face("head-1200", model)
    animation = animate(script, model=model, face=face, fps=30)
    rest = face.mesh.vertices
    landmarks = face.mesh.landmarks
    upper = [landmarks["left-inner-upper-lip"], landmarks["right-inner-upper-lip"]]
    lower = [landmarks["left-inner-lower-lip"], landmarks["right-inner-lower-lip"]]
    jaw = animation.keyframes.names.index("jaw")
    for index in (0, animation.frames - 1):
        frame = animation.span(index, index + 1).vertices[0]
        gap = frame[upper, 1] - frame[lower, 1]
        assert np.allclose(gap, rest[upper, 1] - rest[lower, 1], atol=0.2), (index, gap)
    for row in (0, -1):
        assert np.abs(animation.keyframes.arrays["rotation"][row, jaw]).max() < 0.05


def test_a_recording_is_padded_in_sync_and_the_pad_is_checked(tmp_path, capsys):
    grid = MFA / "mfa_michael.TextGrid"
    script, _ = _said(tmp_path, capsys, grid, 1.4, "--pad", "0.5")
    assert script.duration == pytest.approx(1.4 + 1.0, abs=0.01)
    assert script.audio_offset == pytest.approx(0.5)
    first = min(w["start"] for w in script.meta["words"])
    assert first == pytest.approx(0.5, abs=0.01)             # "montreal" began at 0.0
    wav = _wav_for(tmp_path / "p.wav", 1.4)
    for bad in ("-1", "nan", "60"):
        code = main(["say", "--audio", str(wav), "--textgrid", str(grid), "--pad", bad,
                     "-o", str(tmp_path / "p.json")])
        assert code == EXIT_INPUT and "the pad is seconds from 0 to 10" in capsys.readouterr().err
