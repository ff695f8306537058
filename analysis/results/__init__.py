"""Layer results: one case's summary.json (case_summary), a sweep's results.csv and mu_c (sweep), and what is
made from them: the paper's claims checked (claims) and the grid tables (grid_tables)."""
