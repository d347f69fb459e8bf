# The elbow of elbow_lagrange.yaml meshed as one continuous bent beam (a polyline with a
# corner node, whose single triad makes the corner rigid). The first element after the corner
# carries a quarter turn of its reference triad (stress free): the two meshes differ near the
# corner by 0.7 % / 0.35 % / 0.18 % in the tip position for 4 / 8 / 16 elements per arm.
title: Elbow as one continuous bent beam
beams:
  - name: bent
    geometry: {type: polyline, points: [[0, 0, 0], [1, 0, 0], [1, 1, 0]]}
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 1.0e4, poisson_ratio: 0.3}
    elements: 32
    order: 2
supports:
  - {beam: bent, at: start, fix: all}
loads:
  - {type: nodal, beam: bent, at: end, force: [0, 0, 0.02]}
solver: {load_steps: 4, residual_tolerance: 1.0e-10}
