// `sectio section FILE`: JSON output against the library, error messages with file, line,
// key and exit code 2 for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/section_command.hpp"
#include "potential/disk_closed_form_law.hpp"
#include "potential/law_checks.hpp"
#include "potential/molecular_law.hpp"
#include "potential/tabulated_law.hpp"
#include "so3/so3.hpp"

using namespace sectio;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("sectio_molecular_" + name);
  std::ofstream(p) << text;
  return p.string();
}
struct CmdRun {
  int code;
  std::string out, err;
};
CmdRun run(const std::string& file, bool hessian = false) {
  std::ostringstream out, err;
  const int c = app::run_section_command(file, hessian, "", out, err);
  return {c, out.str(), err.str()};
}
potential::Vec3 vec(const nlohmann::json& j) {
  return potential::Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}
}  // namespace

TEST(SectionCommand, ExampleMatchesLibraryAndVariationalIdentities) {
  const std::string file = std::string(SECTIO_SOURCE_DIR) + "/examples/sections/ellipse_rectangle_vdw.yaml";
  const CmdRun r = run(file, true);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Independent evaluation through the library.
  section::CrossSection s1{section::ellipse(0.6, 0.3), {}}, s2{section::rectangle(1.0, 0.5), {}};
  s1.density.gradient = section::Vec2(0.4, 0.0);
  std::vector<potential::PotentialTerm> t(2);
  t[0].k = -1.0;
  t[0].m = 6;
  t[1].k = 1e-3;
  t[1].m = 12;
  const potential::MolecularLaw law(s1, s2, potential::MoleculePotential(t, 0.05), 6);
  const potential::Vec3 R(0.2, 1.3, 0.4), Psi(0.3, -0.5, 1.1);
  const potential::LawValue v = law.evaluate(R, Psi, true);
  EXPECT_NEAR(j["pi"].template get<double>(), v.pi, 1e-12 * std::abs(v.pi));
  EXPECT_LT((vec(j["F2"]) - v.gradient.head<3>()).norm(), 1e-10 * v.gradient.norm());
  const potential::Vec3 M2 = so3::tangent<double>(Psi).transpose() * v.gradient.tail<3>();
  EXPECT_LT((vec(j["M2"]) - M2).norm(), 1e-10 * v.gradient.norm());
  // Direct integrals (eqs. 41, 42) with Lambda1 = I, r1 = 0.
  const auto d = law.direct(potential::Vec3::Zero(), potential::Mat3::Identity(), R,
                            so3::exp<double>(Psi));
  EXPECT_LT((vec(j["m1"]) - d.m1).norm(), 1e-9 * v.gradient.norm());
  EXPECT_LT((vec(j["f1"]) + vec(j["f2"])).norm(), 1e-12 * v.gradient.norm());
  ASSERT_TRUE(j.contains("hessian"));
  EXPECT_NEAR(j["hessian"][4][2].template get<double>(), v.hessian(4, 2), 1e-9 * v.hessian.norm());
  EXPECT_EQ(j["tangent"].size(), 12u);
}

TEST(SectionCommand, SpatialInputAndJsonFilesWork) {
  for (const char* f : {"disks_lennard_jones.yaml", "polygon_debye.json"}) {
    const CmdRun r = run(std::string(SECTIO_SOURCE_DIR) + "/examples/sections/" + f);
    ASSERT_EQ(r.code, 0) << f << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(std::isfinite(j["pi"].template get<double>()));
  }
  // Spatial input: R21 = Lambda1^T (r2 - r1) reported back.
  const CmdRun r = run(std::string(SECTIO_SOURCE_DIR) + "/examples/sections/disks_lennard_jones.yaml");
  const auto j = nlohmann::json::parse(r.out);
  const potential::Vec3 R = so3::exp<double>(potential::Vec3(0, 0, 0.3)).transpose() *
                            potential::Vec3(0.1, 1.4, 0.2);
  EXPECT_LT((vec(j["R21"]) - R).norm(), 1e-12);
  EXPECT_LT(potential::balance_error(
                (potential::Vec12() << vec(j["f1"]), vec(j["m1"]), vec(j["f2"]), vec(j["m2"]))
                    .finished(),
                potential::Vec3(0.1, 1.4, 0.2)),
            1e-12);
}

TEST(SectionCommand, BadFilesNameFileLineKeyAndExitTwo) {
  struct Bad {
    std::string text, key;
    int line;
  };
  const std::vector<Bad> bad = {
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: -1}\n"
       "law: {type: power, k: -1, m: 6}\nR21: [0, 2, 0]\n",
       "section2", 2},
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.5}\n"
       "law: {type: powr, k: -1, m: 6}\nR21: [0, 2, 0]\n",
       "law.type", 3},
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.5}\n"
       "law: {type: power, k: -1, m: 6}\nR21: [0, 2]\n",
       "R21", 4},
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.5}\n"
       "law: {type: power, k: -1, m: 6}\nR21: [0, 2, 0]\nresolutoin: 3\n",
       "resolutoin", 5},
      {"section1: {shape: circle, radius: 0.5}\nsection2:\n  shape: polygon\n"
       "  points: [[0, 0], [1, 0], [2, 0]]\nlaw: {type: power, k: -1, m: 6}\nR21: [0, 2, 0]\n",
       "section2.points", 4},
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.5}\n"
       "law: {type: debye, k: 1, debye_length: abc}\nR21: [0, 2, 0]\n",
       "law.debye_length", 3},
      {"section1: {shape: circle, radius: 0.5}\nlaw: {type: power, k: -1, m: 6}\nR21: [0, 2, 0]\n",
       "section2", 1},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string file = write_temp("bad" + std::to_string(i) + ".yaml", bad[i].text);
    const CmdRun r = run(file);
    EXPECT_EQ(r.code, 2) << bad[i].text;
    EXPECT_NE(r.err.find(file + ":" + std::to_string(bad[i].line) + ":"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(bad[i].key), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const CmdRun missing = run("/nonexistent/file.yaml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/file.yaml"), std::string::npos);
  const CmdRun syntax = run(write_temp("syntax.yaml", "section1: {shape: circle\n"));
  EXPECT_EQ(syntax.code, 2);
}

TEST(SectionCommand, TableOptionWritesLoadableTable) {
  const std::string file = write_temp(
      "disks.yaml",
      "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n"
      "law: {type: power, k: -1.0, m: 6}\nR21: [0.3, 1.6, 0.5]\nPsi21: [0.4, 0.2, -0.6]\n"
      "resolution: 6\n");
  const std::string table = (std::filesystem::temp_directory_path() / "sectio_cmd_table.json").string();
  std::ostringstream out, err;
  ASSERT_EQ(app::run_section_command(file, false, table, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  const double pi = j["pi"].template get<double>(), tpi = j["table"]["pi"].template get<double>();
  EXPECT_NEAR(tpi, pi, 5e-3 * std::abs(pi));  // fit error of the default grid
  const auto back = potential::TabulatedLaw::load(table);
  EXPECT_NEAR(back.evaluate(potential::Vec3(0.3, 1.6, 0.5), potential::Vec3(0.4, 0.2, -0.6), false).pi,
              tpi, 1e-13 * std::abs(tpi));
  // Non-circular sections cannot be tabulated in the reduced coordinates: error, exit 2.
  const std::string bad = std::string(SECTIO_SOURCE_DIR) + "/examples/sections/ellipse_rectangle_vdw.yaml";
  std::ostringstream o2, e2;
  EXPECT_EQ(app::run_section_command(bad, false, table, o2, e2), 2);
  EXPECT_NE(e2.str().find("circular"), std::string::npos) << e2.str();
}

namespace {
const char* kDisks =
    "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4, density: 1.5}\n"
    "law: {type: power, k: -1.0, m: 6}\n";
CmdRun run_text(const std::string& name, const std::string& text, bool hessian = false) {
  return run(write_temp(name, text), hessian);
}
}  // namespace

// Key `ssip`: the closed-form disk laws through the command, checked against the library
// laws (independent construction), against the quadrature law in their ranges of validity,
// and by finite differences of the printed forces.
TEST(SectionCommand, SsipLargeSeparationIsReachableAndAccurateFarAway) {
  const potential::Vec3 R(1.5, 4.0, -2.5), Psi(0.3, -0.8, 0.5);  // d = 5 = 5.6 (R1 + R2)
  const std::string pose = "R21: [1.5, 4.0, -2.5]\nPsi21: [0.3, -0.8, 0.5]\n";
  const CmdRun r = run_text("ls.yaml", std::string(kDisks) + pose + "ssip: large_separation\n", true);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ssip"], "disk_large_separation");
  const section::CrossSection s1{section::circle(0.5), {}}, s2{section::circle(0.4), {1.5}};
  const auto phi = potential::MoleculePotential::power(-1.0, 6);
  const auto law = potential::DiskLargeSeparationLaw::from_sections(s1, s2, phi, 2);
  const potential::LawValue v = law.evaluate(R, Psi, true);
  EXPECT_NEAR(j["pi"].template get<double>(), v.pi, 1e-13 * std::abs(v.pi));
  EXPECT_LT((vec(j["F2"]) - v.gradient.head<3>()).norm(), 1e-12 * v.gradient.norm());
  EXPECT_NEAR(j["hessian"][1][4].template get<double>(), v.hessian(1, 4), 1e-12 * v.hessian.norm());
  // Far away the closed form is within its O((R/d)^4) error of the quadrature value the
  // command reports next to it, and that value is the library's order-6 quadrature law.
  const double quad = j["quadrature"]["pi"].template get<double>();
  EXPECT_NEAR(quad, potential::MolecularLaw(s1, s2, phi, 6).evaluate(R, Psi, false).pi,
              1e-12 * std::abs(quad));
  // Truncation after the second moments: the next term is O((R/d)^4) ~ 1e-2 (m^2 R^2/d^2)^2 / m^2.
  EXPECT_NEAR(v.pi / quad, 1.0, 5e-3);
  // The point-pair variant (terms: 0) is worse by about the second-moment correction.
  const CmdRun r0 = run_text(
      "ls0.yaml", std::string(kDisks) + pose + "ssip: {type: large_separation, terms: 0}\n");
  ASSERT_EQ(r0.code, 0) << r0.err;
  const double pi0 = nlohmann::json::parse(r0.out)["pi"].template get<double>();
  EXPECT_GT(std::abs(pi0 / quad - 1), 3 * std::abs(v.pi / quad - 1));
  // F2 = dpi/dR21 printed by the command against central differences of printed pi.
  const double h = 1e-5;
  auto pi_at = [&](double y) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "R21: [1.5, %.17g, -2.5]\nPsi21: [0.3, -0.8, 0.5]\n", y);
    const CmdRun q = run_text("lsfd.yaml", std::string(kDisks) + buf + "ssip: large_separation\n");
    return nlohmann::json::parse(q.out)["pi"].template get<double>();
  };
  EXPECT_NEAR(vec(j["F2"])(1), (pi_at(4.0 + h) - pi_at(4.0 - h)) / (2 * h),
              1e-6 * std::abs(vec(j["F2"])(1)));
}

TEST(SectionCommand, SsipSmallGapMatchesPublishedLawAndQuadratureNearContact) {
  // Coplanar parallel disks R = 0.5 at gap g = 0.02 (g/R = 0.04).
  const std::string text =
      "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.5}\n"
      "law: {type: power, k: -2.0, m: 6}\nR21: [0, 1.02, 0]\nssip: small_gap\nresolution: 4\n";
  const CmdRun r = run_text("sg.yaml", text);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ssip"], "disk_small_gap_vdw");
  // Grill, Wall & Meier 2020 (IJNME 121:2285), small-separation disk-disk law as coded in 4C:
  // pi = k rho1 rho2 2 pi / (m-2)^2 sqrt(2 R1 R2/(R1+R2)) C_m g^(3.5-m),
  // C_m = Gamma(m-3.5) Gamma((m-1)/2) / (Gamma(m-2) Gamma(m/2-1)).
  const double m = 6, g = 0.02, Reff = 0.25;
  const double Cm = std::tgamma(m - 3.5) * std::tgamma(0.5 * (m - 1)) /
                    (std::tgamma(m - 2) * std::tgamma(0.5 * m - 1));
  const double published = -2.0 * 2 * M_PI / ((m - 2) * (m - 2)) * std::sqrt(2 * Reff) * Cm *
                           std::pow(g, 3.5 - m);
  EXPECT_NEAR(j["pi"].template get<double>(), published, 1e-12 * std::abs(published));
  // (Its asymptotic accuracy against a resolved disk-disk integral is tested in
  // test_disk_closed_form.cpp; the polar quadrature itself is under-resolved this close to
  // contact, so the printed quadrature value is only checked to be present and finite.)
  EXPECT_TRUE(std::isfinite(j["quadrature"]["pi"].template get<double>()));
  // The force is along R21 and attractive-side signed like dpi/dd.
  const potential::Vec3 F = vec(j["F2"]);
  EXPECT_NEAR(F(1), -2.5 * published / g, 1e-9 * std::abs(F(1)));
}

TEST(SectionCommand, SsipTableFileRoundTripsThroughTheCommand) {
  const std::string pose = "R21: [0.3, 1.6, 0.5]\nPsi21: [0.4, 0.2, -0.6]\n";
  const std::string table =
      (std::filesystem::temp_directory_path() / "sectio_molecular_ssip_table.json").string();
  std::ostringstream out, err;
  ASSERT_EQ(app::run_section_command(write_temp("tb.yaml", std::string(kDisks) + pose), false,
                                     table, out, err),
            0)
      << err.str();
  const double tpi = nlohmann::json::parse(out.str())["table"]["pi"].template get<double>();
  // Relative file name: resolved against the section file's folder (the temp dir here).
  const CmdRun r = run_text("tb2.yaml", std::string(kDisks) + pose +
                                            "ssip: {type: table, file: sectio_molecular_ssip_table.json}\n");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ssip"], "tabulated");
  EXPECT_NEAR(j["pi"].template get<double>(), tpi, 1e-13 * std::abs(tpi));
  EXPECT_NEAR(j["pi"].template get<double>(), j["quadrature"]["pi"].template get<double>(),
              5e-3 * std::abs(tpi));
}

TEST(SectionCommand, SsipBadChoicesNameTheKeyAndExitTwo) {
  struct Bad {
    std::string text, key, words;
  };
  const std::string disks = kDisks, pose = "R21: [0, 2, 0]\n";
  const std::vector<Bad> bad = {
      {disks + pose + "ssip: multipole\n", "ssip", "unknown ssip law"},
      {disks + pose + "ssip: {type: large_separation, terms: 1}\n", "ssip.terms", "must be 0"},
      {disks + pose + "ssip: table\n", "ssip", "file"},
      {disks + pose + "ssip: {type: table, file: /nonexistent/t.json}\n", "ssip.file", "does not exist"},
      {"section1: {shape: ellipse, a: 0.5, b: 0.3}\nsection2: {shape: circle, radius: 0.4}\n"
       "law: {type: power, k: -1, m: 6}\n" + pose + "ssip: large_separation\n",
       "ssip", "circular"},
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n"
       "law: {type: debye, k: 1, debye_length: 0.5}\n" + pose + "ssip: large_separation\n",
       "ssip", "power law"},
      {"section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n"
       "law: {type: coulomb, k: 1}\n" + pose + "ssip: small_gap\n",
       "ssip", "m > 3.5"},
      {disks + "R21: [0, 0.8, 0]\nssip: small_gap\n", "ssip", "overlap"},
  };
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const CmdRun r = run_text("ssipbad" + std::to_string(i) + ".yaml", bad[i].text);
    EXPECT_EQ(r.code, 2) << bad[i].text;
    EXPECT_NE(r.err.find(bad[i].key), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(bad[i].words), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(":5:"), std::string::npos) << r.err;  // line of the ssip key
    EXPECT_TRUE(r.out.empty());
  }
}
