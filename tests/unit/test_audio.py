"""WAV decoding for @audio inputs: every PCM width reads the same samples; what is not WAV is refused."""

from __future__ import annotations

import wave
from pathlib import Path

import numpy as np
import pytest

from fxlab.runtime import audio


def _wav(path: Path, width: int, values: np.ndarray) -> None:
    if width == 1:
        raw = (np.round(values * 127.0) + 128).astype(np.uint8).tobytes()
    elif width == 3:
        v = np.round(values * (2**23 - 1)).astype(np.int64) & 0xFFFFFF
        raw = np.stack([v & 255, (v >> 8) & 255, v >> 16], axis=1).astype(np.uint8).tobytes()
    else:
        raw = np.round(values * (2 ** (8 * width - 1) - 1)).astype(f"<i{width}").tobytes()
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(width)
        w.setframerate(8000)
        w.writeframes(raw)


@pytest.mark.parametrize("width", [1, 2, 3, 4])
def test_every_pcm_width_decodes_to_the_same_samples(tmp_path: Path, width: int) -> None:
    values = np.array([0.0, 0.5, -0.5, 0.25, -1.0 + 1 / 64])
    _wav(tmp_path / "a.wav", width, values)
    sound = audio.read_wav(tmp_path / "a.wav")
    assert sound.rate == 8000 and sound.samples.shape == (1, 5)
    np.testing.assert_allclose(sound.samples[0], values, atol=2 / 256 if width == 1 else 1e-4)


def test_windows_before_the_start_are_silent_and_what_is_not_wav_is_refused(tmp_path: Path) -> None:
    _wav(tmp_path / "a.wav", 2, np.full(100, 0.5))
    sound = audio.read_wav(tmp_path / "a.wav")
    img = audio.waveform(sound, 0.0)
    assert img.shape == (1, audio.WAVE_SAMPLES, 4) and np.all(img[..., 0] == 0.5)
    assert np.all(audio.spectrum(None, 1.0)[..., 0] == 0.0)
    (tmp_path / "b.wav").write_bytes(b"not a wave file")
    with pytest.raises(ValueError, match="not a PCM WAV"):
        audio.read_wav(tmp_path / "b.wav")
