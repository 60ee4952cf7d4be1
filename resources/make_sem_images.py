"""Writes the six SEM-like grain images of resources/sem/ (seeded, so the
same files every time): python resources/make_sem_images.py

They are synthetic: angular, faceted fragments standing in for the paper's
impact-milled PEEK, whose aspect ratios the paper approximates by rods of
A_r = 1.5, 2.0 and 2.5 in number fractions 0.5, 0.3 and 0.2; here three, two
and one of the six grains."""

from pathlib import Path

from PIL import Image

from powderbed.grains.sem import synthetic_sem

HERE = Path(__file__).resolve().parent
ASPECT_RATIOS = (1.5, 1.5, 1.5, 2.0, 2.0, 2.5)

if __name__ == "__main__":
    for k, aspect_ratio in enumerate(ASPECT_RATIOS, start=1):
        image = synthetic_sem(seed=k, aspect_ratio=aspect_ratio)
        Image.fromarray(image).save(HERE / "sem" / f"grain{k}.png")
