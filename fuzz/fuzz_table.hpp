#pragma once
// Table inputs of the fuzz targets: one small valid table (4 x 4 x 4 x 4 nodes, from the
// quadrature law of two disks of radii 0.5 and 0.4 at order 2), written once into a temporary
// folder; the targets read every input as a file of that folder, so that
// `ssip: {type: table, file: table.json}` loads it (the seed corpus of
// scripts/run-hardening.sh has such inputs).
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "potential/molecule_potential.hpp"
#include "potential/tabulated_law.hpp"
#include "section/cross_section.hpp"

inline const std::string& fuzz_table_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/sectio_fuzz_XXXXXX";
    const char* d = mkdtemp(tmpl);
    if (!d) std::abort();
    sectio::section::CrossSection s1, s2;
    s1.shape.kind = s2.shape.kind = sectio::section::ShapeKind::Circle;
    s1.shape.radius = 0.5;
    s2.shape.radius = 0.4;
    sectio::potential::TableOptions o;
    o.n_d = o.n_a = o.n_b = o.n_w = 4;
    o.order = 2;
    const auto table = sectio::potential::TabulatedLaw::build(
        s1, s2, sectio::potential::MoleculePotential::power(-1.0, 6), o);
    std::ofstream(std::string(d) + "/table.json") << table.to_json_text();
    return std::string(d);
  }();
  return dir;
}
