# Issue 4, example 3: two fibres crossing at 90 degrees, 0.3 apart (centre lines), clamped at
# both ends, repelling by screened electrostatics: Debye-Hueckel molecule law
# Phi = k exp(-x/lambda)/x (k = 8000, lambda = 0.1, density 1) integrated over both sections.
# Circular sections of radius sqrt(a b) = 0.0707 (the area and charge of the ellipses of
# ellipse.yaml): the SSIP does not change when a circle turns about its own axis, so the
# fibres bend apart but do not twist (twist at the crossing 0 to round-off). See README.md.
title: Crossed fibres, Debye repulsion, circular sections
beams:
  - name: A
    geometry: {type: line, start: [-0.5, 0, -0.15], end: [0.5, 0, -0.15], e2: [0, 1, 0]}
    elements: 8
    order: 2
    section: {shape: circle, radius: 0.07071067811865475}
    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}
  - name: B
    geometry: {type: line, start: [0, -0.5, 0.15], end: [0, 0.5, 0.15], e2: [-1, 0, 0]}
    elements: 8
    order: 2
    section: {shape: circle, radius: 0.07071067811865475}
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
