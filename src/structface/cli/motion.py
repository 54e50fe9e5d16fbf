"""The commands that move the face: `animate` (a script) and `say` (speech)."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from structface.cli import app, options
from structface.cli.options import (BackgroundOpt, BehaviourOpt, FaceLandmarksOpt, FaceOpt,
                                    QuietOpt, SizeOpt, ViewOpt, VisemesOpt)
from structface.errors import StructfaceError


@app.command()
@options.with_data_files
def animate(
    script: Path = typer.Argument(..., help="An AU script (.json), OpenFace CSV (.csv) or BML "
                                  "(.xml, .bml).", dir_okay=False),
    output: Path = typer.Option(..., "-o", "--output", help="out.mp4, out.glb, or a script "
                                "format (.json, .csv AU curves, .tsv and .rhubarb.json mouth "
                                "cues; `structface formats`), or a folder (a name without a "
                                "suffix) for frames (see --frames)."),
    fps: float = typer.Option(30.0, "--fps", help="Frames per second."),
    face: Optional[str] = FaceOpt,
    face_landmarks: Optional[Path] = FaceLandmarksOpt,
    frames_format: str = typer.Option("obj", "--frames", help="Frame files for a folder output: "
                                      "obj, ply, glb, gltf or png."),
    view: str = ViewOpt,
    size: str = SizeOpt,
    background: str = BackgroundOpt,
    audio: Optional[List[str]] = typer.Option(None, "--audio", help="Audio for the MP4 "
                                              "(default: the script's `audio`); for a BML "
                                              "file, a recording of its speech, or of each of "
                                              "its speeches as ID=FILE (again for each; the "
                                              "rest are synthesised): the lips and marks "
                                              "follow the recording's words."),
    on_lost: str = typer.Option("hold", "--on-lost", help="OpenFace frames the tracker lost "
                                "(success 0): hold the last tracked frame, or ease to neutral."),
    face_id: Optional[int] = typer.Option(None, "--face-id", help="The face of an OpenFace CSV "
                                          "of several (default: the one in the most frames)."),
    keep_time: bool = typer.Option(False, "--keep-time", help="Keep a tracker CSV's clock: the "
                                   "animation starts at 0, not at its first frame."),
    au_scale: float = typer.Option(5.0, "--au-scale", help="The top of an OpenFace CSV's AU "
                                   "intensity scale: 5 (OpenFace's) is E."),
    quiet: bool = QuietOpt,
    files: dict = None,                # the data-file options (options.with_data_files)
):
    """Animate an AU script: keyframes resolved by the region solve, smoothed, in-betweened.

    Examples:

      structface animate smile.json -o smile.mp4 --fps 30 --size 640x640

      structface animate smile.json -o smile.glb --face head-30000

      structface animate openface.csv -o frames/ --frames png
    """
    from structface import api, exchange
    from structface.atomic import check_folder_writable
    from structface.exchange.video import check_fps

    check_fps(fps)
    folder = not output.suffix
    if folder:
        kinds = [s[1:] for s in exchange.suffixes(("still", "mesh"))]
        if frames_format.lower() not in kinds:
            raise StructfaceError(f"--frames is {', '.join(kinds)}", value=frames_format)
        chosen = exchange.find(f"frame.{frames_format}", ("still", "mesh"))
        if output.exists() and (not output.is_dir() or any(output.iterdir())):
            raise StructfaceError("the output folder must be new or empty", source=str(output))
        if not output.parent.is_dir():
            raise StructfaceError("the output's parent folder does not exist",
                                  source=str(output.parent))
        check_folder_writable(output.parent)      # its frames are made in a sibling first
    else:
        chosen = exchange.output(output, ("animation", "script"))
    settings = options.render_settings(size, view, background, chosen) if chosen.renders else None
    model = options.data_model(**files)
    spoken_file = exchange.find(script, "script", mode="read").name == "bml"
    recordings = _speech_recordings(audio or [], spoken_file)
    sound, the_script = api.load_script(script, model=model, tracker={
        "on_lost": on_lost, "face_id": face_id, "keep_time": keep_time, "au_scale": au_scale},
        speech_audio=recordings if spoken_file else None)
    # a BML file's recordings are its speeches', each placed where it starts
    audio = None if spoken_file or not audio else Path(audio[0])
    if chosen.kind == "script":
        api.write(output, the_script, catalog=model.aus, fps=fps)
        options.done(output, quiet)
        return
    if audio is None and the_script.audio and chosen.sound:
        audio = (script.parent / the_script.audio)
    elif audio is None and sound is not None and chosen.sound:
        audio = sound                 # a BML file's speech
    animation = options.animated(the_script, face, face_landmarks, model, fps,
                                 rendering=settings is not None, video=chosen.sound,
                                 quiet=quiet)
    if folder:
        _write_frames(animation, output, chosen, settings, quiet)
    else:
        frames = options.rendered(animation, settings, quiet) if settings is not None else None
        api.write(output, animation, settings=settings, frames=frames, audio=audio,
                  audio_offset=the_script.audio_offset)
    options.done(output, quiet)


def _speech_recordings(values: list, spoken_file: bool):
    """``--audio``'s values: one path; or, for a BML file, ID=FILE for each recorded speech
    (a mapping), or one path for its one speech."""
    if not values:
        return None
    if not spoken_file and len(values) > 1:
        raise StructfaceError("one --audio goes with a script (several name a BML file's "
                              "speeches as ID=FILE)", value=" ".join(values))
    if not spoken_file or len(values) == 1 and ("=" not in values[0] or
                                                Path(values[0]).exists()):
        return Path(values[0])
    recordings = {}
    for value in values:
        speech_id, equals, name = value.partition("=")
        if not equals or not speech_id.strip() or not name.strip():
            raise StructfaceError("a BML file's recordings are given as --audio ID=FILE, one "
                                  "for each speech", value=value)
        if speech_id.strip() in recordings:
            raise StructfaceError("a speech is given two recordings", value=speech_id)
        recordings[speech_id.strip()] = Path(name.strip())
    return recordings


def _write_frames(animation, output: Path, chosen, settings, quiet: bool) -> None:
    from structface import api
    frames = options.rendered(animation, settings, quiet) if chosen.renders else None
    api.write_frames(output, animation, chosen.suffixes[0], settings=settings, frames=frames)


@app.command()
def say(
    text: Optional[str] = typer.Argument(None, help="What to say (or use --audio)."),
    output: Path = typer.Option(..., "-o", "--output", help="out.mp4 (video with the speech), "
                                "out.glb, out.wav (the speech), or a script format (.json the "
                                "AU script, .csv, .tsv, .rhubarb.json; `structface formats`)."),
    emotion: str = typer.Option("neutral", "--emotion", help="An emotion of the behaviour "
                                "table (neutral, happiness, sadness, fear, anger, surprise, "
                                "disgust), with a weight (sadness:0.4) or a blend such as "
                                "happiness:0.6+surprise:0.4 (weights 0-1)."),
    rate: str = typer.Option("normal", "--rate", help="slow, normal or fast."),
    voice: str = typer.Option("en-us", "--voice", help="espeak-ng's voice for the text or the "
                              "transcript's language (de, fr, es, it, pt, nl, ...; a variant "
                              "such as en-us+f3: `structface voices`)."),
    audio: Optional[Path] = typer.Option(None, "--audio", help="A recording: WAV (8-32 bit), "
                                         "FLAC, OGG, MP3 or AIFF.", dir_okay=False),
    textgrid: Optional[Path] = typer.Option(None, "--textgrid", help="Its Praat TextGrid with "
                                            "words and phones tiers.", dir_okay=False),
    transcript: Optional[str] = typer.Option(None, "--transcript", help="Its transcript."),
    phones: Optional[str] = typer.Option(None, "--phones", help="The TextGrid's phone set: "
                                         "arpabet, ipa, xsampa or espeak (default: detected "
                                         "from its labels)."),
    recogniser: Optional[str] = typer.Option(None, "--recogniser", help="How a recording "
                                             "alone is heard: phones (the default: English "
                                             "phones checked by the acoustic classifier) or "
                                             "acoustic (the classifier alone: no language)."),
    script_out: Optional[Path] = typer.Option(None, "--script-out", help="Also write the AU "
                                              "script (.json, or another script format).",
                                              dir_okay=False),
    seed: int = typer.Option(0, "--seed", help="Seed for blinks and head motion."),
    pad: Optional[float] = typer.Option(None, "--pad", help="Seconds of stillness before and "
                                        "after the speech, so the clip starts and ends at "
                                        "rest (default 0.8: the mouth closes, the "
                                        "phrase-end blink finishes and the face settles)."),
    fps: float = typer.Option(30.0, "--fps"),
    face: Optional[str] = FaceOpt,
    face_landmarks: Optional[Path] = FaceLandmarksOpt,
    view: str = ViewOpt,
    size: str = SizeOpt,
    background: str = BackgroundOpt,
    quiet: bool = QuietOpt,
    visemes: Optional[Path] = VisemesOpt,
    behaviour: Optional[Path] = BehaviourOpt,
):
    """Say an utterance with an emotion: speech, a timed AU script from the behaviour rules, and
    the talking face with the sound in sync.

    Examples:

      structface say "Julia prefers popcorn." --emotion happiness --rate slow -o julia.mp4

      structface say --audio x.wav --textgrid x.TextGrid -o x.mp4 --script-out x.json

      structface say --audio x.wav --transcript "Julia prefers popcorn." -o x.mp4

      structface say --audio hola.wav --recogniser acoustic -o hola.mp4

      structface say "Guten Morgen, wie geht es dir?" --voice de -o morgen.mp4
    """
    from structface import api, exchange
    from structface.exchange.video import check_fps

    chosen = exchange.output(output, ("animation", "script", "audio"))
    if script_out is not None:
        exchange.output(script_out, "script")
    check_fps(fps)
    settings = options.render_settings(size, view, background, chosen) if chosen.renders else None
    model = options.data_model(None, None, None, None, None, visemes, behaviour)
    utterance, script = api.say(text, audio=audio, textgrid=textgrid, transcript=transcript,
                                phones=phones, emotion=emotion, rate=rate, seed=seed, pad=pad,
                                model=model, voice=voice, recogniser=recogniser)
    if script_out is not None:
        api.write(script_out, script, catalog=model.aus, fps=fps)
    if chosen.kind != "animation":
        api.write(output, script if chosen.kind == "script" else utterance, catalog=model.aus,
                  fps=fps)
        options.done(output, quiet)
        return
    animation = options.animated(script, face, face_landmarks, model, fps,
                                 rendering=settings is not None, video=chosen.sound,
                                 quiet=quiet)
    if chosen.sound:                     # the speech with its lead-in and tail
        frames = options.rendered(animation, settings, quiet) if settings is not None else None
        api.write(output, animation, settings=settings, frames=frames, audio=utterance)
    else:
        api.write(output, animation, settings=settings)
        sound = output.with_suffix(".wav")
        if audio is not None and sound.resolve() == Path(audio).resolve():
            sound = output.with_suffix(".speech.wav")       # never over the recording
        api.write(sound, utterance)
        if not quiet:
            typer.echo(f"wrote {sound} ({output.suffix} has no audio track: play it beside "
                       f"{output.name})")
    options.done(output, quiet)


@app.command()
def voices():
    """List espeak-ng's voices for `say --voice`: the name to pass, the language, its file."""
    from structface import api
    listed = api.voices()
    wide = max(len(name) for name, _, _ in listed) + 2
    across = max(len(language) for _, language, _ in listed) + 2
    for name, language, identifier in listed:
        typer.echo(f"{name:<{wide}}{language:<{across}}{identifier}")
    typer.echo("\nEach voice takes a variant after a +, such as en-us+f3 (f1-f5 female, m1-m8 "
               "male, klatt): " + ", ".join(api.voice_variants()))
