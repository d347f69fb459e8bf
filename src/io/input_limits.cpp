#include "io/input_limits.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace sectio::io {

namespace {
std::string mib(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g MiB", bytes / 1048576.0);
  return b;
}
}  // namespace

std::string with_commas(double count) {
  if (!(std::abs(count) < 1e18)) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", count);
    return b;
  }
  const long long v = std::llround(count);
  std::string digits = std::to_string(v < 0 ? -v : v), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return (v < 0 ? "-" : "") + out;
}

std::string one_line(const std::string& text, std::size_t width) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && text[i] != '\n' && text[i] != '\r'; ++i) {
    if (out.size() >= width) {
      // do not cut a UTF-8 sequence: drop continuation bytes at the end
      while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
      if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
      return out + "...";
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? ' ' : text[i];
  }
  return out.size() < text.size() ? out + " ..." : out;
}

bool read_bounded_file(const std::string& path, std::size_t cap, const std::string& what,
                       std::string& text, std::string& error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    error = e == ENOENT ? "cannot open the " + what + " (does it exist?)"
                        : "cannot open the " + what + " (" + std::strerror(e) + ")";
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    error = "is a folder, not a " + what;
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = "is not a regular file (a device, pipe or socket), not a " + what +
            "; nothing was read";
    return false;
  }
  const std::string too_large = "the " + what + " is larger than the cap of " + mib(double(cap)) +
                                " (" + with_commas(double(cap)) + " bytes) for a " + what +
                                "; nothing was read";
  if (static_cast<unsigned long long>(st.st_size) > cap) {
    error = "is " + mib(double(st.st_size)) + ": " + too_large;
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open the " + what + " (" + std::strerror(errno) + ")";
    return false;
  }
  // Read at most cap + 1 bytes: a file that grows after the check is still bounded.
  text.assign(static_cast<std::size_t>(st.st_size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    error = "error while reading the " + what;
    return false;
  }
  char extra[4096];
  while (in.read(extra, sizeof extra) || in.gcount() > 0) {
    text.append(extra, static_cast<std::size_t>(in.gcount()));
    if (text.size() > cap) {
      error = "grew while it was read: " + too_large;
      text.clear();
      return false;
    }
  }
  if (in.bad()) {
    error = "error while reading the " + what;
    return false;
  }
  return true;
}

double quadrature_points(const section::Shape& shape, int order) {
  const double n = order;
  switch (shape.kind) {
    case section::ShapeKind::Circle:
    case section::ShapeKind::Annulus:
    case section::ShapeKind::Ellipse:
      return n * (2 * n + 2);  // polar rule: n radii x (2n + 2) angles
    case section::ShapeKind::Rectangle:
      return n * n;
    case section::ShapeKind::Polygon:  // ear clipping: vertices - 2 triangles, n x n each
      return double(shape.points.size() >= 3 ? shape.points.size() - 2 : 1) * n * n;
  }
  return n * n;
}

std::string quadrature_work_problem(const section::CrossSection& s1,
                                    const section::CrossSection& s2, int order,
                                    std::size_t terms) {
  const double p1 = quadrature_points(s1.shape, order), p2 = quadrature_points(s2.shape, order);
  const double t = double(terms > 0 ? terms : 1);
  const double pairs = p1 * p2 * t;
  if (pairs <= kMaxQuadraturePairs) return "";
  std::ostringstream m;
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", pairs);
  m << "the section quadrature at resolution " << order << " needs " << b
    << " molecule-pair evaluations per section pair (" << with_commas(p1) << " x "
    << with_commas(p2) << " points";
  if (t > 1) m << " x " << with_commas(t) << " law terms";
  m << "), above the cap of " << with_commas(kMaxQuadraturePairs)
    << "; lower the resolution, use fewer polygon vertices, or use ssip {type: quadrature, "
       "rule: graded}";
  return m.str();
}

}  // namespace sectio::io
