"""Thesis Figures 4.4 and 4.5 redrawn: our configuration-space interpolation (§4.4.3) against
Gaussian RBFs and Shepard interpolation on 1-D keys.

    PYTHONPATH=build/blender_scripts/addons/impasto /usr/bin/python3 samples/interpolation_plot.py [out.png]

Left (Fig. 4.4): unevenly spaced keys. Ours (blue) against Gaussian RBF interpolants
exp(-(d/r)^2) of kernel radius r = 1, 3, 4, 5 (green) and r = 2 (red): with r = 2 the RBF
overshoots after x = 2 and still steps (flattens at the keys) around x = 12. Right (Fig. 4.5): five regularly spaced keys
on a line. Ours (blue), Shepard 1/d^2 (green) and the bumps phi alone (red): the last two
stall at every key (steps, stutter in playback), ours keeps its slope.

The figures' data are not printed in the text; they are reconstructed from its captions: a steep
rise through dense keys at x = 0, 1, 2, then a gentler one through keys 5 apart at x = 7, 12, 17
(Fig. 4.4), and y = x at x = 0..4 (Fig. 4.5).

Matplotlib is not in this Debian image, so the plot is drawn with numpy and written as PNG with
zlib; labels are added with OpenImageIO's oiiotool when it is on PATH.
"""
import os
import shutil
import struct
import subprocess
import sys
import zlib

import numpy as np

import _impasto

BLUE, GREEN, RED, BLACK, GREY = (0.1, 0.3, 0.9), (0.2, 0.65, 0.2), (0.85, 0.1, 0.1), (0, 0, 0), (0.8, 0.8, 0.8)


def ours(keys_x, keys_y, x):
    interpolator = _impasto.ConfigurationInterpolator(np.asarray(keys_x, float)[:, None])
    return interpolator.weights(np.asarray(x, float)[:, None]) @ keys_y


def bumps_only(keys_x, keys_y, x):
    interpolator = _impasto.ConfigurationInterpolator(np.asarray(keys_x, float)[:, None])
    return np.array([interpolator.bumps(np.array([xi])) @ keys_y for xi in x])


def gaussian_rbf(keys_x, keys_y, x, radius):
    kernel = lambda a, b: np.exp(-((a[:, None] - b[None, :]) / radius) ** 2)
    coefficients = np.linalg.solve(kernel(keys_x, keys_x), keys_y)
    return kernel(x, keys_x) @ coefficients


def shepard(keys_x, keys_y, x):
    d2 = (x[:, None] - keys_x[None, :]) ** 2
    out = np.empty(len(x))
    for i, row in enumerate(d2):
        exact = np.flatnonzero(row == 0.0)
        out[i] = keys_y[exact[0]] if len(exact) else (keys_y / row).sum() / (1.0 / row).sum()
    return out


class Panel:
    """A plot area of the image with data ranges mapped to pixels."""

    def __init__(self, image, left, top, width, height, x_range, y_range):
        self.image, self.left, self.top, self.width, self.height = image, left, top, width, height
        self.x_range, self.y_range = x_range, y_range

    def to_pixel(self, x, y):
        (x0, x1), (y0, y1) = self.x_range, self.y_range
        return (self.left + (np.asarray(x) - x0) / (x1 - x0) * self.width,
                self.top + (1.0 - (np.asarray(y) - y0) / (y1 - y0)) * self.height)

    def dot(self, px, py, color, radius):
        h, w, _ = self.image.shape
        r = int(np.ceil(radius))
        for cx, cy in zip(np.atleast_1d(px), np.atleast_1d(py)):
            x0, x1 = max(int(cx) - r, self.left), min(int(cx) + r + 1, self.left + self.width, w)
            y0, y1 = max(int(cy) - r, self.top), min(int(cy) + r + 1, self.top + self.height, h)
            if x0 >= x1 or y0 >= y1:
                continue
            yy, xx = np.mgrid[y0:y1, x0:x1]
            coverage = np.clip(radius + 0.5 - np.hypot(xx + 0.5 - cx, yy + 0.5 - cy), 0.0, 1.0)[..., None]
            self.image[y0:y1, x0:x1] = self.image[y0:y1, x0:x1] * (1 - coverage) + np.array(color) * coverage

    def curve(self, x, y, color, width=1.3):
        px, py = self.to_pixel(x, y)
        # Dense samples along the polyline, one dot per half pixel.
        length = np.hypot(np.diff(px), np.diff(py))
        for i in range(len(px) - 1):
            steps = max(int(length[i] * 2), 1)
            t = np.arange(steps) / steps
            self.dot(px[i] + t * (px[i + 1] - px[i]), py[i] + t * (py[i + 1] - py[i]), color, width)

    def frame(self, x_ticks, y_ticks):
        for x in x_ticks:
            px, _ = self.to_pixel(x, 0.0)
            self.image[self.top:self.top + self.height, int(px)] = GREY
        for y in y_ticks:
            _, py = self.to_pixel(0.0, y)
            self.image[int(py), self.left:self.left + self.width] = GREY
        self.image[self.top, self.left:self.left + self.width] = BLACK
        self.image[self.top + self.height - 1, self.left:self.left + self.width] = BLACK
        self.image[self.top:self.top + self.height, self.left] = BLACK
        self.image[self.top:self.top + self.height, self.left + self.width - 1] = BLACK

    def keys(self, x, y):
        px, py = self.to_pixel(x, y)
        for cx, cy in zip(px, py):
            self.image[int(cy) - 4:int(cy) + 5, int(cx) - 4:int(cx) + 5] = BLACK


def write_png(path, image):
    pixels = (np.clip(image, 0, 1) * 255 + 0.5).astype(np.uint8)
    h, w, _ = pixels.shape
    raw = b"".join(b"\x00" + pixels[row].tobytes() for row in range(h))
    chunk = lambda kind, data: (struct.pack(">I", len(data)) + kind + data +
                                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def label(path, texts):
    """Adds (x, y, size, rgb, text) labels with oiiotool, if it is installed."""
    if shutil.which("oiiotool") is None:
        return
    command = ["oiiotool", path]
    for x, y, size, color, text in texts:
        command += [f"--text:x={x}:y={y}:size={size}:color={','.join(map(str, color))}:font=DejaVuSans", text]
    subprocess.run(command + ["-o", path], check=True)


def main(path):
    image = np.ones((560, 1400, 3))

    # Figure 4.4: uneven keys.
    kx, ky = np.array([0.0, 1.0, 2.0, 7.0, 12.0, 17.0]), np.array([0.0, 1.0, 2.0, 2.8, 3.6, 4.4])
    left = Panel(image, 60, 60, 760, 440, (-1.5, 19.0), (-0.8, 5.2))
    left.frame(range(0, 19, 2), range(0, 6))
    x = np.linspace(-1.5, 19.0, 1400)
    for radius in (1, 3, 4, 5):
        left.curve(x, gaussian_rbf(kx, ky, x, radius), GREEN, 1.0)
    left.curve(x, gaussian_rbf(kx, ky, x, 2), RED)
    left.curve(x, ours(kx, ky, x), BLUE, 1.8)
    left.keys(kx, ky)

    # Figure 4.5: five regular keys on a line.
    rx = np.arange(5.0)
    right = Panel(image, 880, 60, 480, 440, (-0.7, 4.7), (-0.5, 4.5))
    right.frame(range(0, 5), range(0, 5))
    x = np.linspace(-0.7, 4.7, 1000)
    right.curve(x, shepard(rx, rx, x), GREEN)
    right.curve(x, bumps_only(rx, rx, x), RED)
    right.curve(x, ours(rx, rx, x), BLUE, 1.8)
    right.keys(rx, rx)

    write_png(path, image)
    label(path, [
        (60, 40, 20, BLACK, "Fig. 4.4: ours (blue), Gaussian RBF r = 1, 3, 4, 5 (green), r = 2 (red)"),
        (880, 40, 17, BLACK, "Fig. 4.5: ours (blue), Shepard 1/d^2 (green), phi alone (red)"),
        (60, 530, 16, BLACK, "keys x = 0, 1, 2, 7, 12, 17;  y = 0, 1, 2, 2.8, 3.6, 4.4   (grid: x step 2, y step 1)"),
        (880, 530, 16, BLACK, "keys x = y = 0, 1, 2, 3, 4   (grid step 1)"),
    ])
    print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else
         os.path.join(os.path.dirname(os.path.abspath(__file__)), "interpolation_plot.png"))
