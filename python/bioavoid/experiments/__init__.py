"""Experiments on the seed 000 hexapod: the expert, data collection, trials."""
