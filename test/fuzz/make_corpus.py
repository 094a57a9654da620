#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_synthesize (test/fuzz/corpus/). Deterministic; rerun after
changing the input layout documented at the top of fuzz_synthesize.cpp."""
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus")

# (name, width-1, height-1, type selector, s, truncation, window, aggregator, mode, numDisparities, flags)
SEEDS = [
    ("valid_sq_inverse_8uc3", 23, 15, 1, 125, 32, 2, 0, 1, 6, 0x44),
    ("valid_bo_forward_8uc1", 31, 19, 0, 75, 32, 2, 2 | (8 << 3), 0, 8, 0x4C),
    ("valid_tr_32fc3_views", 39, 23, 3, 225, 64, 4, 3 | (1 << 3), 1, 10, 0x5C),
    ("valid_aw_32fc1", 27, 27, 2, 175, 16, 4, 4 | (2 << 3), 0, 0, 0x44),
    ("valid_sh_inverse", 19, 9, 1, 125, 32, 1, 1 | (2 << 3), 1, 5, 0x04),
    ("tiny_1x1", 0, 0, 0, 254, 1, 0, 0, 1, 0, 0x00),
    ("one_row", 16, 0, 1, 255, 255, 0, 3, 0, 15, 0x10),
    ("nan_pixels_32f", 11, 11, 3, 125, 32, 1, 0, 1, 3, 0x01),
    ("invalid_params", 15, 15, 6, 250, 0, 201, 5 | (1 << 3), 2, 252, 0x22),
    ("mismatch_size", 15, 15, 0x31, 125, 32, 1, 0, 1, 4, 0x02),
]

def main():
    os.makedirs(OUT, exist_ok=True)
    rng = random.Random(1)
    for name, *header in SEEDS:
        w, h = header[0] + 1, header[1] + 1
        # Smooth-ish pixels with a shifted copy for the right image: real matches to find.
        base = [rng.randrange(256) for _ in range(w * 3 + 8)]
        pix = bytes(base[(x + y) % len(base)] for y in range(h) for x in range(w * 3))
        body = pix + pix[3:] + bytes(rng.randrange(256) for _ in range(w * h))
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(bytes(header) + body)

if __name__ == "__main__":
    main()
