#!/usr/bin/env python3
# A model file of n x n parallel fibres (BENCHMARKS.md, "Memory estimate"):
#   fibre_bundle.py N SPACING CUTOFF ELEMENTS > bundle.yaml
# fibres along x of length 1, radius 0.01, each clamped at its start, a tip force on one,
# molecular vdW between all (resolution 2, 5 points), UMFPACK, one load step, no VTU.
import sys
n=int(sys.argv[1]); h=float(sys.argv[2]); cutoff=float(sys.argv[3]); ne=int(sys.argv[4])
out=["title: fibre bundle %dx%d spacing %g cutoff %g"%(n,n,h,cutoff),"beams:"]
for i in range(n):
  for j in range(n):
    out.append("  - {name: f%d_%d, geometry: {type: line, start: [0, %g, %g], end: [1, %g, %g]}, elements: %d, section: {shape: circle, radius: 0.01}, material: {youngs_modulus: 1000, poisson_ratio: 0.3}}"%(i,j,i*h,j*h,i*h,j*h,ne))
out.append("supports:")
for i in range(n):
  for j in range(n):
    out.append("  - {beam: f%d_%d, at: start, fix: all}"%(i,j))
out.append("loads:")
out.append("  - {type: nodal, beam: f0_0, at: end, force: [0, 0, 1e-6]}")
out.append("interactions:\n  - name: vdw\n    between: all\n    potential: {type: power, k: -1e-06, m: 6, x_reg: 0.005}\n    ssip: quadrature\n    resolution: 2\n    points: 5\n    cutoff: %g"%cutoff)
out.append("solver: {load_steps: 1, linear_solver: umfpack}\noutput: {vtu: false}")
print("\n".join(out))
