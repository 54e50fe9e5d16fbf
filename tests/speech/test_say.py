"""Speech to a talking face end to end (api.say, the say command)."""

import json
import wave

import numpy as np
import pytest

from structface.cli import EXIT_INPUT, main
from structface.exchange.wav import write_wav
from structface.speech.front import from_text

from conftest import MFA, quiet_wav, said_from_textgrid, textgrid_of

JULIA = "Julia prefers popcorn."


def _silent_100hz(path):
    with wave.open(str(path), "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(100)
        out.writeframes(bytes(400))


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
    import subprocess

    import imageio_ffmpeg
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
    grid = textgrid_of(tmp_path, spoken)
    out = tmp_path / "x.mp4"
    code = main(["say", "--audio", str(tmp_path / "x.wav"), "--textgrid", str(grid), "-o",
                 str(out), "--face", "head-400", "--size", "64x64", "--fps", "10", "-q"])
    _, err = capsys.readouterr()
    assert code == 0, err
    from structface.exchange.video import probe
    assert probe(out)["audio"]


@pytest.mark.parametrize("case,fragment", [
    ("empty", "no text"),
    ("emotion", "unknown emotion"),
    ("rate", "the rate is slow"),
    ("long-grid", "the audio lasts"),
    ("too-slow", "a sample rate of 100 Hz"),
    ("garbage", "structface reads WAV (8-32 bit integer or float), FLAC, OGG/Vorbis, MP3"),
    ("nothing-voiced", "no words to speak"),        # Praat's pitch analysis raised on 8 ms
    ("negative-seed", "the seed is a whole number"),
])
def test_say_refuses_bad_input(tmp_path, capsys, case, fragment):
    out = tmp_path / "o.mp4"
    args = {"empty": ["say", "  ", "-o", str(out)],
            "emotion": ["say", JULIA, "--emotion", "boredom", "-o", str(out)],
            "rate": ["say", JULIA, "--rate", "ludicrous", "-o", str(out)],
            "nothing-voiced": ["say", "[[[[[[", "-o", str(out)],
            "negative-seed": ["say", JULIA, "--seed", "-1", "-o", str(out)]}.get(case)
    if args is None:
        spoken = from_text(JULIA)
        wav = tmp_path / "x.wav"
        write_wav(wav, spoken)
        grid = textgrid_of(tmp_path, spoken)
        if case == "long-grid":
            grid = textgrid_of(tmp_path, spoken, end=spoken.duration + 3.0)
        if case == "too-slow":
            _silent_100hz(wav)
        if case == "garbage":
            wav.write_bytes(b"RIFF nonsense")
        args = ["say", "--audio", str(wav), "-o", str(out)]
        args += ["--textgrid", str(grid)]
    code = main(args + ["--face", "head-400", "-q"])
    _, err = capsys.readouterr()
    assert code == EXIT_INPUT and fragment in err and "Traceback" not in err
    assert not out.exists()


def test_say_with_a_transcript(tmp_path, capsys):
    write_wav(tmp_path / "x.wav", from_text(JULIA, rate=130))
    code = main(["say", "--audio", str(tmp_path / "x.wav"), "--transcript", JULIA, "-o",
                 str(tmp_path / "x.json"), "-q"])
    _, err = capsys.readouterr()
    assert code == 0, err
    script = json.loads((tmp_path / "x.json").read_text())
    assert [w["text"] for w in script["words"]] == ["Julia", "prefers", "popcorn"]


@pytest.mark.parametrize("emotion", ["neutral", "happiness", "sadness"])
def test_a_say_video_starts_and_ends_at_rest(tmp_path, capsys, model, emotion):
    """The first frame once had the lips apart (AU25 at 0.4) and the phrase-end blink fell
    after the clip's end; now a lead-in and a tail (--pad, 0.8 s) frame the utterance."""
    from structface import exchange
    from structface.animate.animation import animate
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
    script, _ = said_from_textgrid(tmp_path, capsys, grid, 1.4, "--pad", "0.5")
    assert script.duration == pytest.approx(1.4 + 1.0, abs=0.01)
    assert script.audio_offset == pytest.approx(0.5)
    first = min(w["start"] for w in script.meta["words"])
    assert first == pytest.approx(0.5, abs=0.01)             # "montreal" began at 0.0
    wav = quiet_wav(tmp_path / "p.wav", 1.4)
    for bad in ("-1", "nan", "60"):
        code = main(["say", "--audio", str(wav), "--textgrid", str(grid), "--pad", bad,
                     "-o", str(tmp_path / "p.json")])
        assert code == EXIT_INPUT and "the pad is seconds from 0 to 10" in capsys.readouterr().err


@pytest.mark.parametrize("suffix,subtype,channels", [
    (".flac", "PCM_24", 2), (".wav", "PCM_24", 1), (".wav", "FLOAT", 2), (".ogg", "VORBIS", 1),
    (".mp3", "MPEG_LAYER_III", 1), (".wav", "PCM_U8", 1)])
def test_say_takes_the_audio_a_user_has(tmp_path, capsys, suffix, subtype, channels):
    """The recording as FLAC, 24-bit, float, stereo, OGG, MP3 or 8-bit gives the script the
    16-bit mono WAV gives: the same words at the same times (lossless formats: the same
    script, every event)."""
    import soundfile

    spoken = from_text(JULIA)
    grid = textgrid_of(tmp_path, spoken)
    reference = tmp_path / "speech.wav"
    write_wav(reference, spoken)
    samples = spoken.audio.astype(np.float64) / 32768.0
    other = tmp_path / f"speech-{subtype}{suffix}"
    soundfile.write(str(other), np.column_stack([samples] * channels), spoken.rate,
                    subtype=subtype)
    scripts = []
    for audio in (reference, other):
        out = tmp_path / f"{audio.stem}.json"
        assert main(["say", "--audio", str(audio), "--textgrid", str(grid), "-o", str(out),
                     "-q"]) == 0, capsys.readouterr().err
        scripts.append(json.loads(out.read_text()))
    words = [[(w["text"], w["start"]) for w in s["words"]] for s in scripts]
    assert words[0] == words[1]
    if subtype in ("PCM_24", "FLOAT"):
        assert scripts[0]["events"] == scripts[1]["events"]


@pytest.mark.parametrize("voice,text", [
    ("de", "Guten Morgen, wie geht es dir? Schön, dass du da bist."),
    ("fr", "Bonjour, je m'appelle Marie et j'adore les pommes."),
    ("es", "Hola, ¿cómo estás? Me llamo Pedro."),
    ("it", "Buongiorno, come stai oggi?"),
    ("pt", "Olá, tudo bem com você?"),
    ("nl", "Goedemorgen, hoe gaat het met je?"),
    ("ru", "Привет, как дела?"),
    ("cmn", "你好，我叫小明。"),
])
def test_every_voice_s_phones_shape_the_lips(voice, text, model):
    """Another language's phones come as IPA and are shaped through the IPA table: none falls
    to the unknown cluster, and the vowels are found as vowels (the accent and look-ahead
    rules need them)."""
    import warnings

    from structface.speech.front import from_text
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spoken = from_text(text, voice=voice, tables=model.tables)
    assert not [str(w.message) for w in caught if "not in the" in str(w.message)]
    t = model.tables
    clusters = [t.cluster_of(p.symbol, p.phoneset) for p in spoken.phones]
    assert {p.phoneset for p in spoken.phones} == {"ipa"}
    assert sum(c.vowel for c in clusters) >= 3 and spoken.words


@pytest.mark.parametrize("voice", ["en-gb", "en-gb-scotland", "en-029", "en-us-nyc"])
def test_every_english_voice_s_phones_are_in_the_espeak_table(voice, model):
    """English voices' phones come as espeak-ng's mnemonics: en-gb's "aa" (father), the
    Scottish "IR" (thirty) and the Caribbean dental "t[" fell to the unknown cluster."""
    import warnings

    from structface.speech.front import from_text
    text = "Father rather bathed at half past nine; thirty-three new shoes, sure of the hour."
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spoken = from_text(text, voice=voice, tables=model.tables)
    assert not [str(w.message) for w in caught if "not in the" in str(w.message)]
    assert {p.phoneset for p in spoken.phones} == {"espeak"}


def test_text_a_voice_cannot_read_is_left_out_with_one_warning(tmp_path, capsys):
    out = tmp_path / "o.json"
    assert main(["say", "Hello 你好 world", "-o", str(out), "-q"]) == 0
    err = capsys.readouterr().err
    assert err.count("warning:") == 1 and "does not read 2 letters" in err and "你好" in err
    words = [w["text"] for w in json.loads(out.read_text())["words"]]
    assert words == ["Hello", "world"]                  # not "Chinese letter" twice


def test_the_voices_are_listed_and_an_unknown_one_is_refused(tmp_path, capsys):
    assert main(["voices"]) == 0
    listed = capsys.readouterr().out
    for name, language in (("de", "German"), ("fr-fr", "French"), ("es", "Spanish")):
        assert any(line.split()[0] == name and language in line for line in listed.splitlines())
    code = main(["say", "Hello", "--voice", "xx-none", "-o", str(tmp_path / "o.json")])
    assert code == EXIT_INPUT and "no such voice" in capsys.readouterr().err


def test_every_listed_voice_speaks_by_the_name_listed(capfd):
    """`voices` lists what `--voice` takes: espeak-ng itself finds en-gb, fr-fr and
    chr-US-Qaaa-x-west by none of those names (they were refused), and voices whose
    dictionary the wheel lacks (fo, kaa, xex) could only print "Can't read dictionary file"."""
    from structface.speech.espeak import synthesise, voices
    listed = [name for name, _, _ in voices()]
    assert {"en-gb", "fr-fr", "en-us", "de"} <= set(listed) and "fo" not in listed
    for name in listed:
        audio, _, _ = synthesise("a", voice=name)
        assert len(audio) > 0, name
    assert "dictionary" not in capfd.readouterr().err


def test_a_voice_takes_a_variant_after_a_plus(tmp_path, capsys):
    """`--voice en-us+f3`: espeak-ng's female variant of the voice, with the same words; an
    unknown variant is refused like an unknown voice."""
    from structface.speech.espeak import synthesise
    plain, _, _ = synthesise(JULIA, voice="en-us")
    female, _, _ = synthesise(JULIA, voice="en-us+f3")
    assert len(plain) != len(female) or not np.array_equal(plain, female)
    out = tmp_path / "o.json"
    assert main(["say", JULIA, "--voice", "en-us+f3", "-o", str(out), "-q"]) == 0
    assert [w["text"] for w in json.loads(out.read_text())["words"]] == \
        ["Julia", "prefers", "popcorn"]
    code = main(["say", JULIA, "--voice", "en-us+nobody", "-o", str(out)])
    assert code == EXIT_INPUT and "no such voice" in capsys.readouterr().err


def test_a_word_spoken_in_another_language_is_not_a_phone(tmp_path, capsys):
    """espeak-ng's French voice says "hello" in English, marking the switch "(en)": that
    marker is no phone, and nothing warns of it as one."""
    out = tmp_path / "o.json"
    assert main(["say", "hello there", "--voice", "fr-fr", "-o", str(out), "-q"]) == 0
    assert "warning" not in capsys.readouterr().err
    assert not any("(" in p["symbol"] for p in json.loads(out.read_text())["phones"])


def test_a_transcript_is_aligned_in_its_voice_s_language(tmp_path, capsys):
    """A German recording with its German transcript and `--voice de`: aligned with German
    phones (IPA), as the German voice speaks them, not English letter-to-sound of German."""
    text = "Guten Morgen, wie geht es dir?"
    spoken = from_text(text, voice="de")
    wav = tmp_path / "de.wav"
    write_wav(wav, spoken)
    out = tmp_path / "o.json"
    assert main(["say", "--audio", str(wav), "--transcript", text, "--voice", "de", "-o",
                 str(out), "--pad", "0", "-q"]) == 0, capsys.readouterr().err
    phones = json.loads(out.read_text())["phones"]
    assert [p["symbol"] for p in phones if p["symbol"] not in ("_", "_:", "_!", "||", "|")] == \
        [p.symbol for p in spoken.phones if p.symbol not in ("_", "_:", "_!", "||", "|")]


def test_say_lip_syncs_a_recording_alone(tmp_path, capsys):
    """No transcript, no TextGrid: the recording's phones are recognised (MFA's FLAC of
    "montreal forced aligner": its m is heard) and the lip rules shape them."""
    out = tmp_path / "o.json"
    assert main(["say", "--audio", str(MFA / "mfa_michael.flac"), "-o", str(out), "--pad", "0",
                 "-q"]) == 0, capsys.readouterr().err
    said = json.loads(out.read_text())
    assert said["words"] and said["phones"]
    heard = [p["symbol"] for p in said["phones"]]
    assert "M" in heard and any(e["source"].startswith("rule:lips") for e in said["events"])
