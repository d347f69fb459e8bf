# Elbow (issue 4, example 4): two straight arms at a right angle, joined at the corner by a
# six-dof coupling with Lagrange multipliers (paper eqs. 68-70), clamped at the start of arm1,
# tip of arm2 loaded out of plane (bending and torsion of arm1). Compare with
# elbow_continuous.yaml (one bent beam with a corner node) and elbow_penalty.yaml;
# tests/model/test_interaction_model.cpp checks the same models built in code.
title: Elbow joined by a Lagrange coupling
beams:
  - name: arm1
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}
    elements: 16
    order: 2
  - name: arm2
    geometry: {type: line, start: [1, 0, 0], end: [1, 1, 0]}
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}
    elements: 16
    order: 2
couplings:
  - name: joint
    a: {beam: arm1, at: end}
    b: {beam: arm2, at: start}
    method: lagrange
supports:
  - {beam: arm1, at: start, fix: all}
loads:
  - {type: nodal, beam: arm2, at: end, force: [0, 0, 0.02]}
solver: {load_steps: 4, residual_tolerance: 1.0e-10}
