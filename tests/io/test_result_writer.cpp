// Result writers: JSON parses back with the right values, VTU/PVD are well-formed XML with
// the declared counts and arrays, and every file is replaced atomically.
#include <gtest/gtest.h>
#include <unistd.h>

#include <zlib.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// ---- the appended encodings, decoded here independently of the writer ----------------
// The XML part of a .vtu (everything before <AppendedData>, closed), or the file itself.
std::string xml_part(const std::string& s) {
  const std::size_t a = s.find("<AppendedData");
  return a == std::string::npos ? s : s.substr(0, a) + "</VTKFile>\n";
}

std::uint64_t word(const std::string& s, std::size_t at) {
  std::uint64_t w;
  std::memcpy(&w, s.data() + at, 8);
  return w;
}

// The bytes of the appended array at `offset`: UInt64 count + bytes (raw), or VTK's
// compression header [blocks, block size, last partial size, compressed sizes] + blocks.
std::string appended_bytes(const std::string& s, std::size_t offset) {
  const std::size_t start = s.find('_', s.find("<AppendedData")) + 1;
  std::size_t at = start + offset;
  if (s.find("compressor=\"vtkZLibDataCompressor\"") == std::string::npos)
    return s.substr(at + 8, word(s, at));
  const std::uint64_t blocks = word(s, at), size = word(s, at + 8), last = word(s, at + 16);
  std::string out;
  std::size_t data = at + 24 + 8 * blocks;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t csize = word(s, at + 24 + 8 * b);
    uLongf len = (b + 1 == blocks && last != 0) ? last : size;
    std::string block(len, '\0');
    EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(block.data()), &len,
                         reinterpret_cast<const Bytef*>(s.data() + data), csize),
              Z_OK);
    out += block.substr(0, len);
    data += csize;
  }
  return out;
}

// The values of the DataArray `name` (the first of that name), ASCII or appended.
std::vector<double> data_array(const std::string& s, const std::string& name) {
  const std::string x = xml_part(s);
  std::smatch m;
  const std::regex appended("<DataArray type=\"(\\w+)\" Name=\"" + name +
                            "\"[^>]*format=\"appended\" offset=\"(\\d+)\"/>");
  if (std::regex_search(x, m, appended)) {
    const std::string bytes = appended_bytes(s, std::stoul(m[2].str()));
    std::vector<double> v;
    const std::string type = m[1].str();
    const std::size_t w = type == "UInt8" ? 1 : 8;
    for (std::size_t i = 0; i + w <= bytes.size(); i += w) {
      if (w == 1) {
        v.push_back(static_cast<unsigned char>(bytes[i]));
        continue;
      }
      std::int64_t n;
      double d;
      std::memcpy(&n, bytes.data() + i, 8);
      std::memcpy(&d, bytes.data() + i, 8);
      v.push_back(type == "Int64" ? static_cast<double>(n) : d);
    }
    return v;
  }
  const std::regex re("<DataArray[^>]*Name=\"" + name + "\"[^>]*>([^<]*)</DataArray>");
  if (!std::regex_search(x, m, re)) return {};
  std::istringstream in(m[1].str());
  std::vector<double> v;
  double x1;
  while (in >> x1) v.push_back(x1);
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

// Every encoding (output.vtu_format): the same arrays, decoded by this file's own reader.
TEST(VtuSeries, WellFormedFilesWithDeclaredArrays) {
  using Format = model::OutputDefinition::VtuFormat;
  for (const Format format : {Format::Ascii, Format::Raw, Format::Zlib}) {
    SCOPED_TRACE("vtu_format " + std::to_string(static_cast<int>(format)));
    const RigidBeam b(0.7, Vector3d(0, 1, 1));
    const fs::path dir = fresh_dir("vtu" + std::to_string(static_cast<int>(format)));
    sectio::io::VtuSeriesWriter w((dir / "out").string(), "run");
    w.set_format(format);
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
    EXPECT_TRUE(balanced_xml(xml_part(curve)));
    EXPECT_EQ(attribute(curve, "NumberOfPoints"), 9);
    EXPECT_EQ(attribute(curve, "NumberOfCells"), 2);
    EXPECT_NE(curve.find("byte_order=\"LittleEndian\" header_type=\"UInt64\""), std::string::npos);
    EXPECT_EQ(curve.find("compressor=") != std::string::npos, format == Format::Zlib);
    EXPECT_EQ(curve.find("format=\"ascii\"", curve.find("<Piece")) != std::string::npos,
              format == Format::Ascii);
    if (format != Format::Ascii) {
      // appended data: '_' then the arrays, each at a multiple of 8 bytes in the file
      const std::size_t start = curve.find('_', curve.find("<AppendedData encoding=\"raw\">")) + 1;
      EXPECT_EQ(start % 8, 0u);
      const std::regex offset("offset=\"(\\d+)\"");
      const std::string x = xml_part(curve);
      int arrays = 0;
      for (auto it = std::sregex_iterator(x.begin(), x.end(), offset); it != std::sregex_iterator();
           ++it, ++arrays)
        EXPECT_EQ(std::stoul((*it)[1].str()) % 8, 0u) << (*it)[0];
      EXPECT_EQ(arrays, 15);  // 6 + 2 + 1 point arrays, 2 cell arrays, points, 3 cell arrays
      EXPECT_EQ(curve.substr(curve.size() - 30), "\n  </AppendedData>\n</VTKFile>\n");
    }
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
    EXPECT_TRUE(balanced_xml(xml_part(nodes)));
    EXPECT_EQ(attribute(nodes, "NumberOfPoints"), 5);
    EXPECT_EQ(data_array(nodes, "g1").size(), 15u);
    EXPECT_EQ(data_array(nodes, "types"), std::vector<double>(5, 1.0));
    const auto rv = data_array(nodes, "rotation_vector");
    EXPECT_NEAR(Vector3d(rv[0], rv[1], rv[2]).norm(), 0.7, 1e-14);

    const std::string gauss = slurp(w.last_files()[2]);
    EXPECT_TRUE(balanced_xml(xml_part(gauss)));
    EXPECT_EQ(attribute(gauss, "NumberOfPoints"), 4);
    for (const char* a : {"F", "M", "Gamma", "Omega"}) EXPECT_EQ(data_array(gauss, a).size(), 12u) << a;
    EXPECT_EQ(data_array(gauss, "F")[11], 4.0);

    for (const auto& e : fs::directory_iterator(dir / "out"))
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    fs::remove_all(dir);
  }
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

// zlib blocks of 32 KiB: a curve of n points in one polyline gives Points of 24 n bytes and
// connectivity of 8 n bytes; n = 4096 fills whole blocks exactly (no partial last block:
// header word 3 is 0), n = 5000 ends in a partial block. The values come back bit for bit.
TEST(VtuSeries, ZlibBlocksOfLargeArraysRoundTripExactly) {
  using Format = model::OutputDefinition::VtuFormat;
  for (const int n : {4096, 5000}) {
    SCOPED_TRACE("curve points " + std::to_string(n));
    model::BeamSnapshot s;
    s.name = "long";
    s.X = {Vector3d(0, 0, 0), Vector3d(1, 0, 0)};
    s.x = s.X;
    s.R = {Matrix3d::Identity(), Matrix3d::Identity()};
    for (int k = 0; k < n; ++k)  // values with all 53 mantissa bits in use
      s.curve.push_back(Vector3d(std::sqrt(2.0 + k), std::sin(k) / 3.0, -k * M_PI * 1e-300));
    const fs::path dir = fresh_dir("zlib_blocks_" + std::to_string(n));
    sectio::io::VtuSeriesWriter w(dir.string());
    w.set_format(Format::Zlib);
    w.write_step(1, 1.0, {s});
    const std::string curve = slurp(w.last_files()[0]);
    const std::string x = xml_part(curve);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        x, m, std::regex(R"re(Name="Points" NumberOfComponents="3" format="appended" offset="(\d+)")re")));
    const std::size_t start = curve.find('_', curve.find("<AppendedData")) + 1;
    const std::size_t at = start + std::stoul(m[1].str());
    const std::uint64_t bytes = 24ull * n;
    EXPECT_EQ(word(curve, at), (bytes + 32767) / 32768);  // number of blocks
    EXPECT_EQ(word(curve, at + 8), 32768u);               // block size
    EXPECT_EQ(word(curve, at + 16), bytes % 32768);       // partial last block (0: none)
    const std::vector<double> pts = data_array(curve, "Points");
    ASSERT_EQ(pts.size(), 3u * n);
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(std::memcmp(&pts[3 * k + c], &s.curve[k](c), 8), 0) << k << " " << c;
    const std::vector<double> conn = data_array(curve, "connectivity");
    ASSERT_EQ(conn.size(), std::size_t(n));
    for (int k = 0; k < n; ++k) ASSERT_EQ(conn[k], k);
    fs::remove_all(dir);
  }
}
