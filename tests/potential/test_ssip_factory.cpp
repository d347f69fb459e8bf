// The SSIP law factory (potential/ssip_factory.hpp) and the shared YAML law input
// (io/ssip_input.hpp): every kind builds the law it names, wrong combinations are refused
// with a message, and the `ssip` mapping (small_gap regularization, quadratic tensors) is read
// with the line and key of each error; end to end through evaluate_section_text.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "app/section_command.hpp"
#include "io/ssip_input.hpp"
#include "potential/disk_closed_form_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/ssip_factory.hpp"

using namespace sectio;
using potential::SsipDefinition;
using Kind = potential::SsipDefinition::Kind;
using RK = potential::GapRegularization::Kind;

namespace {
const section::CrossSection kDisk1{section::circle(0.5), {}}, kDisk2{section::circle(0.4), {1.5}};

SsipDefinition definition(Kind kind, const potential::MoleculePotential& phi) {
  SsipDefinition d;
  d.kind = kind;
  d.potential = phi;
  return d;
}
std::string refusal(const SsipDefinition& d, const section::CrossSection& s1,
                    const section::CrossSection& s2) {
  try {
    potential::make_ssip_law(d, s1, s2);
  } catch (const potential::SsipDefinitionError& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(SsipFactory, EveryKindBuildsTheLawItNames) {
  const auto vdw = potential::MoleculePotential::power(-1.0, 6);
  EXPECT_EQ(potential::make_ssip_law(definition(Kind::Quadrature, vdw), kDisk1, kDisk2)->name(),
            "molecular");
  EXPECT_EQ(
      potential::make_ssip_law(definition(Kind::LargeSeparation, vdw), kDisk1, kDisk2)->name(),
      "disk_large_separation");
  EXPECT_EQ(potential::make_ssip_law(definition(Kind::SmallGap, vdw), kDisk1, kDisk2)->name(),
            "disk_small_gap_vdw");
  const auto lj = potential::MoleculePotential::lennard_jones(0.2, 0.05);
  const auto law = potential::make_ssip_law(definition(Kind::SmallGap, lj), kDisk1, kDisk2);
  EXPECT_EQ(law->name(), "disk_small_gap");
  // The factory's small-gap LJ law is the library's (same prefactors, same densities).
  const potential::DiskSmallGapLaw ref(potential::DiskSmallGapLaw::power_terms(lj), 1.0, 0.5, 1.5,
                                       0.4);
  const potential::Vec3 R(0.1, 0.92, 0.05);
  EXPECT_EQ(law->evaluate(R, potential::Vec3::Zero(), false).pi,
            ref.evaluate(R, potential::Vec3::Zero(), false).pi);
  SsipDefinition q = definition(Kind::Quadratic, vdw);
  q.C_R = potential::Vec3(1, 2, 3).asDiagonal();
  q.C_Psi = potential::Mat3::Identity();
  EXPECT_EQ(potential::make_ssip_law(q, kDisk1, kDisk2)->name(), "quadratic");
  // With a regularization the small-gap law is finite in penetration.
  SsipDefinition r = definition(Kind::SmallGap, lj);
  r.regularization = {RK::ConstantForce, 0.01};
  const auto reg = potential::make_ssip_law(r, kDisk1, kDisk2);
  EXPECT_TRUE(std::isfinite(reg->evaluate(potential::Vec3(0, 0.5, 0), {}, false).pi));
}

TEST(SsipFactory, WrongCombinationsAreRefusedWithAMessage) {
  const auto vdw = potential::MoleculePotential::power(-1.0, 6);
  const section::CrossSection ellipse{section::ellipse(0.5, 0.3), {}};
  const section::CrossSection ring{section::annulus(0.5, 0.2), {}};
  struct Bad {
    SsipDefinition d;
    section::CrossSection s1;
    std::string words;
  };
  SsipDefinition reg_quad = definition(Kind::Quadrature, vdw);
  reg_quad.regularization = {RK::LinearForce, 0.01};
  SsipDefinition reg_zero = definition(Kind::SmallGap, vdw);
  reg_zero.regularization = {RK::LinearForce, 0.0};
  SsipDefinition table = definition(Kind::Table, vdw);
  table.table_file = "/nonexistent/table.json";
  SsipDefinition quad = definition(Kind::Quadratic, vdw);  // C_R = 0: not positive definite
  const std::vector<Bad> bad = {
      {definition(Kind::LargeSeparation, vdw), ellipse, "circular"},
      {definition(Kind::SmallGap, vdw), ring, "no annulus"},
      {definition(Kind::SmallGap, potential::MoleculePotential::coulomb(1.0)), kDisk1, "m > 3.5"},
      {definition(Kind::SmallGap, potential::MoleculePotential::debye(1.0, 0.2)), kDisk1, "debye"},
      {definition(Kind::SmallGap, potential::MoleculePotential::power(-1.0, 6, 0.1)), kDisk1,
       "x_reg"},
      {definition(Kind::LargeSeparation, potential::MoleculePotential::lennard_jones(1, 0.1)),
       kDisk1, "single power law"},
      {reg_quad, kDisk1, "small_gap only"},
      {reg_zero, kDisk1, "g_reg must be"},
      {table, kDisk1, "does not exist"},
      {quad, kDisk1, "positive definite"},
  };
  for (const Bad& b : bad) {
    const std::string what = refusal(b.d, b.s1, kDisk2);
    EXPECT_NE(what.find(b.words), std::string::npos) << what;
  }
}

namespace {
SsipDefinition read(const std::string& yaml) {
  const YAML::Node root = YAML::Load(yaml);
  return io::read_ssip_choice(root["ssip"], "ssip", "/base");
}
// "LINE: key: message" of the reader's refusal.
std::string read_error(const std::string& yaml) {
  try {
    read(yaml);
  } catch (const io::SsipInputError& e) {
    return std::to_string(e.line()) + ": " + e.key() + ": " + e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(SsipInput, ReadsRegularizationAndQuadraticTensors) {
  EXPECT_EQ(read("x: 1\n").kind, Kind::Quadrature);
  SsipDefinition d = read("ssip: small_gap\n");
  EXPECT_EQ(d.kind, Kind::SmallGap);
  EXPECT_EQ(d.regularization.kind, RK::None);
  d = read("ssip: {type: small_gap, g_reg: 0.02}\n");
  EXPECT_EQ(d.regularization.kind, RK::LinearForce);  // the default with g_reg
  EXPECT_EQ(d.regularization.g_reg, 0.02);
  d = read("ssip:\n  type: small_gap\n  g_reg: 0.05\n  regularization: constant_force\n");
  EXPECT_EQ(d.regularization.kind, RK::ConstantForce);
  EXPECT_EQ(d.regularization.g_reg, 0.05);
  d = read("ssip: {type: quadratic, C_R: [1, 2, 3], C_Psi: [[2, 0.5, 0], [0.5, 3, 0], [0, 0, 4]]}");
  EXPECT_EQ(d.kind, Kind::Quadratic);
  EXPECT_EQ(d.C_R, potential::Mat3(potential::Vec3(1, 2, 3).asDiagonal()));
  EXPECT_EQ(d.C_Psi(0, 1), 0.5);
  EXPECT_EQ(d.C_Psi(1, 0), 0.5);
  EXPECT_EQ(d.C_Psi(2, 2), 4.0);
  EXPECT_EQ(read("ssip: {type: table, file: t.json}\n").table_file, "/base/t.json");
  EXPECT_EQ(read("ssip: {type: table, file: /abs/t.json}\n").table_file, "/abs/t.json");
}

TEST(SsipInput, BadSsipMappingsNameLineAndKey) {
  struct Bad {
    std::string yaml, where;
  };
  const std::vector<Bad> bad = {
      {"a: 1\nssip: {type: small_gap, g_reg: -0.1}\n", "2: ssip.g_reg: must be positive"},
      {"ssip:\n  type: small_gap\n  g_reg: 0.1\n  regularization: cubic\n",
       "4: ssip.regularization: unknown regularization 'cubic'"},
      {"ssip:\n  type: small_gap\n  regularization: linear_force\n",
       "3: ssip.regularization: needs g_reg"},
      {"ssip: {type: large_separation, g_reg: 0.1}\n", "1: ssip.g_reg: unknown key"},
      {"ssip: quadratic\n", "1: ssip: a quadratic law needs its tensors"},
      {"ssip:\n  type: quadratic\n  C_R: [1, 2]\n  C_Psi: [1, 1, 1]\n",
       "3: ssip.C_R: expected 3 numbers"},
      {"ssip:\n  type: quadratic\n  C_R: [1, 1, 1]\n", "2: ssip.C_Psi: expected 3 numbers"},
      {"ssip:\n  type: quadratic\n  C_R: [[1, 0, 0], [0, 1], [0, 0, 1]]\n  C_Psi: [1, 1, 1]\n",
       "3: ssip.C_R: expected a list of 3 numbers"},
      {"ssip:\n  type: quadratic\n  C_R: [1, x, 1]\n  C_Psi: [1, 1, 1]\n",
       "3: ssip.C_R: expected a finite number"},
      {"ssip: {type: cubic}\n", "1: ssip.type: unknown ssip law 'cubic'"},
  };
  for (const Bad& b : bad)
    EXPECT_NE(read_error(b.yaml).find(b.where), std::string::npos)
        << read_error(b.yaml) << "\nwanted: " << b.where;
}

TEST(SsipInput, SectionFileEndToEndRegularizedSmallGapAndQuadratic) {
  const std::string disks =
      "section1: {shape: circle, radius: 0.5}\nsection2: {shape: circle, radius: 0.4}\n";
  // Penetrating disks (g = -0.1): finite with g_reg, equal to the library law.
  const std::string lj = "law: {type: lennard_jones, epsilon: 0.2, sigma: 0.05}\n";
  const nlohmann::json j = app::evaluate_section_text(
      disks + lj + "R21: [0, 0.8, 0]\nssip: {type: small_gap, g_reg: 0.02}\nresolution: 2\n",
      "pen.yaml", true, "");
  EXPECT_EQ(j["ssip"], "disk_small_gap");
  const potential::DiskSmallGapLaw ref(potential::DiskSmallGapLaw::power_terms(
                                           potential::MoleculePotential::lennard_jones(0.2, 0.05)),
                                       1, 0.5, 1, 0.4, {RK::LinearForce, 0.02});
  const potential::LawValue v = ref.evaluate(potential::Vec3(0, 0.8, 0), {}, false);
  EXPECT_NEAR(j["pi"].get<double>(), v.pi, 1e-14 * std::abs(v.pi));
  EXPECT_NEAR(j["F2"][1].get<double>(), v.gradient(1), 1e-14 * std::abs(v.gradient(1)));
  // Without g_reg the same file is the documented overlap error at the ssip line.
  try {
    app::evaluate_section_text(disks + lj + "R21: [0, 0.8, 0]\nssip: small_gap\n", "pen.yaml",
                               false, "");
    ADD_FAILURE() << "accepted";
  } catch (const app::SectionInputError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.key(), "ssip");
    EXPECT_NE(e.message().find("overlap"), std::string::npos) << e.what();
  }
  // Quadratic law: pi = 1/2 R.C_R R (Psi21 = 0); no quadrature comparison.
  const nlohmann::json q =
      app::evaluate_section_text(disks +
                                     "law: {type: power, k: -1, m: 6}\nR21: [0.1, 0.2, 0.3]\n"
                                     "ssip: {type: quadratic, C_R: [1, 2, 3], C_Psi: [1, 1, 1]}\n",
                                 "quad.yaml", false, "");
  EXPECT_EQ(q["ssip"], "quadratic");
  EXPECT_NEAR(q["pi"].get<double>(), 0.5 * (0.01 + 2 * 0.04 + 3 * 0.09), 1e-15);
  EXPECT_FALSE(q.contains("quadrature"));
  // A non-positive-definite tensor is reported at the ssip line.
  try {
    app::evaluate_section_text(disks +
                                   "law: {type: power, k: -1, m: 6}\nR21: [0.1, 0.2, 0.3]\n"
                                   "ssip: {type: quadratic, C_R: [1, -2, 3], C_Psi: [1, 1, 1]}\n",
                               "quad.yaml", false, "");
    ADD_FAILURE() << "accepted";
  } catch (const app::SectionInputError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.message().find("positive definite"), std::string::npos) << e.what();
  }
}
