"""Writes the six SEM-like grain images of resources/sem/ (seeded, so the
same files every time): python resources/make_sem_images.py"""

from pathlib import Path

from PIL import Image

from powderbed.grains.sem import synthetic_sem

HERE = Path(__file__).resolve().parent

if __name__ == "__main__":
    for k in range(1, 7):
        Image.fromarray(synthetic_sem(seed=k)).save(HERE / "sem" / f"grain{k}.png")
