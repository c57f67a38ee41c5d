"""Box-shutter motion blur against Cycles' motion blur of the same scene (thesis Figure 5.6;
samples/motion_cycles_comparison.py at a small size): the images agree up to Cycles' noise.
Prints the PSNR and both render times."""
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "samples"))
import motion_cycles_comparison as comparison  # noqa: E402


def test_box_blur_matches_cycles_motion_blur(scene, tmp_path):
    psnr_db, covered_db, cycles_s, impasto_s, cycles, impasto = comparison.compare(
        96, 54, 128, str(tmp_path), reset=False)
    print(f"\ncycles_s: {cycles_s:.2f}\nimpasto_s: {impasto_s:.2f}\npsnr_db: {psnr_db:.2f}\n"
          f"psnr_covered_db: {covered_db:.2f}")
    # The blur is there (partial coverage along the motion) in both...
    assert ((cycles[..., 3] > 0.05) & (cycles[..., 3] < 0.95)).sum() > 50
    assert ((impasto[..., 3] > 0.05) & (impasto[..., 3] < 0.95)).sum() > 50
    # ...and the two agree up to Cycles' sampling noise at 128 samples.
    assert covered_db > 32.0
    assert abs(impasto[..., 3].sum() - cycles[..., 3].sum()) < 0.02 * cycles[..., 3].sum()
