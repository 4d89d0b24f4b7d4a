"""Experiments: the seed 000 trials, the continuous crawl and their runner."""
