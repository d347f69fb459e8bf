#pragma once
// Caps on input sizes and on the work one input can ask for (issue 20, "bounded work"), shared
// by the model reader and the section reader: a file is refused before it is read if it is not
// a regular file or is larger than its cap, and counts that multiply the work (steps, sum
// terms, density samples, polygon vertices, molecule pairs of a section quadrature) are
// refused above a cap with a message that says the cap and how to stay below it.
// Documented in docs/model-file.md ("Limits"), docs/section-file.md and docs/hardening.md.
#include <cstddef>
#include <string>

#include "section/cross_section.hpp"

namespace sectio::io {

// Files.
inline constexpr std::size_t kMaxModelFileBytes = std::size_t(64) << 20;    // 64 MiB
inline constexpr std::size_t kMaxSectionFileBytes = std::size_t(16) << 20;  // 16 MiB
// Model title: characters kept in the file and the results (the run header shows one line).
inline constexpr std::size_t kMaxTitleChars = 1000;
// Steps of one run: load steps, arc-length steps, the steps of all phases, time steps
// (end_time / time_step).
inline constexpr long kMaxSteps = 1000000;
// Newton iterations per step.
inline constexpr long kMaxIterations = 100000;
// Elements of one beam (the memory estimate bounds the model as a whole).
inline constexpr long kMaxElements = 1000000000;
// Terms of a `sum` law, density samples of a section, vertices of a polygon section: each
// multiplies the work of every molecule pair or quadrature point.
inline constexpr std::size_t kMaxSumTerms = 64;
inline constexpr std::size_t kMaxDensitySamples = 1000;
inline constexpr std::size_t kMaxPolygonPoints = 1000;
// Molecule pairs of one section-pair evaluation by the uniform quadrature (points of section 1
// x points of section 2 x terms of the law): 8320^2 = 6.9e7 for two circles at resolution 64,
// about a second per evaluation; a 200-vertex polygon at resolution 64 has 811,008 points.
inline constexpr double kMaxQuadraturePairs = 2.5e8;

// Reads a whole text file after checking that it is a regular file of at most `cap` bytes
// (so that /dev/zero, a FIFO or a folder is refused at once, and a huge file before it is
// read). `what` names the file in messages ("model file", "section file"). On failure returns
// false and sets `error` (the message, without the file name).
bool read_bounded_file(const std::string& path, std::size_t cap, const std::string& what,
                       std::string& text, std::string& error);

// Points of make_quadrature(section, order) without building it.
double quadrature_points(const section::Shape& shape, int order);

// Empty, or why the uniform section quadrature of order `order` between s1 and s2 with a law
// of `terms` terms is too much work for one evaluation (its molecule pairs, the cap, and how
// to lower them).
std::string quadrature_work_problem(const section::CrossSection& s1,
                                    const section::CrossSection& s2, int order,
                                    std::size_t terms);

// `text` as one line for a terminal header: up to the first line break, control characters
// as spaces, at most `width` characters (then "...").
std::string one_line(const std::string& text, std::size_t width = 120);

// "1,000,000" style (for caps in messages).
std::string with_commas(double count);

}  // namespace sectio::io
