# Tutorial, model 2 (docs/tutorial.md): two fibres clamped side by side at one end, 0.5 nm
# apart, free at the other; Lennard-Jones adhesion pulls them together. Units nm, pN.
# epsilon = 16.2114 pN nm, sigma = 0.5 nm, density 1 /nm^3: Hamaker constant A = 10 pN nm
# (docs/ssip-guide.md, section 3). With R = 5 nm the section-beam law has its equilibrium
# gap at g0 = 0.32085 nm: the free ends, which carry no elastic force, settle there.
title: Tutorial 2, two fibres zip together by adhesion (nm, pN)
beams:
  - name: upper
    geometry: {type: line, start: [0, 10.5, 0], end: [150, 10.5, 0], e2: [0, 1, 0]}
    elements: 30
    order: 1
    section: {shape: circle, radius: 5.0}
    material: {youngs_modulus: 1000.0, poisson_ratio: 0.3}
  - name: lower
    geometry: {type: line, start: [0, 0, 0], end: [150, 0, 0], e2: [0, 1, 0]}
    elements: 30
    order: 1
    section: {shape: circle, radius: 5.0}
    material: {youngs_modulus: 1000.0, poisson_ratio: 0.3}
supports:
  - {beam: upper, at: start, fix: all}
  - {beam: lower, at: start, fix: all}
interactions:
  - name: adhesion
    between: [upper, lower]
    potential: {type: lennard_jones, epsilon: 16.2114, sigma: 0.5}
    ssip: {type: section_beam, g_reg: 0.2}
    density: 1.0
    points: 5
    cutoff: 30.0
phases:
  - {name: adhere, steps: 4, interactions: {adhesion: 1}}
solver: {residual_tolerance: 1.0e-8}
