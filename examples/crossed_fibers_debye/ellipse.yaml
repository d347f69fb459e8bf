# Issue 4, example 3: two fibres crossing at 90 degrees, 0.3 apart (centre lines), clamped at
# both ends, repelling by screened electrostatics: Debye-Hueckel molecule law
# Phi = k exp(-x/lambda)/x (k = 8000, lambda = 0.1, density 1) integrated over both sections
# (the molecular SSIP, eq. 23, with its full dependence on the relative rotation).
# Elliptic sections a = 0.1, b = 0.05 with the major axis (e2) inclined by 45 degrees to the
# plane of the crossing: the repulsion turns them toward that plane, twist -0.630 degrees at
# the crossing (circle.yaml: same area and charge, no twist). See README.md.
title: Crossed fibres, Debye repulsion, ellipses inclined 45 degrees
beams:
  - name: A
    geometry: {type: line, start: [-0.5, 0, -0.15], end: [0.5, 0, -0.15], e2: [0, 1, 1]}
    elements: 8
    order: 2
    section: {shape: ellipse, a: 0.1, b: 0.05}
    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}
  - name: B
    geometry: {type: line, start: [0, -0.5, 0.15], end: [0, 0.5, 0.15], e2: [-1, 0, 1]}
    elements: 8
    order: 2
    section: {shape: ellipse, a: 0.1, b: 0.05}
    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}
supports:
  - {beam: A, at: start, fix: all}
  - {beam: A, at: end, fix: all}
  - {beam: B, at: start, fix: all}
  - {beam: B, at: end, fix: all}
interactions:
  - name: debye
    between: [A, B]
    potential: {type: debye, k: 8000, debye_length: 0.1}
    ssip: quadrature
    resolution: 3
    density: 1.0
    points: 3
    segments: 1
solver: {load_steps: 1, residual_tolerance: 1.0e-10}
