"""Layer reference: independent re-implementations the plugin is checked against (the Hertz-Mindlin-Tsuji
force law, the lattice generator of fix dislocation/lattice)."""
