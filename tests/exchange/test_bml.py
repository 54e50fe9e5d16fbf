"""BML (exchange.bml)."""

import numpy as np
import pytest

from structface import exchange
from structface.errors import StructfaceError

from conftest import growth


def test_bml_face_facs(tmp_path, model):
    (tmp_path / "b.xml").write_text(
        '<bml id="b1" xmlns="http://www.bml-initiative.org/bml/bml-1.0">'
        '<faceFacs id="f1" au="12" side="LEFT" amount="0.6" start="0.2" attackPeak="0.6" '
        'relax="1.8" end="2.4"/><faceFacs id="f2" au="1" start="0" end="1"/></bml>')
    script = exchange.read(tmp_path / "b.xml", "script", catalog=model.aus)
    assert [(e.au, e.side, e.intensity) for e in script.events] == [(12, "L", 0.6), (1, None, 1.0)]
    assert script.events[0].apex == 0.6 and script.events[0].source == "bml:f1"
    (tmp_path / "bad.xml").write_text("<bml><faceFacs au='12' end='x'/></bml>")
    with pytest.raises(StructfaceError, match="must be seconds or a sync reference"):
        exchange.read(tmp_path / "bad.xml", "script", catalog=model.aus)


def test_reading_bml_is_linear_in_its_events(tmp_path, model):
    def made(events):
        body = "".join(f'<faceFacs id="f{i}" au="12" start="{i * 0.1:.2f}" '
                       f'end="{i * 0.1 + 0.08:.2f}"/>\n' for i in range(events))
        path = tmp_path / f"b{events}.bml"
        path.write_text('<bml id="b" xmlns="http://www.bml-initiative.org/bml/bml-1.0">\n'
                        f"{body}</bml>\n")
        return path
    assert growth(lambda p: exchange.read(p, "script", catalog=model.aus), made, 1500) < 8


# --- real files from the agent platforms (tests/fixtures/SOURCES.md) -----------------------

import warnings
from pathlib import Path

from structface import api

BML = Path(__file__).resolve().parents[1] / "fixtures" / "bml"


def _bml(name, model):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sound, script = api.bml(BML / name, model=model)
    return sound, script, [str(w.message) for w in caught]


def _by(script, source):
    return [e for e in script.events if e.source == f"bml:{source}"]


def test_greta_backchannel_nods_when_the_file_says(model):
    sound, script, notes = _bml("greta_nod.xml", model)
    (nod,) = _by(script, "Nod_Middle")
    assert sound is None and not notes
    assert (nod.au, nod.start, nod.apex, nod.end) == (54, 0.0, 0.25, 0.5)   # start 0, end 0.5


def test_smartbody_tutorial_nods_and_says_what_it_leaves_out(model):
    sound, script, notes = _bml("smartbody_tutorial5.xml", model)
    (nod,) = _by(script, "head3")
    assert nod.au == 54 and nod.start == 0.0 and nod.end > nod.start
    assert any("not face behaviours, skipped: animation, body" in n for n in notes)
    assert any("gaze target 'obj1'" in n for n in notes)


def test_asap_smile_starts_half_a_second_before_its_word_and_outlasts_the_speech(model):
    sound, script, notes = _bml("asap_soundhappy.xml", model)
    smile = _by(script, "smile1")
    assert sorted(e.au for e in smile) == [6, 12] and all(e.intensity == 0.8 for e in smile)
    words = script.meta.get("speeches")
    assert words == {"speech1": 0.0} and sound is not None
    speech_end = len(sound.audio) / sound.rate
    assert smile[0].end == pytest.approx(speech_end, abs=0.05)     # speech1:end + 0.3
    # "happy" is the third word: the smile begins 0.5 s before it, after the speech starts
    lips = [e for e in script.events if not e.source.startswith("bml:")]
    assert lips and 0.0 <= smile[0].start < 0.5
    assert not notes


def test_asap_summer_school_times_every_face_and_head_behaviour_at_its_words(model):
    sound, script, notes = _bml("asap_bml1.xml", model)
    brows = {e.source: e for e in script.events if e.au == 1 and e.source.startswith("bml:f")}
    assert set(brows) == {"bml:f1", "bml:f2", "bml:f4"}
    assert brows["bml:f1"].start < brows["bml:f2"].start < brows["bml:f4"].start
    assert all(e.intensity == 0.8 and e.end > e.start for e in brows.values())
    (tilt,) = _by(script, "h1")
    assert tilt.au == 55 and tilt.intensity == pytest.approx(0.1)
    # the nod starts 0.5 s before "state-of-the-art", whose brow raise starts with the word
    (nod,) = _by(script, "h3")
    assert nod.au == 54 and nod.start == pytest.approx(brows["bml:f1"].start - 0.5, abs=1e-6)
    gazes = _by(script, "gaze1") + _by(script, "g2") + _by(script, "g3")
    assert [e.au for e in gazes] == [62, 62, 62] and gazes[0].intensity == pytest.approx(0.75)
    assert gazes[0].end <= gazes[1].start + 1e-6                    # each holds until the next
    assert any("gesture x8" in n for n in notes)
    assert script.duration == pytest.approx(len(sound.audio) / sound.rate, abs=0.05)


def test_greta_speech_is_spoken_with_its_annotations_listed(model):
    sound, script, notes = _bml("greta_welcome.xml", model)
    assert sound is not None and len(sound.audio) / sound.rate > 2.0
    assert any(e.au in (25, 26) for e in script.events)             # the lips move
    assert any("read but not realised" in n and "pitchaccent" in n for n in notes)


def test_a_reference_to_a_missing_behaviour_names_the_file_and_line(tmp_path, model):
    path = tmp_path / "b.xml"
    path.write_text('<bml id="b">\n<faceLexeme id="f" lexeme="RAISE_BROWS"\n'
                    ' start="nobody:start"/>\n</bml>\n')
    with pytest.raises(StructfaceError, match="nobody") as caught:
        api.bml(path, model=model)
    assert caught.value.line == 2 and caught.value.source == str(path)


def test_the_command_line_animates_a_bml_file_that_speaks(tmp_path, model):
    import json

    from structface.cli import main
    out = tmp_path / "happy.json"
    assert main(["animate", str(BML / "asap_soundhappy.xml"), "-o", str(out), "-q"]) == 0
    events = json.loads(out.read_text())["events"]
    assert {e["au"] for e in events if e["source"] == "bml:smile1"} == {6, 12}


def test_a_bml_file_s_speech_is_the_mp4_s_sound_track(tmp_path):
    from structface.cli import main
    from structface.exchange.video import probe
    out = tmp_path / "happy.mp4"
    assert main(["animate", str(BML / "asap_soundhappy.xml"), "-o", str(out), "--size",
                 "64x64", "--face", "head-400", "-q"]) == 0
    info = probe(out)
    assert info["audio"] and info["frames"] == round(1.27 * 30)


def test_a_bml_speech_given_as_a_recording_puts_its_marks_on_the_recording_s_words(tmp_path):
    """A speech's text aligned to MFA's real recording of it: the brow raise at the mark
    before "forced" starts where the Montreal Forced Aligner's TextGrid puts that word
    (0.55 s), the lips move within the recording, and the MP4's sound is the recording."""
    import json

    from structface.cli import main
    from structface.exchange.video import probe
    from structface.exchange.wav import read_wav

    from conftest import MFA
    path = tmp_path / "michael.bml"
    path.write_text('<bml id="b" xmlns="http://www.bml-initiative.org/bml/bml-1.0">\n'
                    '<speech id="s1"><text>montreal <sync id="f"/>forced aligner</text></speech>\n'
                    '<faceLexeme id="brows" lexeme="RAISE_BROWS" start="s1:f" '
                    'end="s1:end"/>\n</bml>\n')
    out = tmp_path / "m.json"
    recording = MFA / "mfa_michael.flac"
    assert main(["animate", str(path), "--audio", str(recording), "-o", str(out), "-q"]) == 0
    events = json.loads(out.read_text())["events"]
    (brow,) = [e for e in events if e["source"] == "bml:brows" and e["au"] == 1]
    assert brow["start"] == pytest.approx(0.55, abs=0.08)
    samples, rate = read_wav(recording)
    assert brow["end"] == pytest.approx(len(samples) / rate, abs=0.05)
    lips = [e.get("end") or e["keyframes"][-1][0] for e in events if e["au"] in (25, 26)]
    assert lips and max(lips) <= len(samples) / rate + 0.4
    video = tmp_path / "m.mp4"
    assert main(["animate", str(path), "--audio", str(recording), "-o", str(video), "--size",
                 "64x64", "--face", "head-400", "-q"]) == 0
    assert probe(video)["audio"]


def test_a_recording_stands_for_one_speech_only(tmp_path, capsys):
    from structface.cli import main

    from conftest import MFA
    path = tmp_path / "two.bml"
    path.write_text('<bml id="b"><speech id="a"><text>one</text></speech>'
                    '<speech id="c" start="a:end"><text>two</text></speech></bml>')
    assert main(["animate", str(path), "--audio", str(MFA / "mfa_michael.flac"), "-o",
                 str(tmp_path / "x.json")]) == 1
    assert "this file has 2 (a, c): give each as ID=FILE" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()


TWO_SPEECHES = ('<bml id="b" xmlns="http://www.bml-initiative.org/bml/bml-1.0">\n'
                '<speech id="s1"><text>montreal forced aligner</text></speech>\n'
                '<speech id="s2" start="s1:end+0.5"><text>montreal <sync id="f"/>forced '
                'aligner</text></speech>\n'
                '<faceLexeme id="brows" lexeme="RAISE_BROWS" start="s2:f" end="s2:end"/>\n'
                '</bml>\n')


def test_each_speech_of_a_bml_file_takes_its_own_recording(tmp_path):
    """Two speeches, each given MFA's real recording (`--audio s1=... --audio s2=...`): the
    second starts half a second after the first recording ends, the brow raise at its mark
    lands where MFA's TextGrid puts "forced" in it (0.55 s in), and the MP4's sound holds both
    recordings, one after the other."""
    import json

    from structface.cli import main
    from structface.exchange.video import probe
    from structface.exchange.wav import read_wav

    from conftest import MFA
    path = tmp_path / "two.bml"
    path.write_text(TWO_SPEECHES)
    recording = MFA / "mfa_michael.flac"
    length = len(read_wav(recording)[0]) / read_wav(recording)[1]
    out = tmp_path / "two.json"
    given = ["--audio", f"s1={recording}", "--audio", f"s2={recording}"]
    assert main(["animate", str(path), *given, "-o", str(out), "-q"]) == 0
    events = json.loads(out.read_text())["events"]
    (brow,) = [e for e in events if e["source"] == "bml:brows" and e["au"] == 1]
    second = length + 0.5
    assert brow["start"] == pytest.approx(second + 0.55, abs=0.08)
    assert brow["end"] == pytest.approx(second + length, abs=0.05)
    video = tmp_path / "two.mp4"
    assert main(["animate", str(path), *given, "-o", str(video), "--size", "64x64", "--face",
                 "head-400", "-q"]) == 0
    assert probe(video)["audio"]
    sound, _ = api.bml(path, audio={"s1": recording, "s2": recording})
    samples, rate = read_wav(recording)
    at = int(round(second * sound.rate))
    assert sound.rate == rate
    assert np.array_equal(sound.audio[:len(samples)], samples)
    assert np.array_equal(sound.audio[at:at + len(samples)], samples)


def test_a_recording_only_for_some_speeches_leaves_the_rest_synthesised(tmp_path):
    from conftest import MFA
    path = tmp_path / "two.bml"
    path.write_text(TWO_SPEECHES)
    sound, script = api.bml(path, audio={"s2": MFA / "mfa_michael.flac"})
    assert sound.rate == 22050          # espeak-ng's rate, the higher: the FLAC is 16 kHz
    assert script.duration > 2.0


@pytest.mark.parametrize("given,fragment", [
    (["s3=x.wav"], "names a speech the file does not have (it has s1, s2) (got 's3')"),
    (["s1=a.wav", "s1=b.wav"], "a speech is given two recordings"),
    (["s1="], "given as --audio ID=FILE"),
    (["s1=missing.wav"], "audio file not found"),
])
def test_bad_speech_recordings_are_refused(given, fragment, tmp_path, capsys):
    from structface.cli import main
    path = tmp_path / "two.bml"
    path.write_text(TWO_SPEECHES)
    args = [a for g in given for a in ("--audio", g)]
    assert main(["animate", str(path), *args, "-o", str(tmp_path / "x.json")]) == 1
    assert fragment in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()


def test_several_audio_files_for_a_script_are_refused(tmp_path, capsys):
    from structface.cli import main
    code = main(["animate", "examples/smile-and-blink.json", "--audio", "a.wav", "--audio",
                 "b.wav", "-o", str(tmp_path / "x.mp4")])
    assert code == 1 and "one --audio goes with a script" in capsys.readouterr().err
