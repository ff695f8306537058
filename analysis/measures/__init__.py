"""Layer measures: what one frame or one time series says, as functions of arrays (SI units): the dislocation
core, defects by topology, hexatic order psi6, coordination, the yield point and glide peak, the Peierls
strain, and the glide/breakage class of a case."""
