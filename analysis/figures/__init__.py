"""Layer figures: every picture, drawn with the backend and colours that figures/style.py sets once: one
case's plots (case), disc snapshots (discs), the paper's figures (paper), a sweep's figures (sweep), movies
(animate)."""
