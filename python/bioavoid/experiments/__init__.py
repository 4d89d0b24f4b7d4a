"""Experiments on the seed 000 hexapod: the expert, data collection, the trials,
the continuous crawl and their runner."""
