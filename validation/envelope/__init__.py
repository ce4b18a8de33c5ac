"""The landing envelope: a spec of input distributions (spec), its Saltelli sample as
simulate_many cases (sampling), the statistics and Sobol indices of the landings (statistics)
and their figures (figures). ``hpbuffer envelope`` runs them (docs/envelope.md)."""
