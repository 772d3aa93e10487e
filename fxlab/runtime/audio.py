"""Audio inputs as textures: a WAV file's waveform or spectrum at the frame's time, or silence.

ISF's `audio` and `audioFFT` inputs (and any sampler2D with `@audio` / `@audio(fft)`) are images
with one row per channel: the waveform row holds the last WAVE_SAMPLES samples before the frame's
time mapped from -1..1 to 0..1 (0.5 is silence), the spectrum row the magnitudes of FFT_BINS
frequency bands of a Hann-windowed stretch ending there (0 is silence, a full-scale sine ~1).
The standard library's `wave` reads the file (8/16/24/32-bit PCM) and numpy does the FFT.
"""

from __future__ import annotations

import wave
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fxlab import limits

WAVE_SAMPLES = 512
FFT_BINS = 256
AUDIO_FILE_BYTES = limits.Limit("bytes", 256_000_000, "FXLAB_MAX_AUDIO_FILE_BYTES")
AUDIO_SUFFIXES = (".wav", ".wave")


@dataclass(frozen=True)
class Sound:
    rate: int
    samples: np.ndarray  # float32 [channels][n], -1..1


def read_wav(path: str | Path) -> Sound:
    """The file's samples; OSError for unreadable files, ValueError for what is not PCM WAV."""
    p = Path(path)
    size = p.stat().st_size
    if size > AUDIO_FILE_BYTES.value:
        raise limits.LimitError(AUDIO_FILE_BYTES.message(f"audio file {p}", size))
    try:
        with wave.open(str(p), "rb") as w:
            channels, width, rate, frames = w.getnchannels(), w.getsampwidth(), w.getframerate(), w.getnframes()
            raw = w.readframes(frames)
    except (wave.Error, EOFError) as exc:
        raise ValueError(f"{p}: not a PCM WAV file ({exc})") from None
    if width == 1:
        data = (np.frombuffer(raw, np.uint8).astype(np.float32) - 128.0) / 128.0
    elif width == 2:
        data = np.frombuffer(raw, "<i2").astype(np.float32) / 32768.0
    elif width == 3:
        b = np.frombuffer(raw, np.uint8).reshape(-1, 3).astype(np.int32)
        v = b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)
        data = (np.where(v >= 1 << 23, v - (1 << 24), v)).astype(np.float32) / float(1 << 23)
    elif width == 4:
        data = np.frombuffer(raw, "<i4").astype(np.float32) / float(1 << 31)
    else:
        raise ValueError(f"{p}: {width * 8}-bit samples are not supported")
    n = len(data) // max(channels, 1)
    return Sound(rate, np.ascontiguousarray(data[: n * channels].reshape(n, channels).T))


def _stretch(sound: Sound, time: float, n: int) -> np.ndarray:
    """The n samples of each channel ending at `time` (zeros before the start and after the end)."""
    end = int(round(time * sound.rate))
    out = np.zeros((sound.samples.shape[0], n), np.float32)
    lo, hi = max(end - n, 0), min(end, sound.samples.shape[1])
    if hi > lo:
        out[:, n - (end - lo) : n - (end - hi)] = sound.samples[:, lo:hi]
    return out


def _rgba(rows: np.ndarray) -> np.ndarray:
    """Rows [channels][width] as an rgba float image [channels][width][4], grey with alpha 1."""
    img = np.repeat(rows[:, :, None], 4, axis=2).astype(np.float32)
    img[..., 3] = 1.0
    return img


def waveform(sound: Sound | None, time: float, width: int = WAVE_SAMPLES) -> np.ndarray:
    """The waveform image at `time`: samples mapped to 0..1; silence (0.5) without a sound."""
    if sound is None:
        return _rgba(np.full((1, width), 0.5, np.float32))
    return _rgba(np.clip(_stretch(sound, time, width) * 0.5 + 0.5, 0.0, 1.0))


def spectrum(sound: Sound | None, time: float, bins: int = FFT_BINS) -> np.ndarray:
    """The spectrum image at `time`: |FFT| of 2*bins windowed samples per channel; zeros without a sound."""
    if sound is None:
        return _rgba(np.zeros((1, bins), np.float32))
    window = np.hanning(2 * bins).astype(np.float32)
    mags = np.abs(np.fft.rfft(_stretch(sound, time, 2 * bins) * window, axis=1))[:, :bins]
    return _rgba(np.clip(mags / (window.sum() * 0.5), 0.0, 1.0))


def audio_image(kind: str, sound: Sound | None, time: float) -> np.ndarray:
    """`kind` 'fft' gives the spectrum, anything else the waveform."""
    return spectrum(sound, time) if kind == "fft" else waveform(sound, time)
