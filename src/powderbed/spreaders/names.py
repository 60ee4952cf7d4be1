"""A spreading run's folder below its bed's, by spreader kind.

Its own module, so that the run catalogue (powderbed.catalogue) reads it
without the spreaders importing the catalogue: the spreaders' code is part of
every spreading run's fingerprint, and an edit of the catalogue's folders
should not re-run them.
"""

RUN_NAMES = {
    "blade": "blade/n_s~{n_s}/a_s~{a_s}/b_s~{b_s}/velocity~{velocity}",
    "roller": "roller/velocity~{velocity}",
}
