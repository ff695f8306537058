"""Layer studies: runs that choose their next cases from the results of earlier ones, launched through
analysis.run: the two-pass preset's second pass (second_pass), the mu_c(alpha) bisection (muc), and the rate,
glide-speed and classification-window studies (rate, glide, window)."""
