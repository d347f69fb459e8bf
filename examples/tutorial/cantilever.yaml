# Tutorial, model 1 (docs/tutorial.md): a fibre clamped at one end, its free end pushed
# sideways by a prescribed displacement. Units nm, pN (docs/units.md).
# R = 5 nm, E = 1 GPa = 1000 pN/nm^2: EI = E pi R^4 / 4 = 4.9087e5 pN nm^2. L = 200 nm.
# The prescribed deflection 60.344 nm = 0.30172 L is the elastica's at P L^2/EI = 1
# (Mattiasson 1981), so the last step's reaction is P = EI/L^2 = 12.272 pN.
title: Tutorial 1, cantilever pushed sideways (nm, pN)
beams:
  - name: fibre
    geometry: {type: line, start: [0, 0, 0], end: [200, 0, 0], e2: [0, 1, 0]}
    elements: 10
    order: 2
    section: {shape: circle, radius: 5.0}
    material: {youngs_modulus: 1000.0, poisson_ratio: 0.3}
supports:
  - {beam: fibre, at: start, fix: all}
prescribed:
  - {name: push, beam: fibre, at: end, dof: uy, value: 60.344}
solver: {load_steps: 20, residual_tolerance: 1.0e-10}
