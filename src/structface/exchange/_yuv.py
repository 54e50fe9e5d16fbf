"""sRGB frames to the planar Y'CbCr 4:2:0 that the MP4 encoder takes (compiled: imported only
when a video is written, so that listing the formats does not load numba)."""

from __future__ import annotations

import numpy as np
from structface.compiled import njit

# BT.601, limited range, in 16.16 fixed point over 0-255 inputs: luma, then Cb and Cr (whose
# inputs are the sums of four pixels, hence the further division by 4)
_Y = tuple(np.int32(round(c / 255 * 65536)) for c in (65.481, 128.553, 24.966))
_CB = tuple(np.int32(round(c / 255 * 16384)) for c in (-37.797, -74.203, 112.0))
_CR = tuple(np.int32(round(c / 255 * 16384)) for c in (112.0, -93.786, -18.214))
_LUMA_OFFSET, _CHROMA_OFFSET = np.int32((16 << 16) + (1 << 15)), np.int32((128 << 16) + (1 << 15))


@njit(cache=True, nogil=True)
def yuv420(image, out):
    """sRGB (h, w, 3) uint8 to planar Y'CbCr 4:2:0 in ``out`` (Y, then Cb, then Cr): ITU-R
    BT.601 coefficients, limited range (16-235 luma, 16-240 chroma), each chroma sample from
    the mean of its 2x2 pixels. Doing it here rather than in ffmpeg is cheaper and closer
    (0.3 dB PSNR) than swscale's default conversion."""
    height, width = image.shape[0], image.shape[1]
    half = width // 2
    pixels = image.reshape(-1)
    cb_at = height * width
    cr_at = cb_at + (height // 2) * half
    for i in range(height * width):
        r, g, b = np.int32(pixels[3 * i]), np.int32(pixels[3 * i + 1]), np.int32(pixels[3 * i + 2])
        out[i] = np.uint8((_LUMA_OFFSET + _Y[0] * r + _Y[1] * g + _Y[2] * b) >> 16)
    for cy in range(height // 2):
        for cx in range(half):
            i = 6 * (cy * width + cx)              # pixel (2cx, 2cy) and the one below it
            j = i + 3 * width
            r = np.int32(pixels[i]) + np.int32(pixels[i + 3]) + np.int32(pixels[j]) + \
                np.int32(pixels[j + 3])
            g = np.int32(pixels[i + 1]) + np.int32(pixels[i + 4]) + np.int32(pixels[j + 1]) + \
                np.int32(pixels[j + 4])
            b = np.int32(pixels[i + 2]) + np.int32(pixels[i + 5]) + np.int32(pixels[j + 2]) + \
                np.int32(pixels[j + 5])
            c = cy * half + cx
            out[cb_at + c] = np.uint8((_CHROMA_OFFSET + _CB[0] * r + _CB[1] * g + _CB[2] * b)
                                      >> 16)
            out[cr_at + c] = np.uint8((_CHROMA_OFFSET + _CR[0] * r + _CR[1] * g + _CR[2] * b)
                                      >> 16)
