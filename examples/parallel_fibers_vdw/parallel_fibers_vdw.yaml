# Issue 4, example 1: two parallel fibres attracting by van der Waals (Phi = -C6 x^-6,
# C6 = 1, densities 1, Hamaker A = pi^2), radius R = 1, surface gap g = 0.5 R.
# fiber1 is short (l = 0.2, one element) and sees the same long fiber2 (|x| <= 15 = 6 d) at
# every section, so the interaction energy in result.json divided by l is the energy per
# unit length V/L (and every fiber1 point of interactions[0].points carries it as its
# energy_density). Both fibres are clamped at their ends and very stiff (E = 1e9): the
# attraction moves fiber2 by 9e-8 (V changes by 4e-7), the state stays the reference one.
# Result: energy -0.1164449, V/L = -0.582224; exact cylinder-cylinder -0.582049 (the
# quadrature law of order 6 is 3.0e-4 off at g = R/2; the missing tail beyond |x| = 15 is
# 4e-5). See README.md and tests/examples/test_parallel_fibers_vdw.cpp, which checks this
# file.
title: Parallel fibres, van der Waals, g = R/2
beams:
  - name: fiber1
    geometry: {type: line, start: [-0.1, 0, 0], end: [0.1, 0, 0], e2: [0, 1, 0]}
    elements: 1
    order: 1
    section: {shape: circle, radius: 1.0}
    material: {youngs_modulus: 1.0e9, poisson_ratio: 0.3}
  - name: fiber2
    geometry: {type: line, start: [-15, 2.5, 0], end: [15, 2.5, 0], e2: [0, 1, 0]}
    elements: 30
    order: 1
    section: {shape: circle, radius: 1.0}
    material: {youngs_modulus: 1.0e9, poisson_ratio: 0.3}
supports:
  - {beam: fiber1, at: start, fix: all}
  - {beam: fiber1, at: end, fix: all}
  - {beam: fiber2, at: start, fix: all}
  - {beam: fiber2, at: end, fix: all}
interactions:
  - name: vdw
    between: [fiber1, fiber2]
    potential: {type: power, k: -1.0, m: 6}
    ssip: quadrature
    resolution: 6
    density: 1.0
    points: 4
    segments: 2
solver: {load_steps: 1, residual_tolerance: 1.0e-10}
