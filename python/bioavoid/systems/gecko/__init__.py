"""Seed 004: a 17-DOF gecko robot crawling on an 11-oscillator Hopf CPG, with an
obstacle detector to close the loop the paper left open.

- :mod:`~bioavoid.systems.gecko.robot`: the robot as an ``MjSpec`` and eq. (4);
- :mod:`~bioavoid.systems.gecko.drive`: the CPG on its servos, and the open-loop crawl;
- :mod:`~bioavoid.systems.gecko.config`: its numbers and their sources.
"""
