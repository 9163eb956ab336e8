"""Figures and the report, drawn from datasets and tables only: the figures of the study
(:mod:`.figures`) and of the validation chapter (:mod:`.validation_figures`), their shared look
(:mod:`.style`) and the HTML and PDF report (:mod:`.report`).
"""
