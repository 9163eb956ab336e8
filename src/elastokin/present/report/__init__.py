"""The study report: its tables (:mod:`.tables`), its validation chapter (:mod:`.validation`)
and the document rendered from its template to HTML and PDF (:mod:`.document`)."""
