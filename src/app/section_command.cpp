#include "app/section_command.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "io/safe_file.hpp"
#include "io/ssip_input.hpp"
#include "io/input_limits.hpp"
#include "potential/graded_molecular_law.hpp"
#include "section/cross_section.hpp"
#include "potential/molecular_law.hpp"
#include "potential/section_pair.hpp"
#include "potential/ssip_factory.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

namespace sectio::app {

namespace {
using potential::Mat3;
using potential::Vec3;

using io::NodeReader;
using io::SsipInputError;

nlohmann::json vec_json(const Vec3& v) { return {v(0), v(1), v(2)}; }
template <int N>
nlohmann::json mat_json(const Eigen::Matrix<double, N, N>& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < N; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < N; ++j) row.push_back(m(i, j));
    a.push_back(row);
  }
  return a;
}
}  // namespace

namespace {
// "FILE:LINE:COLUMN: key: message", LINE, COLUMN and key left out where unknown
std::string section_error_text(const std::string& file, int line, int column,
                               const std::string& key, const std::string& message) {
  std::ostringstream s;
  s << file;
  if (line >= 0) s << ':' << line;
  if (line >= 0 && column > 0) s << ':' << column;
  s << ": ";
  if (!key.empty()) s << key << ": ";
  s << message;
  return s.str();
}
}  // namespace

SectionInputError::SectionInputError(std::string file, int line, std::string key,
                                     std::string message, int column)
    : std::runtime_error(section_error_text(file, line, column, key, message)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      message_(std::move(message)) {}

nlohmann::json evaluate_section_file(const std::string& file, bool hessian,
                                     const std::string& table_out) {
  // A regular file of at most kMaxSectionFileBytes, checked before anything is read.
  std::string text, error;
  if (!io::read_bounded_file(file, io::kMaxSectionFileBytes, "section file", text, error)) {
    std::error_code ec;
    throw SectionInputError(file, -1, "",
                            std::filesystem::exists(file, ec) ? error : "cannot open file");
  }
  return evaluate_section_text(text, file, hessian, table_out);
}

nlohmann::json evaluate_section_text(const std::string& text, const std::string& file, bool hessian,
                                     const std::string& table_out) {
  // --table onto the section file itself: refused before anything is evaluated or written.
  if (!table_out.empty() && io::same_file(table_out, file))
    throw SectionInputError(file, -1, "",
                            "--table " + table_out + " is the section file " + file +
                                " itself: writing the table would replace it; choose another "
                                "table file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SectionInputError(file, e.mark.line + 1, "", e.msg);
  }
  try {
    if (!root.IsMap()) throw SsipInputError(1, "(top level)", "expected a mapping");
    NodeReader r(root, "", 1);
    r.only({"section1", "section2", "law", "R21", "Psi21", "r1", "Lambda1", "r2", "Lambda2",
            "resolution", "ssip"});
    const section::CrossSection s1 = io::read_cross_section(io::child(r, "section1"));
    const section::CrossSection s2 = io::read_cross_section(io::child(r, "section2"));
    const potential::MoleculePotential phi = io::read_molecule_potential(
        io::child(r, "law"), std::filesystem::path(file).parent_path().string());
    const double res = r.number("resolution", 6);
    if (res < 1 || res > 64 || res != std::floor(res))
      r.fail("resolution", "must be an integer in [1, 64]");
    const int order = static_cast<int>(res);
    potential::SsipDefinition choice = io::read_ssip_choice(
        r.raw("ssip"), "ssip", std::filesystem::path(file).parent_path().string());
    choice.potential = phi;
    choice.resolution = order;
    // The uniform quadrature (the law itself, or the value printed beside a closed-form or
    // tabulated law) is bounded before any point is made: n1 x n2 molecule pairs.
    if (choice.kind != potential::SsipDefinition::Kind::Quadratic &&
        choice.rule != potential::SsipDefinition::Rule::Graded)
      if (const std::string w = io::quadrature_work_problem(s1, s2, order, phi.terms().size());
          !w.empty())
        r.has("resolution") ? r.fail("resolution", w) : io::child(r, "section1").fail("shape", w);
    if (!table_out.empty() && choice.kind == potential::SsipDefinition::Kind::Table &&
        io::same_file(table_out, choice.table_file))
      throw SectionInputError(file, -1, "",
                              "--table " + table_out + " is the table file " +
                                  choice.table_file + " this section file reads (ssip.file): "
                                  "writing the table would replace it; choose another file");
    // Line of the `ssip` key, where a wrong combination of law and sections is reported.
    const int ssip_line =
        r.has("ssip") ? (io::line_of(r.raw("ssip")) ? io::line_of(r.raw("ssip")) : r.line()) : 0;

    Vec3 r1 = Vec3::Zero(), r2;
    Mat3 L1 = Mat3::Identity(), L2;
    const bool material = r.has("R21") || r.has("Psi21");
    const bool spatial = r.has("r1") || r.has("Lambda1") || r.has("r2") || r.has("Lambda2");
    if (material && spatial)
      r.fail(r.has("R21") ? "R21" : "Psi21",
             "give either R21 and Psi21 or r1, Lambda1, r2, Lambda2, not both");
    if (material) {
      r2 = r.vec3("R21");
      L2 = so3::exp<double>(r.has("Psi21") ? r.vec3("Psi21") : Vec3(Vec3::Zero()));
    } else if (spatial) {
      r1 = r.vec3("r1");
      r2 = r.vec3("r2");
      L1 = so3::exp<double>(r.has("Lambda1") ? r.vec3("Lambda1") : Vec3(Vec3::Zero()));
      L2 = so3::exp<double>(r.has("Lambda2") ? r.vec3("Lambda2") : Vec3(Vec3::Zero()));
    } else {
      r.fail("R21", "missing: give R21 (and Psi21) or r1, Lambda1, r2, Lambda2");
    }
    // A rotation vector beyond 1e8 rad keeps no digit of its angle (and overflows in exp).
    for (const char* k : {"Psi21", "Lambda1", "Lambda2"})
      if (r.has(k) && !(r.vec3(k).stableNorm() <= 1e8)) {
        std::ostringstream m;
        m << "expected a rotation vector with |" << k << "| <= 1e8 rad (its angle is lost in "
          << "round-off beyond), got |" << k << "| = " << r.vec3(k).stableNorm();
        r.fail(k, m.str());
      }

    std::shared_ptr<const potential::SsipLaw> law_ptr;
    try {
      law_ptr = potential::make_ssip_law(choice, s1, s2);
    } catch (const potential::SsipDefinitionError& e) {
      const bool table = choice.kind == potential::SsipDefinition::Kind::Table;
      throw SsipInputError(ssip_line, table ? "ssip.file" : "ssip", e.what());
    }
    const potential::SsipLaw& law = *law_ptr;
    potential::PairResult p;
    try {
      p = potential::evaluate_pair(law, r1, L1, r2, L2, hessian);
    } catch (const std::domain_error& e) {  // e.g. small_gap with overlapping sections
      throw SsipInputError(ssip_line ? ssip_line : r.line(), "ssip", e.what());
    }
    // NaN/inf never reach the output: a singular molecule law (x^-m, Lennard-Jones,
    // Debye) is infinite where molecules of overlapping sections coincide; the documented
    // remedy is the regularization x_reg (docs/section-file.md, "Laws").
    const bool finite = std::isfinite(p.pi) && p.F2.allFinite() && p.M2.allFinite() &&
                        p.f1.allFinite() && p.m1.allFinite() && p.f2.allFinite() &&
                        p.m2.allFinite() && (!hessian || p.tangent.allFinite());
    if (!finite) {
      // Overlap (molecules that coincide) is the cause only where the sections can touch
      // and the law has no regularization; otherwise the numbers overflowed.
      const double distance = p.q.R21.stableNorm();
      const double reach = section::circumradius(s1.shape) + section::circumradius(s2.shape);
      const bool can_overlap = !(distance > reach) && !(phi.regularization() > 0);
      std::ostringstream m;
      m << "non-finite interaction of the pair section1-section2 at R21 = (" << p.q.R21.x() << ", "
        << p.q.R21.y() << ", " << p.q.R21.z() << "), |R21| = " << distance
        << " (pi = " << p.pi << "): ";
      if (can_overlap)
        m << "the molecule law is singular where molecules of the two "
          << "sections coincide (overlapping sections); give the regularization x_reg "
          << "(docs/section-file.md, \"Laws\")";
      else
        m << (distance > reach ? "the sections do not overlap (distance > sum of the section radii "
                               : "the law is regularized (x_reg = ")
          << (distance > reach ? reach : phi.regularization())
          << "), but the numbers overflow or underflow double precision: the sizes, "
          << "densities, distance, x_reg or the law's constants are too far from 1 (rescale "
          << "the units)";
      throw SsipInputError(io::child(r, "law").line(), "law", m.str());
    }
    nlohmann::json j;
    j["pi"] = p.pi;
    j["R21"] = vec_json(p.q.R21);
    j["Psi21"] = vec_json(p.q.Psi21);
    j["F2"] = vec_json(p.F2);
    j["M2"] = vec_json(p.M2);
    j["f1"] = vec_json(p.f1);
    j["m1"] = vec_json(p.m1);
    j["f2"] = vec_json(p.f2);
    j["m2"] = vec_json(p.m2);
    j["law"] = phi.describe();
    j["ssip"] = law.name();
    if (const auto* gl = dynamic_cast<const potential::GradedMolecularLaw*>(&law)) {
      // the rules of this configuration
      const auto [q1, q2] = gl->rules(p.q.R21, p.q.Psi21);
      j["rule"] = {{"type", "graded"},
                   {"tolerance", gl->options().tolerance},
                   {"grading", gl->rule_options().grading},
                   {"order", gl->rule_options().order},
                   {"points", {q1.size(), q2.size()}}};
      j["quadrature_pairs"] = q1.size() * q2.size();
    } else if (const auto* ql = dynamic_cast<const potential::MolecularLaw*>(&law)) {
      j["resolution"] = order;
      j["quadrature_pairs"] = ql->pair_count();
    } else if (choice.kind != potential::SsipDefinition::Kind::Quadratic) {
      // A closed-form or tabulated law is an approximation: report the quadrature value at
      // the same configuration (eq. 23, the file's resolution) to judge it.
      const potential::MolecularLaw quad(s1, s2, phi, order);
      j["quadrature"] = {{"pi", quad.evaluate(p.q.R21, p.q.Psi21, potential::Order::value).pi},
                         {"resolution", order}};
    }
    if (hessian) {
      j["hessian"] = mat_json<6>(law.evaluate(p.q.R21, p.q.Psi21, true).hessian);
      j["tangent"] = mat_json<12>(p.tangent);
    }
    if (!table_out.empty()) {
      potential::TableOptions opt;
      opt.order = order;
      const potential::TabulatedLaw table = potential::TabulatedLaw::build(s1, s2, phi, opt);
      io::write_file_atomically(table_out, table.to_json_text());
      const potential::LawValue tv = table.evaluate(p.q.R21, p.q.Psi21, false);
      j["table"] = {{"file", table_out}, {"pi", tv.pi}, {"points", table.sample_count()}};
    }
    return j;
  } catch (const SsipInputError& e) {
    throw SectionInputError(file, e.line(), e.key(), e.what(), e.column());
  } catch (const std::invalid_argument& e) {
    throw SectionInputError(file, -1, "", e.what());
  } catch (const YAML::Exception& e) {
    throw SectionInputError(file, e.mark.line + 1, "", e.msg);
  }
}

int run_section_command(const std::string& file, bool hessian, const std::string& table_out,
                        std::ostream& out, std::ostream& err) {
  try {
    out << evaluate_section_file(file, hessian, table_out).dump(2) << '\n';
    // A full disk or a closed pipe at standard output is an output failure, not success.
    if (!out.flush()) {
      err << file << ": cannot write the result to standard output\n";
      return 4;
    }
    return 0;
  } catch (const SectionInputError& e) {
    err << e.what() << '\n';
    return 2;
  } catch (const io::OutputError& e) {  // --table could not be written (nothing left behind)
    err << file << ": " << e.what() << '\n';
    return 4;
  }
}

}  // namespace sectio::app
