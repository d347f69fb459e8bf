// Result writers: JSON parses back with the right values, VTU/PVD are well-formed XML with
// the declared counts and arrays, and every file is replaced atomically.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/result_writer.hpp"

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;
namespace model = sectio::model;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sectio_io_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A straight beam X(s) = (s, 0, 0), s in [0, 4], 2 elements of order 2, moved rigidly:
// x = Q X + t, R = Q. Every output has a closed form.
struct RigidBeam {
  Matrix3d Q;
  Vector3d t{1.0, -2.0, 0.5};
  int sub = 4;  // curve subdivisions per element
  model::BeamSnapshot snap;

  explicit RigidBeam(double angle, Vector3d axis) {
    Q = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    snap.name = "rigid";
    for (int i = 0; i < 5; ++i) {
      const Vector3d X(1.0 * i, 0, 0);
      snap.X.push_back(X);
      snap.x.push_back(Q * X + t);
      snap.R.push_back(Q);
    }
    snap.elements = {{0, 1, 2}, {2, 3, 4}};
    // curve: per element sub + 1 points at xi = -1 + 2k/sub, shared end points
    for (int e = 0; e < 2; ++e)
      for (int k = (e == 0 ? 0 : 1); k <= sub; ++k) {
        const Vector3d X(2.0 * e + 2.0 * k / sub, 0, 0);
        snap.curve.push_back(Q * X + t);
        snap.curve_triads.push_back(Q);
      }
    for (int e = 0; e < 2; ++e)
      for (double xi : {-1 / std::sqrt(3.0), 1 / std::sqrt(3.0)}) {
        sectio::beam::GaussPointOutput g;
        g.xi = xi;
        g.weight = 1.0;
        g.position = Q * Vector3d(2.0 * e + 1 + xi, 0, 0) + t;
        g.triad = Q;
        g.Gamma = Vector3d(0.1 * e, 0.2, 0.3);
        g.Omega = Vector3d(0.4, 0.5 * e, 0.6);
        g.F = Vector3d(1, 2, 3 + e);
        g.M = Vector3d(4, 5 + e, 6);
        g.f = Q * g.F;
        g.m = Q * g.M;
        snap.gauss.push_back(g);
        snap.gauss_element.push_back(e);
      }
  }
};

model::RunResult make_result(const RigidBeam& b) {
  model::RunResult r;
  r.title = "rigid \"motion\"";
  r.status = "converged";
  r.message = "ok";
  for (int s = 1; s <= 2; ++s) {
    model::StepRecord st;
    st.step = s;
    st.load_factor = 0.5 * s;
    st.iterations = 3;
    st.residual_norms = {1.0, 1e-4, 1e-12};
    st.increment_norms = {0.3, 1e-5, 1e-13};
    st.energy = 0.25 * s;
    st.seconds = 0.01;
    r.steps.push_back(st);
  }
  r.final_state = {b.snap};
  r.reactions.push_back({"rigid", 0, Vector3d(-1, 0, 0), Vector3d(0, 0, 2)});
  return r;
}

Vector3d from_json(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// ---- a small XML check: balanced tags, and DataArray contents by Name ----------------
bool balanced_xml(const std::string& s) {
  std::vector<std::string> stack;
  const std::regex tag(R"(<(/?)([A-Za-z_][\w]*)[^>]*?(/?)>)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), tag); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    if (m[3] == "/") continue;  // <... />
    if (m[1] == "/") {
      if (stack.empty() || stack.back() != m[2]) return false;
      stack.pop_back();
    } else {
      stack.push_back(m[2]);
    }
  }
  return stack.empty() && s.rfind("<?xml", 0) == 0;
}

std::vector<double> data_array(const std::string& s, const std::string& name) {
  const std::regex re("<DataArray[^>]*Name=\"" + name + "\"[^>]*>([^<]*)</DataArray>");
  std::smatch m;
  if (!std::regex_search(s, m, re)) return {};
  std::istringstream in(m[1].str());
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

int attribute(const std::string& s, const std::string& name) {
  const std::regex re(name + "=\"(\\d+)\"");
  std::smatch m;
  return std::regex_search(s, m, re) ? std::stoi(m[1].str()) : -1;
}

}  // namespace

TEST(ResultJson, ParsesBackWithClosedFormValues) {
  const RigidBeam b(2.5, Vector3d(1, 2, -1));
  const fs::path dir = fresh_dir("json");
  const std::string path = (dir / "result.json").string();
  sectio::io::write_result_json(path, make_result(b));
  const auto j = nlohmann::json::parse(slurp(path));  // throws on invalid JSON
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["title"], "rigid \"motion\"");
  ASSERT_EQ(j["steps"].size(), 2u);
  EXPECT_EQ(j["steps"][1]["load_factor"].get<double>(), 1.0);
  EXPECT_EQ(j["steps"][1]["residual_norms"][2].get<double>(), 1e-12);  // full precision
  ASSERT_EQ(j["final_state"].size(), 1u);
  const auto& nodes = j["final_state"][0]["nodes"];
  ASSERT_EQ(nodes.size(), 5u);
  const Vector3d axis = Vector3d(1, 2, -1).normalized();
  for (std::size_t i = 0; i < 5; ++i) {
    const Vector3d X(1.0 * i, 0, 0);
    EXPECT_LT((from_json(nodes[i]["reference_position"]) - X).norm(), 1e-15);
    EXPECT_LT((from_json(nodes[i]["position"]) - (b.Q * X + b.t)).norm(), 1e-14);
    EXPECT_LT((from_json(nodes[i]["displacement"]) - (b.Q * X + b.t - X)).norm(), 1e-14);
    EXPECT_LT((from_json(nodes[i]["rotation_vector"]) - 2.5 * axis).norm(), 1e-12);
    const auto& q = nodes[i]["quaternion"];
    EXPECT_NEAR(q[0].get<double>(), std::cos(1.25), 1e-14);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(q[c + 1].get<double>(), std::sin(1.25) * axis(c), 1e-14);
  }
  const auto& gp = j["final_state"][0]["gauss_points"];
  ASSERT_EQ(gp.size(), 4u);
  EXPECT_EQ(gp[3]["element"], 1);
  EXPECT_EQ(from_json(gp[3]["F"]), Vector3d(1, 2, 4));
  EXPECT_EQ(from_json(gp[2]["Omega"]), Vector3d(0.4, 0.5, 0.6));
  EXPECT_EQ(j["final_state"][0]["elements"][1], nlohmann::json({2, 3, 4}));
  EXPECT_EQ(from_json(j["reactions"][0]["moment"]), Vector3d(0, 0, 2));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  fs::remove_all(dir);
}

TEST(ResultJson, RotationVectorStaysWithinPi) {
  // a rotation by 4 rad about a is the rotation by 2 pi - 4 about -a
  const RigidBeam b(4.0, Vector3d(0, 0, 1));
  const auto j = sectio::io::result_to_json(make_result(b));
  const Vector3d psi = from_json(j["final_state"][0]["nodes"][0]["rotation_vector"]);
  EXPECT_LE(psi.norm(), M_PI);
  EXPECT_LT((psi - Vector3d(0, 0, -(2 * M_PI - 4.0))).norm(), 1e-12);
  EXPECT_GE(j["final_state"][0]["nodes"][0]["quaternion"][0].get<double>(), 0.0);
}

TEST(VtuSeries, WellFormedFilesWithDeclaredArrays) {
  const RigidBeam b(0.7, Vector3d(0, 1, 1));
  const fs::path dir = fresh_dir("vtu");
  sectio::io::VtuSeriesWriter w((dir / "out").string(), "run");
  for (int s = 1; s <= 3; ++s) w.write_step(s, 0.25 * s, {b.snap});
  ASSERT_EQ(w.last_files().size(), 3u);

  const std::string pvd = slurp(w.pvd_path());
  EXPECT_TRUE(balanced_xml(pvd));
  const std::regex ds(R"re(<DataSet timestep="([^"]+)" group="" part="(\d)" name="(\w+)" file="([^"]+)"/>)re");
  int count = 0;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), ds); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    EXPECT_EQ(std::stoi(m[2].str()), count % 3);
    EXPECT_DOUBLE_EQ(std::stod(m[1].str()), 0.25 * (count / 3 + 1));
    EXPECT_TRUE(fs::exists(dir / "out" / m[4].str())) << m[4];
    ++count;
  }
  EXPECT_EQ(count, 9);

  // curve: 2 elements x 4 subdivisions + 1 shared points, one polyline per element
  const std::string curve = slurp(w.last_files()[0]);
  EXPECT_TRUE(balanced_xml(curve));
  EXPECT_EQ(attribute(curve, "NumberOfPoints"), 9);
  EXPECT_EQ(attribute(curve, "NumberOfCells"), 2);
  const auto pts = data_array(curve, "Points");
  const auto disp = data_array(curve, "displacement");
  const auto g2 = data_array(curve, "g2");
  ASSERT_EQ(pts.size(), 27u);
  ASSERT_EQ(disp.size(), 27u);
  ASSERT_EQ(g2.size(), 27u);
  for (int k = 0; k < 9; ++k) {
    const Vector3d X(0.5 * k, 0, 0);  // reference point, from the closed form
    const Vector3d x(pts[3 * k], pts[3 * k + 1], pts[3 * k + 2]);
    const Vector3d u(disp[3 * k], disp[3 * k + 1], disp[3 * k + 2]);
    EXPECT_LT((x - (b.Q * X + b.t)).norm(), 1e-14);
    EXPECT_LT((u - (b.Q * X + b.t - X)).norm(), 1e-13) << k;
    EXPECT_LT((Vector3d(g2[3 * k], g2[3 * k + 1], g2[3 * k + 2]) - b.Q.col(1)).norm(), 1e-15);
  }
  EXPECT_EQ(data_array(curve, "connectivity"), (std::vector<double>{0, 1, 2, 3, 4, 4, 5, 6, 7, 8}));
  EXPECT_EQ(data_array(curve, "types"), (std::vector<double>{4, 4}));
  EXPECT_EQ(data_array(curve, "TimeValue"), std::vector<double>{0.75});

  const std::string nodes = slurp(w.last_files()[1]);
  EXPECT_TRUE(balanced_xml(nodes));
  EXPECT_EQ(attribute(nodes, "NumberOfPoints"), 5);
  EXPECT_EQ(data_array(nodes, "g1").size(), 15u);
  EXPECT_EQ(data_array(nodes, "types"), std::vector<double>(5, 1.0));
  const auto rv = data_array(nodes, "rotation_vector");
  EXPECT_NEAR(Vector3d(rv[0], rv[1], rv[2]).norm(), 0.7, 1e-14);

  const std::string gauss = slurp(w.last_files()[2]);
  EXPECT_TRUE(balanced_xml(gauss));
  EXPECT_EQ(attribute(gauss, "NumberOfPoints"), 4);
  for (const char* a : {"F", "M", "Gamma", "Omega"}) EXPECT_EQ(data_array(gauss, a).size(), 12u) << a;
  EXPECT_EQ(data_array(gauss, "F")[11], 4.0);

  for (const auto& e : fs::directory_iterator(dir / "out"))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  fs::remove_all(dir);
}

TEST(AtomicWrite, ReplacesWholeFileAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("atomic");
  const std::string path = (dir / "f.txt").string();
  sectio::io::write_file_atomically(path, std::string(100000, 'a'));
  // a reader that opened the old file keeps reading the old, complete content: the new
  // file arrives by rename, never by overwriting in place
  std::ifstream old_reader(path);
  // A file at the old fixed temporary name is not ours (it may be a planted link): it is
  // left alone, and the write's own uniquely named temporary is gone afterwards.
  std::ofstream(path + ".tmp") << "someone else's file";
  sectio::io::write_file_atomically(path, "short\n");
  EXPECT_EQ(slurp(path), "short\n");
  std::stringstream old;
  old << old_reader.rdbuf();
  EXPECT_EQ(old.str(), std::string(100000, 'a'));
  EXPECT_EQ(slurp(path + ".tmp"), "someone else's file");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);

  // unwritable target: an exception, and neither file nor temporary appears
  const std::string bad = (dir / "missing_dir" / "g.txt").string();
  EXPECT_THROW(sectio::io::write_file_atomically(bad, "x"), std::runtime_error);
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_FALSE(fs::exists(bad + ".tmp"));
  fs::remove_all(dir);
}

TEST(VtuSeries, PvdIsValidAfterEveryStepAndRepeatedStepReplaces) {
  const RigidBeam b(0.1, Vector3d(1, 0, 0));
  const fs::path dir = fresh_dir("pvd");
  sectio::io::VtuSeriesWriter w(dir.string());
  w.write_step(0, 0.0, {b.snap});
  EXPECT_TRUE(balanced_xml(slurp(w.pvd_path())));
  w.write_step(0, 0.0, {b.snap});  // same step again (e.g. rewritten after a restart)
  const std::string pvd = slurp(w.pvd_path());
  EXPECT_TRUE(balanced_xml(pvd));
  const std::regex dataset("<DataSet");
  EXPECT_EQ(std::distance(std::sregex_iterator(pvd.begin(), pvd.end(), dataset),
                          std::sregex_iterator()),
            3);
  fs::remove_all(dir);
}
