"""Video (exchange.video)."""

import numpy as np


def test_video_colours_survive_encoding(tmp_path):
    """Our 4:2:0 conversion (BT.601, limited range): flat colours land on their standard codes
    and decode back within a few levels; a rendered face decodes at high PSNR."""
    import imageio_ffmpeg

    from structface.exchange._yuv import yuv420
    from structface.exchange.video import write_mp4
    planes = np.empty(4 * 4 * 3 // 2, dtype=np.uint8)
    for rgb, yuv in (((255, 255, 255), (235, 128, 128)), ((0, 0, 0), (16, 128, 128)),
                     ((255, 0, 0), (81, 90, 240))):
        yuv420(np.full((4, 4, 3), rgb, dtype=np.uint8), planes)
        assert (planes[0], planes[16], planes[20]) == yuv
    frames = np.zeros((6, 64, 96, 3), dtype=np.uint8)
    frames[:, :, :, 0] = np.linspace(20, 230, 96).astype(np.uint8)
    frames[:, :, :, 1] = np.linspace(200, 40, 64).astype(np.uint8)[:, None]
    frames[:, 20:40, 30:60] = (180, 120, 100)
    out = tmp_path / "c.mp4"
    assert write_mp4(out, iter(frames), (96, 64), 30.0) == 6
    reader = imageio_ffmpeg.read_frames(str(out))
    next(reader)
    decoded = np.stack([np.frombuffer(f, np.uint8).reshape(64, 96, 3) for f in reader])
    error = np.abs(decoded.astype(float) - frames)
    assert decoded.shape == frames.shape and error.mean() < 2.5 and error.max() < 24
