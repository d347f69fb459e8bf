// Bad input of the laws of one's own (issue 19.5): every new key of {type: formula} and
// {type: spline}, in model files (FILE:LINE:COL: key path: message) and section files; a
// formula that does not parse or divides by zero is shown with a caret under the character.
// The expected column is found independently: the formula's text searched in its source line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/section_command.hpp"
#include "io/model_reader.hpp"

using sectio::io::InputError;
namespace fs = std::filesystem;

namespace {

const std::string kModel = R"~~~(beams:
  - name: A
    geometry: {type: line, start: [0, 0, 0], end: [1, 0, 0]}
    elements: 2
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 1.0e3, poisson_ratio: 0.3}
  - name: B
    geometry: {type: line, start: [0, 0.3, 0], end: [1, 0.3, 0]}
    elements: 2
    section: {shape: circle, radius: 0.05}
    material: {youngs_modulus: 1.0e3, poisson_ratio: 0.3}
supports:
  - {beam: A, at: start, fix: all}
  - {beam: B, at: start, fix: all}
interactions:
  - between: [A, B]
    potential: )~~~";
constexpr int kPotentialLine = 17;

// The model with `potential` (and more lines after it) read from `folder`/m.yaml; the
// InputError's text, or "" if it was read.
std::string model_error(const std::string& potential, const std::string& folder = "") {
  try {
    if (folder.empty()) {
      sectio::io::read_model_string(kModel + potential + "\n", "m.yaml");
    } else {
      std::ofstream(folder + "/m.yaml") << kModel << potential << "\n";
      sectio::io::read_model_file(folder + "/m.yaml");
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct FormulaCase {
  std::string potential;  // the value of `potential:` on its line
  std::string formula;    // the formula text as it stands in that line
  int offset;             // of the bad character in the formula
  std::string message;
};

}  // namespace

TEST(CustomLawInput, FormulaErrorsAreLocatedWithACaret) {
  const std::vector<FormulaCase> cases = {
      {R"~({type: formula, formula: "-A/x^6 +* B", parameters: {A: 1, B: 2}})~", "-A/x^6 +* B", 8,
       "expected a number, a name or '(', found '*'"},
      {R"~({type: formula, formula: '4*e*((s/x)^12 - (s/x)^6', parameters: {e: 1, s: 0.1}})~",
       "4*e*((s/x)^12 - (s/x)^6", 23, "expected ')' to close the '(' here, found the end"},
      {R"~({type: formula, formula: -A/x^6 + sigm, parameters: {A: 1}})~", "-A/x^6 + sigm", 9,
       "unknown name 'sigm' (known: x, pi, A;"},
      {R"~({type: formula, formula: "2x"})~", "2x", 1,
       "unexpected 'x' after a complete expression (a missing operator?)"},
      {R"~({type: formula, formula: "3 * exp x"})~", "3 * exp x", 4,
       "'exp' is a function: write exp(...)"},
      {R"~({type: formula, formula: "1/(x - 1)"})~", "1/(x - 1)", 1,
       "the division here is a division by zero at x = 1 (no x_reg: every x > 0 is evaluated"},
      {R"~({type: formula, formula: "log(x - 2)", x_reg: 0.5})~", "log(x - 2)", 0,
       "the log here is taken of a negative number (-1.5) at x = 0.5 (x >= x_reg are evaluated)"},
      {R"~({type: formula, formula: "1e+ / x"})~", "1e+ / x", 3,
       "expected the digits of an exponent"},
      {R"~({type: formula, formula: "pow(x)"})~", "pow(x)", 0, "pow takes 2 arguments, got 1"},
      {R"~({type: formula, formula: "x / (1 - 1)"})~", "x / (1 - 1)", 2, "division by zero"},
      {R"~({type: formula, formula: "x # 2"})~", "x # 2", 2,
       "unexpected '#' after a complete expression"},
      {R"~({type: formula, formula: "exp(1000) * x"})~", "exp(1000) * x", 0,
       "the exp value of constants here is not finite"},
      {R"~({type: formula, formula: "exp(1/x)", x_reg: 1.0e-3})~", "exp(1/x)", 0,
       "the exp here is not finite (its value) at x = 0.001"},
  };
  for (const FormulaCase& c : cases) {
    const std::string e = model_error(c.potential);
    const std::string line = "    potential: " + c.potential;
    const std::size_t at = line.find(c.formula);
    ASSERT_NE(at, std::string::npos);
    const std::string where = "m.yaml:" + std::to_string(kPotentialLine) + ":" +
                              std::to_string(at + 1 + c.offset) +
                              ": interactions[0].potential.formula: ";
    EXPECT_EQ(e.rfind(where, 0), 0u) << e << "\nexpected: " << where;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
    const std::string caret = "\n  " + c.formula + "\n" + std::string(2 + c.offset, ' ') + "^";
    EXPECT_NE(e.find(caret), std::string::npos) << e << "\nexpected caret:" << caret;
  }
  // an empty formula: the caret at its start
  EXPECT_NE(model_error(R"~({type: formula, formula: ""})~").find("empty formula\n  \n  ^"),
            std::string::npos);
  // in a sum: the term's key path
  const std::string s = model_error(
      R"~({type: sum, terms: [{type: power, k: 1, m: 12}, {type: formula, formula: "-1/x^6 +"}]})~");
  EXPECT_NE(s.find("m.yaml:17:"), std::string::npos) << s;
  EXPECT_NE(s.find("interactions[0].potential.terms[1].formula: expected a number, a name or "
                   "'(', found the end\n  -1/x^6 +\n          ^"),
            std::string::npos)
      << s;
}

TEST(CustomLawInput, EveryFormulaKeyIsChecked) {
  const std::string at = "m.yaml:17:";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{type: formula}", "interactions[0].potential.formula: missing or not a string"},
      {"{type: formula, formula: [1, 2]}",
       "interactions[0].potential.formula: missing or not a string"},
      {"{type: formula, formula: \"A/x\", parameters: [1]}",
       "interactions[0].potential.parameters: missing or not a mapping"},
      {"{type: formula, formula: \"A/x\", parameters: {2A: 1}}",
       "interactions[0].potential.parameters.2A: a parameter name is a letter or '_'"},
      {"{type: formula, formula: \"A/x\", parameters: {exp: 1}}",
       "interactions[0].potential.parameters.exp: 'exp' is the variable, a constant or a "
       "function"},
      {"{type: formula, formula: \"x/x\", parameters: {x: 1}}",
       "interactions[0].potential.parameters.x: 'x' is the variable"},
      {"{type: formula, formula: \"A/x\", parameters: {A: abc}}",
       "interactions[0].potential.parameters.A: expected a finite number"},
      {"{type: formula, formula: \"A/x\", parameters: {A: .inf}}",
       "interactions[0].potential.parameters.A: expected a finite number"},
      {"{type: formula, formula: \"A/x\", parameters: {A: 1, B: 2}}",
       "interactions[0].potential.parameters.B: parameter 'B' is not used in the formula"},
      {"{type: formula, formula: \"A/x\", parameters: {A: 1, A: 2}}",
       "interactions[0].potential.parameters.A: duplicated key"},
      {"{type: formula, formula: \"1/x\", params: {}}",
       "interactions[0].potential.params: unknown key"},
      {"{type: formula, formula: \"1/x\", x_reg: -1}",
       "interactions[0].potential.x_reg: must be >= 0"},
      {"{type: formulas, formula: \"1/x\"}",
       "interactions[0].potential.type: unknown law type 'formulas' (power, coulomb, steric, "
       "lennard_jones, debye, soft_exponential, formula, spline, sum)"},
  };
  for (const auto& [potential, message] : cases) {
    const std::string e = model_error(potential);
    EXPECT_EQ(e.rfind(at, 0), 0u) << e;
    EXPECT_NE(e.find(message), std::string::npos) << e << "\nexpected: " << message;
    // a column after the line
    EXPECT_TRUE(e.size() > at.size() && std::isdigit(static_cast<unsigned char>(e[at.size()])))
        << e;
  }
  // a formula that is too long
  std::string longf = "x";
  while (longf.size() < 4100) longf += "+x";
  EXPECT_NE(model_error("{type: formula, formula: \"" + longf + "\"}")
                .find("the formula is longer than 4000 characters"),
            std::string::npos);
  // nesting beyond the limit (a fuzzer's input) is refused, not a stack overflow
  const std::string deep = std::string(1000, '(') + "x" + std::string(1000, ')');
  EXPECT_NE(model_error("{type: formula, formula: \"" + deep + "\"}").find("nests deeper than"),
            std::string::npos);
  const std::string fifty = std::string(50, '(') + "1/x" + std::string(50, ')');
  EXPECT_EQ(model_error("{type: formula, formula: \"" + fifty + "\"}"), "");
  // a closed-form law has no formula
  const std::string closed =
      model_error("{type: formula, formula: \"-1/x^6\"}\n    ssip: small_gap");
  EXPECT_NE(closed.find("a formula or table law has no closed form (use quadrature)"),
            std::string::npos)
      << closed;
}

TEST(CustomLawInput, EverySplineKeyIsChecked) {
  const fs::path dir = fs::temp_directory_path() / ("sectio_spline_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string good = "[[0.1, 5], [0.2, 1], [0.4, -0.5], [0.8, -0.1], [1.6, 0]]";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{type: spline, x_reg: 0.1}",
       "interactions[0].potential.samples: give the (x, Phi) samples either inline"},
      {"{type: spline, samples: " + good + ", file: a.csv, x_reg: 0.1}",
       "interactions[0].potential.file: give the (x, Phi) samples either inline"},
      {"{type: spline, samples: 3, x_reg: 0.1}",
       "interactions[0].potential.samples: expected a list of [x, Phi] pairs"},
      {"{type: spline, samples: [[0.1, 5, 1], [0.2, 1], [0.4, 0], [0.8, 0]], x_reg: 0.1}",
       "interactions[0].potential.samples[0]: expected [x, y]"},
      {"{type: spline, samples: [[0.1, 5], [0.2, x], [0.4, 0], [0.8, 0]], x_reg: 0.1}",
       "interactions[0].potential.samples[1]: expected a finite number"},
      {"{type: spline, samples: [[0.1, 5], [0.2, 1], [0.4, 0]], x_reg: 0.1}",
       "interactions[0].potential.samples: a table needs at least 4 samples"},
      {"{type: spline, samples: [[0.1, 5], [0.2, 1], [0.2, 0.5], [0.8, 0]], x_reg: 0.1}",
       "interactions[0].potential.samples[2]: sample 2: x must increase strictly"},
      {"{type: spline, samples: [[0, 5], [0.2, 1], [0.4, 0.5], [0.8, 0]], x_reg: 0.1}",
       "interactions[0].potential.samples[0]: sample 0: x must be > 0"},
      {"{type: spline, samples: [[0.1, 5], [0.2, 1], [0.4, 0.5], [0.8, 0.2]], x_reg: 0.1}",
       "interactions[0].potential.samples[3]: sample 3: beyond the last sample Phi = 0"},
      {"{type: spline, samples: " + good + "}",
       "interactions[0].potential.samples: a spline law is defined from its first sample x = "
       "0.1 on: give x_reg >= 0.1"},
      {"{type: spline, samples: " + good + ", x_reg: 0.05}",
       "interactions[0].potential.x_reg: a spline law is defined from its first sample"},
      {"{type: spline, samples: " + good + ", x_reg: 0.1, smooth: 1}",
       "interactions[0].potential.smooth: unknown key"},
      {"{type: spline, samples: " + good + ", x_reg: 0.1, smoothing: -1}",
       "interactions[0].potential.smoothing: must be >= 0 (0: the spline interpolates"},
      {"{type: spline, samples: " + good + ", x_reg: 0.1, smoothing: lots}",
       "interactions[0].potential.smoothing: expected a finite number"},
      {"{type: spline, file: nope.csv, x_reg: 0.1}",
       "interactions[0].potential.file: " + (dir / "nope.csv").string() + ": cannot open file"},
      {"{type: spline, file: bad.csv, x_reg: 0.1}",
       "interactions[0].potential.file: " + (dir / "bad.csv").string() +
           ":4: expected two finite numbers x, Phi, got '0.4 oops'"},
      {"{type: spline, file: order.csv, x_reg: 0.1}",
       "interactions[0].potential.file: " + (dir / "order.csv").string() +
           ":5: sample 2: x must increase strictly"},
      {"{type: sum, terms: [{type: spline, samples: " + good + "}]}",
       "interactions[0].potential.terms[0].samples: a spline law is defined from its first "
       "sample x = 0.1 on: give x_reg >= 0.1 on the sum"},
  };
  std::ofstream(dir / "bad.csv") << "x, phi\n0.1, 5\n0.2, 1\n0.4 oops\n0.8, 0\n";
  std::ofstream(dir / "order.csv") << "# x phi\n0.1, 5\n0.2, 1\n\n0.15, 0.5\n0.8, 0\n";
  for (const auto& [potential, message] : cases) {
    const std::string e = model_error(potential, dir.string());
    const std::string at = (dir / "m.yaml").string() + ":17:";
    EXPECT_EQ(e.rfind(at, 0), 0u) << e;
    EXPECT_NE(e.find(message), std::string::npos) << e << "\nexpected: " << message;
  }
  // a good file: header, comments, blank lines, semicolons and tabs; relative to the model
  std::ofstream(dir / "good.csv") << "x;phi  # a header\n# comment\n0.1;5\n0.2\t1\n\n0.4 -0.5\n"
                                  << "0.8, -0.1\n1.6, 0\n";
  EXPECT_EQ(model_error("{type: spline, file: good.csv, x_reg: 0.1}", dir.string()), "");
  EXPECT_EQ(
      model_error("{type: spline, file: good.csv, smoothing: 1.0e-4, x_reg: 0.1}", dir.string()),
      "");
  fs::remove_all(dir);
}

TEST(CustomLawInput, SectionFileFormulaLawIsLocatedAndEvaluated) {
  const std::string head =
      "section1: {shape: circle, radius: 0.3}\n"
      "section2: {shape: circle, radius: 0.2}\n";
  const std::string tail = "R21: [0.1, 0.7, 0.2]\nPsi21: [0.1, 0.2, 0.3]\nresolution: 4\n";
  try {
    sectio::app::evaluate_section_text(
        head + "law: {type: formula, formula: \"-1/x^6 + )\"}\n" + tail, "s.yaml", false, "");
    ADD_FAILURE() << "accepted";
  } catch (const sectio::app::SectionInputError& e) {
    const std::string line = "law: {type: formula, formula: \"-1/x^6 + )\"}";
    const std::string where =
        "s.yaml:3:" + std::to_string(line.find("-1/x^6") + 1 + 9) + ": law.formula: ";
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("found ')'\n  -1/x^6 + )\n           ^"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.column(), int(line.find("-1/x^6") + 1 + 9));
  }
  // the same pair with the built-in law and with the formula
  const auto pi = [&](const std::string& law) {
    return sectio::app::evaluate_section_text(head + "law: " + law + "\n" + tail, "s.yaml", true,
                                              "")["pi"]
        .get<double>();
  };
  const double builtin = pi("{type: lennard_jones, epsilon: 0.5, sigma: 0.1, x_reg: 0.05}");
  const double formula =
      pi("{type: formula, formula: \"4*eps*((sigma/x)^12 - (sigma/x)^6)\", parameters: {eps: 0.5, "
         "sigma: 0.1}, x_reg: 0.05}");
  EXPECT_NEAR(formula, builtin, 1e-12 * std::abs(builtin));
  // sectio section --table: the SSIP table of the formula law is the built-in law's
  const fs::path dir = fs::temp_directory_path() / ("sectio_ftable_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto table_pi = [&](const std::string& law, const std::string& name) {
    const std::string out = (dir / name).string();
    const auto j = sectio::app::evaluate_section_text(
        head + "law: " + law + "\n" + "R21: [0.1, 0.9, 0.2]\nresolution: 2\n", "s.yaml", false,
        out);
    EXPECT_TRUE(fs::exists(out));
    return j["table"]["pi"].get<double>();
  };
  const double tb = table_pi("{type: lennard_jones, epsilon: 0.5, sigma: 0.1}", "b.json");
  const double tf = table_pi(
      "{type: formula, formula: \"4*eps*((sigma/x)^12 - (sigma/x)^6)\", parameters: {eps: 0.5, "
      "sigma: 0.1}}",
      "f.json");
  EXPECT_NEAR(tf, tb, 1e-12 * std::abs(tb));
  EXPECT_NE(tb, 0.0);
  fs::remove_all(dir);
  const double spline =
      pi("{type: spline, samples: [[0.05, 3], [0.1, 0], [0.2, -0.1], [0.5, -0.01], [1.0, 0]], "
         "x_reg: 0.05}");
  EXPECT_TRUE(std::isfinite(spline));
}
