# Short-range limit of an SSIP (paper section 5.2, eqs. 58-61): the cantilever's elements
# carry no elastic energy; it is held together only by a quadratic SSIP between its own
# cross-sections over 0 < s2 - s1 <= range, with the reference relative coordinates as offset
# and the stiffness matched to EA, GA, GIT, EI (ssip: elastic_limit). As range -> 0 the
# solution converges to the Simo-Reissner cantilever of simo_reissner.yaml
# (tests/model/test_short_range_limit.cpp; table in README.md).
title: Cantilever held together by a short-range SSIP (range 0.025)
beams:
  - name: cantilever
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0], e2: [0, 1, 0]}
    elements: 16
    order: 2
    gauss_points: 3
    internal_elasticity: false
    stiffness: {EA: 50, GA2: 20, GA3: 20, GIT: 0.8, EI2: 1.0, EI3: 1.3}
interactions:
  - name: internal
    within: cantilever
    range: 0.025
    ssip: elastic_limit
    points: 3
supports:
  - {beam: cantilever, at: start, fix: all}
loads:
  - {type: nodal, beam: cantilever, at: end, force: [0, -1.0, 0.5], moment: [0.3, 0, 0]}
solver: {load_steps: 4, residual_tolerance: 1.0e-10}
