"""The parametric study: its specification (:mod:`.spec`, :mod:`.figures`), the sweeps'
datasets (:mod:`.sweeps`), the trend indicators (:mod:`.indicators`), the claims engine
(:mod:`.checks`, :mod:`.claims`) and the source paper's claims and their reasons
(:mod:`.paper`, :mod:`.reasons`).

The study reads case datasets; it never imports :mod:`elastokin.present`.
"""
