# disks_lennard_jones.yaml with the molecule law written as a formula (issue 19.5; grammar in
# docs/section-file.md "Laws of one's own"): the same pi, forces and moments as the built-in
# lennard_jones law to about 1e-13.
section1: {shape: circle, radius: 0.5}
section2: {shape: circle, radius: 0.5, density: 2.0}
law:
  type: formula
  formula: "4*eps*((sigma/x)^12 - (sigma/x)^6)"
  parameters: {eps: 0.1, sigma: 0.2}
r1: [0.0, 0.0, 0.0]
Lambda1: [0.0, 0.0, 0.3]
r2: [0.1, 1.4, 0.2]
Lambda2: [0.2, 0.5, 0.0]
resolution: 5
