#include "potential/tabulated_law.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "potential/molecular_law.hpp"
#include "so3/so3.hpp"

namespace sectio::potential {

namespace {
// Node values of one line -> n + 2 cubic B-spline coefficients (uniform knots). End
// conditions: s'' at the end nodes equals the third-order one-sided difference of the data,
// which keeps O(h^4) accuracy for data that are not "natural" at the ends.
void line_coefficients(const double* f, int n, double* c) {
  // c[j + 1] holds the coefficient of the B-spline centred at node j, j = -1 .. n.
  const double D0 = 2 * f[0] - 5 * f[1] + 4 * f[2] - f[3];
  const double Dn = 2 * f[n - 1] - 5 * f[n - 2] + 4 * f[n - 3] - f[n - 4];
  // Unknowns c_0 .. c_{n-1}: rows i = 0 and n-1 reduce to c_i = f_i - D/6.
  std::vector<double> cc(n), diag(n, 4.0), rhs(n);
  cc[0] = f[0] - D0 / 6.0;
  cc[n - 1] = f[n - 1] - Dn / 6.0;
  if (n > 2) {
    // interior: c_{i-1} + 4 c_i + c_{i+1} = 6 f_i, i = 1..n-2 (Thomas algorithm)
    for (int i = 1; i <= n - 2; ++i) rhs[i] = 6.0 * f[i];
    rhs[1] -= cc[0];
    rhs[n - 2] -= cc[n - 1];
    for (int i = 2; i <= n - 2; ++i) {
      const double m = 1.0 / diag[i - 1];
      diag[i] -= m;
      rhs[i] -= m * rhs[i - 1];
    }
    cc[n - 2] = rhs[n - 2] / diag[n - 2];
    for (int i = n - 3; i >= 1; --i) cc[i] = (rhs[i] - cc[i + 1]) / diag[i];
  }
  for (int i = 0; i < n; ++i) c[i + 1] = cc[i];
  c[0] = D0 + 2 * cc[0] - cc[1];
  c[n + 1] = Dn + 2 * cc[n - 1] - cc[n - 2];
}

void basis(double tau, double* B, double* dB, double* d2B) {
  const double s = 1 - tau;
  B[0] = s * s * s / 6;
  B[1] = (3 * tau * tau * tau - 6 * tau * tau + 4) / 6;
  B[2] = (-3 * tau * tau * tau + 3 * tau * tau + 3 * tau + 1) / 6;
  B[3] = tau * tau * tau / 6;
  dB[0] = -0.5 * s * s;
  dB[1] = 1.5 * tau * tau - 2 * tau;
  dB[2] = -1.5 * tau * tau + tau + 0.5;
  dB[3] = 0.5 * tau * tau;
  d2B[0] = s;
  d2B[1] = 3 * tau - 2;
  d2B[2] = -3 * tau + 1;
  d2B[3] = tau;
}

// Reduced coordinates as jets in q (header comment), for J = double (values only), Jet1
// (with gradients) or Jet (with Hessians): the same arithmetic on each.
template <class J>
std::array<J, 4> coordinate_jets(const Vec3& R21, const Vec3& Psi21) {
  const std::array<J, 3> R = jet_R_as<J>(R21);
  const std::array<J, 3> n2 = jet_axis2_as<J>(Psi21);
  const J d2 = jet_dot(R, R);
  const double d2v = jet_value(d2);
  const J t = compose(d2, 0.5 * std::log(d2v), 0.5 / d2v, -0.5 / (d2v * d2v));
  const J inv_d = jet_pow(d2, -0.5);
  const J a = R[0] * inv_d, b = jet_dot(n2, R) * inv_d, c = n2[0];
  const J den = (1.0 + (-1.0) * (a * a)) * (1.0 + (-1.0) * (b * b));
  J w{};  // undefined when a normal is parallel to R: pi does not depend on w there
  if (jet_value(den) > 1e-14) w = (c - a * b) * jet_pow(den, -0.5);
  jet_value(w) = std::clamp(jet_value(w), -1.0, 1.0);
  // Polar angles of the normals about R: pi is smooth in (theta1, theta2, w) (terms
  // theta^k cos(k phi) = theta^k T_k(w)), but not in a = cos(theta1) near a = +-1.
  auto angle = [](const J& x) {
    const double v = std::clamp(jet_value(x), -1.0, 1.0), s2 = std::max(1e-300, 1 - v * v);
    if (s2 < 1e-14) return jet_constant<J>(std::acos(v));
    return compose(x, std::acos(v), -1 / std::sqrt(s2), -v / (s2 * std::sqrt(s2)));
  };
  return {t, angle(a), angle(b), w};
}
}  // namespace

std::array<double, 4> TabulatedLaw::coordinates(const Vec3& R21, const Vec3& Psi21) {
  return coordinate_jets<double>(R21, Psi21);
}

namespace {
// A table file is read only when it is a regular file no larger than kMaxTableFileBytes, and
// its grid is accepted only with at most kMaxTableNodes nodes (n_d n_a n_b n_w, computed with
// overflow checks). The bound is memory: a table of N nodes holds 8 N bytes of node values and
// up to 8 x 5.1 N bytes of spline coefficients ((n + 2)^4 / n^4 <= 5.1 for n >= 4), and while it
// is read the file text (~25 bytes per value as to_json_text() writes it) and the JSON tree (16 bytes
// per value); at N = 2^21 (e.g. 64 x 32 x 32 x 32, 180 times the default 16 x 9 x 9 x 9) that is
// at most ~220 MB. The coefficient index is an int (spline()): (n + 2)^4 < 2^31 holds as well.
constexpr std::size_t kMaxTableNodes = std::size_t(1) << 21;
constexpr std::uintmax_t kMaxTableFileBytes = std::uintmax_t(64) << 20;  // 2^21 x ~25 bytes + slack

// Product of the four grid sizes, each >= 4; "" or what is wrong.
std::string check_grid(const std::array<int, 4>& n, std::size_t* nodes) {
  static const char* axis[4] = {"n_d", "n_theta1", "n_theta2", "n_w"};
  std::size_t count = 1, coef = 1;
  for (int k = 0; k < 4; ++k) {
    if (n[k] < 4)
      return std::string("grid size n[") + std::to_string(k) + "] (" + axis[k] + ") = " +
             std::to_string(n[k]) + ": at least 4 nodes per axis";
    const auto nk = static_cast<std::size_t>(n[k]);
    if (__builtin_mul_overflow(count, nk, &count) || count > kMaxTableNodes ||
        __builtin_mul_overflow(coef, nk + 2, &coef) || coef > (std::size_t(1) << 30))
      return "grid sizes n = [" + std::to_string(n[0]) + ", " + std::to_string(n[1]) + ", " +
             std::to_string(n[2]) + ", " + std::to_string(n[3]) + "]: more than " +
             std::to_string(kMaxTableNodes) +
             " nodes in all (the bound that keeps a table's memory below ~220 MB)";
  }
  if (nodes) *nodes = count;
  return "";
}

}  // namespace

static void compute_coefficients(const std::array<int, 4>& n, const std::vector<double>& values,
                                 std::vector<double>& coef) {
  // Separable: transform along one axis at a time, growing that axis from n to n + 2.
  std::array<int, 4> dims = n;
  std::vector<double> cur = values;
  for (int axis = 0; axis < 4; ++axis) {
    std::array<int, 4> nd = dims;
    nd[axis] += 2;
    std::vector<double> next(static_cast<std::size_t>(nd[0]) * nd[1] * nd[2] * nd[3]);
    auto stride = [](const std::array<int, 4>& d, int ax) {
      int s = 1;
      for (int k = 3; k > ax; --k) s *= d[k];
      return s;
    };
    const int so = stride(dims, axis), sn = stride(nd, axis);
    std::vector<double> line(dims[axis]), out(dims[axis] + 2);
    // iterate over all index tuples with index[axis] = 0
    std::array<int, 4> idx{0, 0, 0, 0};
    const std::size_t total = cur.size() / dims[axis];
    for (std::size_t m = 0; m < total; ++m) {
      std::size_t r = m;
      for (int k = 3; k >= 0; --k) {
        if (k == axis) continue;
        idx[k] = static_cast<int>(r % dims[k]);
        r /= dims[k];
      }
      idx[axis] = 0;
      std::size_t oo = 0, on = 0;
      for (int k = 0; k < 4; ++k) {
        oo += static_cast<std::size_t>(idx[k]) * stride(dims, k);
        on += static_cast<std::size_t>(idx[k]) * stride(nd, k);
      }
      for (int i = 0; i < dims[axis]; ++i) line[i] = cur[oo + static_cast<std::size_t>(i) * so];
      line_coefficients(line.data(), dims[axis], out.data());
      for (int i = 0; i < dims[axis] + 2; ++i) next[on + static_cast<std::size_t>(i) * sn] = out[i];
    }
    cur.swap(next);
    dims = nd;
  }
  coef.swap(cur);
}

TabulatedLaw TabulatedLaw::build(const section::CrossSection& s1, const section::CrossSection& s2,
                                 const MoleculePotential& phi, const TableOptions& o) {
  using section::ShapeKind;
  for (const auto* s : {&s1, &s2})
    if ((s->shape.kind != ShapeKind::Circle && s->shape.kind != ShapeKind::Annulus) ||
        !s->density.is_uniform())
      throw std::invalid_argument(
          "tabulated law: the reduced coordinates need homogeneous circular sections");
  if (const std::string g = check_grid({o.n_d, o.n_a, o.n_b, o.n_w}, nullptr); !g.empty())
    throw std::invalid_argument("tabulated law: " + g);
  const double rs = s1.shape.radius + s2.shape.radius;
  const double dmin = o.d_min > 0 ? o.d_min : 1.2 * rs, dmax = o.d_max > 0 ? o.d_max : 8.0 * rs;
  if (!(dmax > dmin)) throw std::invalid_argument("tabulated law: need d_max > d_min > 0");
  TabulatedLaw T;
  T.lo_ = {std::log(dmin), 0, 0, -1};
  T.hi_ = {std::log(dmax), std::numbers::pi, std::numbers::pi, 1};
  T.n_ = {o.n_d, o.n_a, o.n_b, o.n_w};
  double k, m;
  T.power_ = phi.single_power(k, m) ? m : 0.0;
  const MolecularLaw law(s1, s2, phi, o.order);
  T.values_.resize(static_cast<std::size_t>(o.n_d) * o.n_a * o.n_b * o.n_w);
  auto node = [&](int ax, int i) { return T.lo_[ax] + (T.hi_[ax] - T.lo_[ax]) * i / (T.n_[ax] - 1); };
  std::size_t p = 0;
  for (int it = 0; it < o.n_d; ++it)
    for (int ia = 0; ia < o.n_a; ++ia)
      for (int ib = 0; ib < o.n_b; ++ib)
        for (int iw = 0; iw < o.n_w; ++iw, ++p) {
          const double d = std::exp(node(0, it)), a = std::cos(node(1, ia)), b = std::cos(node(2, ib)),
                       w = node(3, iw);
          // Frame about R^: u1 = R^, u2 = unit part of e1 normal to R^, u3 = u1 x u2.
          const double sa = std::sqrt(std::max(0.0, 1 - a * a));
          const Vec3 u1(a, sa, 0), u2(sa, -a, 0), u3 = u1.cross(u2);
          const double sb = std::sqrt(std::max(0.0, 1 - b * b)), sw = std::sqrt(std::max(0.0, 1 - w * w));
          const Vec3 n2 = b * u1 + sb * (w * u2 + sw * u3);
          // Smallest rotation taking e1 to n2 (the spin about n2 does not matter).
          const Vec3 axis = Vec3::UnitX().cross(n2);
          const double ang = std::atan2(axis.norm(), n2.x());
          Vec3 Psi = axis.norm() > 1e-14 ? Vec3(ang * axis.normalized()) : Vec3(Vec3::Zero());
          if (n2.x() < 0 && axis.norm() <= 1e-14) Psi = Vec3(0, std::numbers::pi, 0);
          // Order::value: the kernel's value path (its pi is the full path's, bit for bit)
          T.values_[p] = law.evaluate(d * u1, Psi, Order::value).pi * std::pow(d, T.power_);
        }
  compute_coefficients(T.n_, T.values_, T.coef_);
  return T;
}

double TabulatedLaw::spline(const std::array<double, 4>& y, double* grad, double* hess) const {
  double B[4][4], dB[4][4], d2B[4][4];
  int cell[4];
  double h[4];
  for (int k = 0; k < 4; ++k) {
    h[k] = (hi_[k] - lo_[k]) / (n_[k] - 1);
    const double u = (y[k] - lo_[k]) / h[k];
    // Clamped before the conversion (a far or degenerate configuration gives |u| >> 2^31 or
    // NaN, whose conversion to int is undefined); the boundary cell extrapolates.
    const double uc = std::isnan(u) ? 0.0 : std::clamp(u, 0.0, double(n_[k] - 2));
    cell[k] = static_cast<int>(std::floor(uc));
    basis(u - cell[k], B[k], dB[k], d2B[k]);
    for (int i = 0; i < 4; ++i) {
      dB[k][i] /= h[k];
      d2B[k][i] /= h[k] * h[k];
    }
  }
  const int s2 = n_[3] + 2, s1 = s2 * (n_[2] + 2), s0 = s1 * (n_[1] + 2);
  // Successive contraction, last axis first; W[k][o] = basis of axis k, derivative order o.
  // A holds, for each derivative multi-index of the contracted axes with total order <= 2,
  // the partial sums: 3 entries after one axis, then 6, 10, 15 (value, 4 first, 10 second).
  const double* W[4][3];
  for (int k = 0; k < 4; ++k) {
    W[k][0] = B[k];
    W[k][1] = dB[k];
    W[k][2] = d2B[k];
  }
  const int maxo = hess ? 2 : (grad ? 1 : 0);
  // index of multi-index (o0..o3) -> store as a 3x3x3x3 dense array (orders 0..2), simple.
  double acc0[3][3][3][3] = {};
  for (int i = 0; i < 4; ++i) {
    double acc1[3][3][3] = {};
    for (int j = 0; j < 4; ++j) {
      double acc2[3][3] = {};
      for (int l = 0; l < 4; ++l) {
        const double* c = &coef_[(cell[0] + i) * s0 + (cell[1] + j) * s1 + (cell[2] + l) * s2 + cell[3]];
        double acc3[3];
        for (int o = 0; o <= maxo; ++o)
          acc3[o] = c[0] * W[3][o][0] + c[1] * W[3][o][1] + c[2] * W[3][o][2] + c[3] * W[3][o][3];
        for (int o2 = 0; o2 <= maxo; ++o2)
          for (int o3 = 0; o2 + o3 <= maxo; ++o3) acc2[o2][o3] += W[2][o2][l] * acc3[o3];
      }
      for (int o1 = 0; o1 <= maxo; ++o1)
        for (int o2 = 0; o1 + o2 <= maxo; ++o2)
          for (int o3 = 0; o1 + o2 + o3 <= maxo; ++o3) acc1[o1][o2][o3] += W[1][o1][j] * acc2[o2][o3];
    }
    for (int o0 = 0; o0 <= maxo; ++o0)
      for (int o1 = 0; o0 + o1 <= maxo; ++o1)
        for (int o2 = 0; o0 + o1 + o2 <= maxo; ++o2)
          for (int o3 = 0; o0 + o1 + o2 + o3 <= maxo; ++o3)
            acc0[o0][o1][o2][o3] += W[0][o0][i] * acc1[o1][o2][o3];
  }
  auto at = [&](int p, int q) {  // derivative w.r.t. axes p and q (q = -1: first derivative)
    int o[4] = {0, 0, 0, 0};
    if (p >= 0) ++o[p];
    if (q >= 0) ++o[q];
    return acc0[o[0]][o[1]][o[2]][o[3]];
  };
  const double v = at(-1, -1);
  double g[4], H[4][4];
  for (int p = 0; p < 4; ++p) g[p] = grad ? at(p, -1) : 0.0;
  for (int p = 0; p < 4; ++p)
    for (int q = p; q < 4; ++q) H[p][q] = hess ? at(p, q) : 0.0;
  if (grad)
    for (int p = 0; p < 4; ++p) grad[p] = g[p];
  if (hess)
    for (int p = 0; p < 4; ++p)
      for (int q = p; q < 4; ++q) hess[4 * p + q] = hess[4 * q + p] = H[p][q];
  return v;
}

LawValue TabulatedLaw::evaluate(const Vec3& R21, const Vec3& Psi21, bool want_hessian) const {
  return evaluate(R21, Psi21, want_hessian ? Order::hessian : Order::gradient);
}

// Value: the coordinates in doubles and the spline's value; gradient: first-order jets and
// the spline's gradient; Hessian: second-order jets, the spline's Hessian.
LawValue TabulatedLaw::evaluate(const Vec3& R21, const Vec3& Psi21, Order order) const {
  if (order == Order::value) {
    LawValue out;
    const std::array<double, 4> y = coordinate_jets<double>(R21, Psi21);
    if (y[0] > hi_[0]) return out;  // beyond the table: treated as zero (cutoff)
    out.pi = std::exp(-power_ * y[0]) * spline(y, nullptr, nullptr);
    return out;
  }
  if (order == Order::gradient) return evaluate_as<Jet1>(R21, Psi21);
  return evaluate_as<Jet>(R21, Psi21);
}

template <class J>
LawValue TabulatedLaw::evaluate_as(const Vec3& R21, const Vec3& Psi21) const {
  constexpr bool want_hessian = std::is_same_v<J, Jet>;
  LawValue out;
  const std::array<J, 4> y = coordinate_jets<J>(R21, Psi21);
  if (y[0].v > hi_[0]) return out;  // beyond the table: treated as zero (cutoff)
  const std::array<double, 4> yv = {y[0].v, y[1].v, y[2].v, y[3].v};
  double g[4], H[16];
  const double S = spline(yv, g, want_hessian ? H : nullptr);
  // pi = S(y) exp(-p t): product rule in y, then the chain rule through the jets.
  const double E = std::exp(-power_ * yv[0]), p = power_;
  double F[4];
  for (int k = 0; k < 4; ++k) F[k] = E * (g[k] - (k == 0 ? p * S : 0.0));
  out.pi = E * S;
  for (int k = 0; k < 4; ++k) out.gradient += F[k] * y[k].g;
  if constexpr (want_hessian) {
    for (int k = 0; k < 4; ++k) {
      out.hessian += F[k] * y[k].H;
      for (int l = 0; l < 4; ++l) {
        double Fkl = E * H[4 * k + l];
        if (k == 0) Fkl -= E * p * g[l];
        if (l == 0) Fkl -= E * p * g[k];
        if (k == 0 && l == 0) Fkl += E * p * p * S;
        out.hessian += Fkl * (y[k].g * y[l].g.transpose());
      }
    }
    out.hessian = (0.5 * (out.hessian + out.hessian.transpose())).eval();
  }
  return out;
}

// The reference: second-order jets on every path (the code before the order paths).
LawValue TabulatedLaw::evaluate_reference(const Vec3& R21, const Vec3& Psi21,
                                          bool want_hessian) const {
  LawValue v = evaluate_as<Jet>(R21, Psi21);
  if (!want_hessian) v.hessian.setZero();
  return v;
}

double TabulatedLaw::cutoff() const { return std::exp(hi_[0]); }

std::string TabulatedLaw::to_json_text() const {
  nlohmann::json j;
  j["format"] = "sectio-ssip-table-1";
  j["coordinates"] = {"ln d", "theta1 = acos(n1.R/d)", "theta2 = acos(n2.R/d)", "w = cos(dihedral)"};
  j["lo"] = lo_;
  j["hi"] = hi_;
  j["n"] = n_;
  j["power"] = power_;
  j["values"] = values_;  // node values of pi d^power, row-major (t, a, b, w)
  return j.dump() + '\n';
}

namespace {
[[noreturn]] void table_error(const std::string& path, const std::string& what) {
  throw std::invalid_argument("table file '" + path + "': " + what);
}

// The file's text: a regular file (not a folder, device or FIFO) of bounded size.
std::string read_table_text(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
    table_error(path, "does not exist (write one with sectio section FILE --table OUT)");
  if (fs::is_directory(st)) table_error(path, "is a folder, not a table file");
  if (!fs::is_regular_file(st))
    table_error(path, "is not a regular file (a device, FIFO or socket); give a table file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) table_error(path, "cannot read its size: " + ec.message());
  if (size == 0) table_error(path, "is empty");
  if (size > kMaxTableFileBytes)
    table_error(path, "is " + std::to_string(size) + " bytes, more than the " +
                          std::to_string(kMaxTableFileBytes) +
                          " a table of at most " + std::to_string(kMaxTableNodes) +
                          " nodes needs");
  std::ifstream f(path, std::ios::binary);
  if (!f) table_error(path, std::string("cannot open: ") + std::strerror(errno));
  std::string text(static_cast<std::size_t>(size), '\0');
  f.read(text.data(), static_cast<std::streamsize>(size));
  if (f.gcount() != static_cast<std::streamsize>(size))
    table_error(path, "read " + std::to_string(f.gcount()) + " of " + std::to_string(size) +
                          " bytes (the file changed while it was read?)");
  return text;
}

double finite_number(const nlohmann::json& v, const std::string& path, const std::string& key) {
  if (!v.is_number()) table_error(path, key + " is " + (v.is_null() ? "null" : v.type_name()) +
                                            ", expected a finite number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) table_error(path, key + " is not finite");
  return x;
}
}  // namespace

TabulatedLaw TabulatedLaw::load(const std::string& path) {
  const std::string text = read_table_text(path);
  nlohmann::json j;
  // The JSON tree is bounded while it is parsed: a file of short numbers ("0,") would
  // otherwise build a tree of 16 bytes per value before the grid check.
  std::size_t items = 0;
  const auto bound = [&](int, nlohmann::json::parse_event_t event, nlohmann::json&) {
    using E = nlohmann::json::parse_event_t;
    if ((event == E::value || event == E::array_start || event == E::object_start) &&
        ++items > kMaxTableNodes + 64)
      table_error(path, "more than " + std::to_string(kMaxTableNodes) + " values");
    return true;
  };
  try {
    j = nlohmann::json::parse(text, bound);
  } catch (const nlohmann::json::exception& e) {  // parse_error; out_of_range: 1e999
    table_error(path, std::string("not a valid JSON table (truncated or corrupt file?): ") +
                          e.what());
  }
  if (!j.is_object()) table_error(path, "expected a JSON object written by sectio section --table");
  auto at = [&](const char* key) -> const nlohmann::json& {
    const auto it = j.find(key);
    if (it == j.end()) table_error(path, std::string("missing \"") + key + "\"");
    return *it;
  };
  const nlohmann::json& format = at("format");
  if (!format.is_string() || format.get<std::string>() != "sectio-ssip-table-1")
    table_error(path, "unknown format " + format.dump().substr(0, 80) +
                          " (expected \"sectio-ssip-table-1\")");
  TabulatedLaw T;
  auto four = [&](const char* key) -> const nlohmann::json& {
    const nlohmann::json& a = at(key);
    if (!a.is_array() || a.size() != 4)
      table_error(path, std::string("\"") + key + "\" must be a list of 4 numbers");
    return a;
  };
  const nlohmann::json &lo = four("lo"), &hi = four("hi"), &n = four("n");
  for (int k = 0; k < 4; ++k) {
    const std::string ks = "[" + std::to_string(k) + "]";
    T.lo_[k] = finite_number(lo[k], path, "lo" + ks);
    T.hi_[k] = finite_number(hi[k], path, "hi" + ks);
    if (!(T.hi_[k] > T.lo_[k]) || !std::isfinite(T.hi_[k] - T.lo_[k]))
      table_error(path, "hi" + ks + " must be greater than lo" + ks);
    const double nk = finite_number(n[k], path, "n" + ks);
    if (!n[k].is_number_integer() || nk < 4 || nk > 1 << 30)
      table_error(path, "grid size n" + ks + " = " + n[k].dump() +
                            ": expected an integer >= 4 (nodes per axis)");
    T.n_[k] = static_cast<int>(nk);
  }
  if (!(T.hi_[0] < 700))  // hi[0] = ln d_max: the cutoff exp(hi[0]) stays finite
    table_error(path, "hi[0] (ln of the largest distance) must be below 700");
  std::size_t count = 0;
  if (const std::string g = check_grid(T.n_, &count); !g.empty()) table_error(path, g);
  T.power_ = finite_number(at("power"), path, "power");
  const nlohmann::json& values = at("values");
  if (!values.is_array()) table_error(path, "\"values\" must be a list of numbers");
  if (values.size() != count)
    table_error(path, std::to_string(values.size()) + " values, the grid n = " + n.dump() +
                          " has " + std::to_string(count) + " nodes (truncated file?)");
  T.values_.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    T.values_[i] = finite_number(values[i], path, "values[" + std::to_string(i) + "]");
  compute_coefficients(T.n_, T.values_, T.coef_);
  return T;
}

}  // namespace sectio::potential
