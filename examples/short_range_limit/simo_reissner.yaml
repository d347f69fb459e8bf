# The Simo-Reissner reference of short_range_limit.yaml: the same cantilever, mesh, Gauss
# rule and load, with the elements' own elastic energy (eq. 19).
title: Cantilever, Simo-Reissner reference for the short-range limit
beams:
  - name: cantilever
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0], e2: [0, 1, 0]}
    elements: 16
    order: 2
    gauss_points: 3
    stiffness: {EA: 50, GA2: 20, GA3: 20, GIT: 0.8, EI2: 1.0, EI3: 1.3}
supports:
  - {beam: cantilever, at: start, fix: all}
loads:
  - {type: nodal, beam: cantilever, at: end, force: [0, -1.0, 0.5], moment: [0.3, 0, 0]}
solver: {load_steps: 4, residual_tolerance: 1.0e-10}
